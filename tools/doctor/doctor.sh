#!/usr/bin/env bash
# wmr doctor: checks what a newcomer trips on, one line per check — ok, warn or FAIL — with the
# command that fixes it (docs/RUNNING.md, "wmr doctor").
#   tools/wmr doctor [--domain D] [--fix] [--shm-dir DIR]
# --domain D: the DDS domain to look at (default $WMR_DOMAIN, else 0: the tools' default).
# --fix: remove the Fast DDS leftovers in /dev/shm that no process holds (nothing else).
# --shm-dir DIR: look there instead of /dev/shm (tests).
# Exit: 0 no FAIL (warnings allowed), 1 a FAIL, 2 bad options.
set -uo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
PRESET="${WMR_PRESET:-default}"
BUILD="$ROOT/build/$PRESET"
BIN="$BUILD/bin"
# shellcheck source=../deps/packages.sh
source "$ROOT/tools/deps/packages.sh"
# shellcheck source=shm.sh
source "$ROOT/tools/doctor/shm.sh"

DOMAIN="${WMR_DOMAIN:-0}" FIX=0 SHM_DIR=/dev/shm
while [[ $# -gt 0 ]]; do
  case "$1" in
    --domain) DOMAIN="${2:-}"; shift 2 || true ;;
    --fix) FIX=1; shift ;;
    --shm-dir) SHM_DIR="${2:-}"; shift 2 || true ;;
    -h|--help) sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "wmr doctor: unknown option '$1': expected --domain D, --fix, --shm-dir DIR" >&2; exit 2 ;;
  esac
done
[[ "$DOMAIN" =~ ^[0-9]+$ ]] && ((DOMAIN <= 232)) ||
  { echo "wmr doctor: --domain '$DOMAIN': expected 0..232" >&2; exit 2; }
[[ -d "$SHM_DIR" ]] || { echo "wmr doctor: --shm-dir '$SHM_DIR': no such directory" >&2; exit 2; }

FAILS=0
ok() { printf 'ok    %-10s %s\n' "$1" "$2"; }
warn() { printf 'warn  %-10s %s\n' "$1" "$2"; [[ -n "${3:-}" ]] && printf '      %-10s fix: %s\n' "" "$3"; return 0; }
fail() { printf 'FAIL  %-10s %s\n' "$1" "$2"; [[ -n "${3:-}" ]] && printf '      %-10s fix: %s\n' "" "$3"; FAILS=$((FAILS + 1)); }

# 1. Debian packages (tools/deps/debian-packages.txt, as tools/wmr setup).
missing="$(missing_packages)"
if [[ -z "$missing" ]]; then
  ok packages "every package of tools/deps/debian-packages.txt is installed"
else
  fail packages "missing Debian packages: $missing" \
    "sudo tools/wmr setup   (or: apt-get install -y $missing)"
fi

# 2. The build.
tools=(wmr-robot wmr-odometry wmr-planner wmr-controller wmr-supervisor wmr-run wmr-topic)
absent=()
for t in "${tools[@]}"; do [[ -x "$BIN/$t" ]] || absent+=("$t"); done
if [[ ! -f "$BUILD/build.ninja" ]]; then
  fail build "no build in $BUILD" "tools/wmr build"
