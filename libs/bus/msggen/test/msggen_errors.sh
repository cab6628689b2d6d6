#!/usr/bin/env bash
# msggen refuses what it cannot generate faithfully (ctest bus.unit.msggen_refuses_bad_idl): each
# crafted IDL file must stop it with exit 1, naming the file and line and what was expected; a
# good file must generate, and generate the same text twice.
#   msggen_errors.sh PYTHON MSGGEN
set -uo pipefail
PY="$1" GEN="$2"
WORK="$(mktemp -d /tmp/wmr-msggen-XXXXXX)"
trap 'rm -rf "$WORK"' EXIT
fails=0
idl() {  # idl NAME BODY: writes $WORK/NAME.idl with BODY inside the wmr::msg modules
  printf 'module wmr {\nmodule msg {\n%s\n};\n};\n' "$2" > "$WORK/$1.idl"
}
refused() {  # refused NAME WANT...: msggen on NAME.idl fails and its message holds every WANT
  local name=$1; shift
  local out rc
  out="$("$PY" "$GEN" "$WORK/out" "$WORK/$name.idl" 2>&1)"; rc=$?
  if [[ $rc -eq 0 ]]; then echo "FAIL: $name.idl accepted"; fails=$((fails + 1)); return; fi
  for want in "$@"; do
    if [[ "$out" != *"$want"* ]]; then
      echo "FAIL: $name.idl: message lacks '$want': $out"; fails=$((fails + 1)); return
    fi
  done
  echo "ok: $name.idl: $out"
}
idl thing_a $'@final\nstruct ThingA {\n  string robot;\n};'
refused thing_a "thing_a.idl:5" "unbounded string"
idl thing_b $'@final\nstruct ThingB {\n  sequence<double> v;\n};'
refused thing_b "thing_b.idl:5" "unbounded sequence"
idl thing_c $'struct ThingC {\n  double x;\n};'
refused thing_c "thing_c.idl:3" "must be @final"
idl thing_d $'@final\nstruct ThingD {\n  Pose3D p;\n};'
refused thing_d "thing_d.idl:5" "unknown type 'Pose3D'"
idl thing_e $'@final\nstruct ThingE {\n  sequence<sequence<double, 2>, 3> v;\n};'
refused thing_e "thing_e.idl:5" "sequence of sequences"
idl thing_f $'@final\nstruct ThingF {\n  double x;\n  double x;\n};'
refused thing_f "thing_f.idl:6" "member x twice"
idl thing_g $'enum Colour {\n  RED\n};\n@final\nstruct ThingG {\n  Colour c;\n};'
refused thing_g "thing_g.idl:4" "must start with COLOUR_"
idl thing_h $'@final\nstruct Other {\n  double x;\n};'
refused thing_h "thing_h.idl" "no struct ThingH"
idl thing_i $'@final\nstruct ThingI {\n  @optional double x;\n};'
refused thing_i "thing_i.idl:5" "@optional is not supported"
# A good file: generates, twice the same.
idl good_one $'enum GoodKind {\n  GOOD_KIND_A,  // the first\n  GOOD_KIND_B\n};\n@final\nstruct GoodOne {\n  @key string<8> robot;  // the key\n  GoodKind kind;\n  @default(1.5) double gain;\n  sequence<double, 4> v;\n};'
if "$PY" "$GEN" "$WORK/o1" "$WORK/good_one.idl" && "$PY" "$GEN" "$WORK/o2" "$WORK/good_one.idl" &&
   diff -r "$WORK/o1" "$WORK/o2" > /dev/null; then
  h="$WORK/o1/wmr/bus/messages_gen.hpp"
  for want in "double gain = 1.5;" "GoodKind kind = GoodKind::kA;" "static constexpr std::size_t kVMax = 4;" \
              'case GoodKind::kB: return "b";' "m.v.size() <= GoodOne::kVMax"; do
    grep -qF "$want" "$h" || { echo "FAIL: good_one.idl: '$want' not generated"; fails=$((fails + 1)); }
  done
else
  echo "FAIL: good_one.idl did not generate the same files twice"; fails=$((fails + 1))
fi
[[ $fails -eq 0 ]] && echo OK
exit $((fails > 0))