elif [[ ${#absent[@]} -gt 0 ]]; then
  fail build "not built: ${absent[*]}" "tools/wmr build"
else
  # Sources newer than the oldest of these binaries (`ninja -n` cannot tell: the globs' check
  # makes it re-run CMake, dry or not).
  oldest="$(ls -tr "${tools[@]/#/$BIN/}" | head -n 1)"
  newer="$(find "$ROOT/libs" "$ROOT/components" "$ROOT/tools" "$ROOT/idl" -newer "$oldest" \
    \( -name '*.cpp' -o -name '*.hpp' -o -name '*.idl' -o -name CMakeLists.txt \) -print 2>/dev/null |
    wc -l)"
  if [[ "$newer" == 0 ]]; then
    ok build "$BUILD: every process and tool built, no source newer"
  else
    warn build "$BUILD: $newer source file(s) newer than $(basename "$oldest")" "tools/wmr build"
  fi
fi

# 3. Fast DDS leftovers in /dev/shm (a process killed by a signal leaves them). A segment of a
# process starting or stopping right now may look free for a moment: only what is still free
# half a second later counts.
mapfile -t files < <(fastdds_shm_files "$SHM_DIR")
mapfile -t first < <(fastdds_shm_unheld "$SHM_DIR" "${files[@]}")
leftovers=()
if [[ ${#first[@]} -gt 0 ]]; then
  sleep 0.5
  mapfile -t leftovers < <(fastdds_shm_unheld "$SHM_DIR" "${first[@]}")
fi
datasharing=0 lockless=() orphans=()
for f in "${files[@]}"; do
  [[ "$f" == fast_datasharing_* ]] && datasharing=$((datasharing + 1))
  # A lock whose segment is gone, free: nothing to protect (removed with --fix).
  if [[ "$f" == *_el && ! -e "$SHM_DIR/${f%_el}" ]] && flock -n -x "$SHM_DIR/$f" true 2>/dev/null; then
    orphans+=("$f")
  fi
  # A segment without its lock: nothing tells whether it is in use (reported, never removed).
  [[ "$f" != *_el && "$f" != sem.* && "$f" != fast_datasharing_* && ! -e "$SHM_DIR/${f}_el" ]] && lockless+=("$f")
done
if [[ ${#orphans[@]} -gt 0 && $FIX == 1 ]]; then
  for f in "${orphans[@]}"; do rm -f "$SHM_DIR/$f"; done
  ok shm "removed ${#orphans[@]} free lock file(s) whose segment was gone: ${orphans[*]}"
elif [[ ${#orphans[@]} -gt 0 ]]; then
  warn shm "${#orphans[@]} free lock file(s) whose segment is gone: ${orphans[*]}" \
    "tools/wmr doctor --fix   (removes only these)"
fi
if [[ ${#lockless[@]} -gt 0 ]]; then
  warn shm "${#lockless[@]} Fast DDS segment(s) without their _el lock (a killed process's?): ${lockless[*]}; nothing tells whether one is in use: not removed" \
    "with no DDS process running: fastdds shm clean, or rm them with their sem.*_mutex files"
fi
if [[ ${#leftovers[@]} -eq 0 ]]; then
  ok shm "no Fast DDS segment in $SHM_DIR whose lock is free (${#files[@]} Fast DDS files)"
elif [[ $FIX == 1 ]]; then
  for f in "${leftovers[@]}"; do fastdds_shm_remove "$SHM_DIR" "$f"; done
  ok shm "removed ${#leftovers[@]} Fast DDS leftover(s) nobody held: ${leftovers[*]}"
else
  warn shm "${#leftovers[@]} Fast DDS leftover(s) in $SHM_DIR nobody holds: ${leftovers[*]}" \
    "tools/wmr doctor --fix   (removes only these, with their _el and sem. files)"
fi
if [[ $datasharing -gt 0 ]]; then
  warn shm "$datasharing Fast DDS data-sharing segment(s) (fast_datasharing_*): no lock tells whether a process still maps them; not removed" \
    "with no DDS process running: rm $SHM_DIR/fast_datasharing_*"
fi

# 4 + 5. The loopback profile, loaded as every process loads it (a participant of each backend
# through wmr-topic: the bus resolves the file, runs the address guard), and the domain: other
# participants already on it.
profile_note="deploy/dds/<backend>_loopback.xml under ${WMR_DEPLOY_DIR:-$ROOT/deploy}"
[[ -n "${WMR_DDS_PROFILE:-}" ]] && profile_note="\$WMR_DDS_PROFILE=$WMR_DDS_PROFILE"
if [[ ! -x "$BIN/wmr-topic" ]]; then
  fail profile "cannot check the loopback profile and domain $DOMAIN: wmr-topic is not built" \
    "tools/wmr build"
else
  seen=""
  for backend in fastdds cyclonedds; do
    err="$(mktemp)"
    out="$("$BIN/wmr-topic" list --json --wait-s 1.5 --domain "$DOMAIN" --backend "$backend" \
      --log-level error 2> "$err")"
    rc=$?
    if [[ $rc -ne 0 ]]; then
      fail profile "$backend: no participant with $profile_note: $(grep -v '^\s*$' "$err" | tail -n 3 | tr '\n' ' ')" \
        "restore it: git -C $ROOT checkout -- deploy/dds (or unset WMR_DDS_PROFILE / WMR_DEPLOY_DIR)"
    else
      ok profile "$backend: the loopback profile loads ($profile_note)"
      seen+="$(/usr/bin/python3 -c 'import json,sys; print("\n".join(json.load(sys.stdin)["participants"]))' <<< "$out")"$'\n'
    fi
    rm -f "$err"
  done
  # Both views: a Fast DDS participant may need its announcement period (3 s) to see one that
  # was there before it; Cyclone answers a new participant at once.
  seen="$(sort -u <<< "$seen" | grep -v '^$' | paste -sd, - | sed 's/,/, /g')"
  if [[ -n "$seen" ]]; then
    warn domain "domain $DOMAIN is in use by: $seen (a run there would mix with them)" \
      "use another domain: --domain N (wmr-run picks a free one in 150..199), or stop them"
  else
    ok domain "domain $DOMAIN: no other participant"
  fi
fi

# 6. Network namespaces, for the multi-host tests (tests/system/netns.sh; not probed here).
if [[ "$(id -u)" != 0 ]]; then
  warn netns "not root: the multi-host tests (network namespaces) are skipped" \
    "run them as root: sudo tools/wmr test -R netns"
elif ! command -v ip > /dev/null; then
  fail netns "no 'ip' command" "apt-get install -y iproute2"
elif ! ip netns list > /dev/null 2>&1; then
  warn netns "root, but 'ip netns list' fails here (a container without CAP_SYS_ADMIN?)" \
    "run the multi-host tests on a machine or VM that allows network namespaces"
else
  ok netns "root and 'ip netns' usable: the multi-host tests can run"
fi

# 7. node and npm, for the MCAP and Foxglove checks (issue 15).
if command -v node > /dev/null && command -v npm > /dev/null; then
  v="$(node --version 2>/dev/null)"
  major="${v#v}"; major="${major%%.*}"
  if [[ "$major" =~ ^[0-9]+$ ]] && ((major >= 18)); then
    ok node "node $v and npm $(npm --version 2>/dev/null)"
  else
    warn node "node $v is old: the MCAP checks need node >= 18" "apt-get install -y nodejs npm"
  fi
else
  warn node "node or npm missing: the MCAP and Foxglove checks are skipped" "apt-get install -y nodejs npm"
fi

[[ $FAILS -eq 0 ]] || { echo "$FAILS check(s) failed"; exit 1; }
exit 0
