#!/usr/bin/env bash
# Every number on a command line (and WMR_DOMAIN) is checked before it reaches a conversion: NaN,
# negative, huge, octal-looking values are refused (exit ≠ 0, nothing started) with the option,
# the value and the range in the message. No DDS: each refusal comes from parsing.
#   cli_values.sh BIN_DIR TASKS_DIR DEPLOYMENTS_DIR
set -uo pipefail
BIN="$1" TASKS="$2" DEPLOY="$3"
TASK="$TASKS/eight_matched.yaml"
failures=0

# refused OPTION VALUE RANGE_TEXT -- COMMAND...: COMMAND exits non-zero within 10 s and its
# output names OPTION, the value (quoted) and RANGE_TEXT.
refused() {
  local opt="$1" value="$2" range="$3"; shift 4
  local out rc
  out="$(timeout 10 "$@" 2>&1)"
  rc=$?
  if [[ $rc -eq 0 || $rc -eq 124 ]]; then
    echo "FAIL: $* exited $rc (expected a refusal): $out" >&2; failures=$((failures + 1)); return
  fi
  if ! grep -qF -- "$opt" <<<"$out" || ! grep -qF -- "'$value'" <<<"$out" ||
     ! grep -qF -- "$range" <<<"$out"; then
    echo "FAIL: $*: the message does not name $opt, '$value' and $range: $out" >&2
    failures=$((failures + 1)); return
  fi
  echo "ok: $opt $value -> $(head -1 <<<"$out")"
}

for v in nan -1 1e300 inf; do
  refused --grace-s "$v" "[0, 60] s" -- "$BIN/wmr-run" "$TASK" --grace-s "$v"
  refused --command-timeout "$v" "[0, 86400] s" -- "$BIN/wmr-robot" --command-timeout "$v"
  refused --match-timeout "$v" "[0, 86400] s" -- "$BIN/wmr-robot" --match-timeout "$v"
  refused --input-timeout "$v" "[0, 86400] s" -- "$BIN/wmr-controller" --input-timeout "$v"
  refused --linger-s "$v" "[0, 86400] s" -- "$BIN/wmr-supervisor" "$TASK" --linger-s "$v"
  refused --wall-timeout-s "$v" "[0, 86400] s" -- "$BIN/wmr-supervisor" "$TASK" --wall-timeout-s "$v"
  refused --split-s "$v" "[0, 86400] s" -- "$BIN/wmr-recorder" --out /nonexistent/x.db --split-s "$v"
  refused --timeout "$v" "[0, 86400] s" -- "$BIN/wmr-lockstep-check" --timeout "$v"
  refused --settle-s "$v" "[0, 86400] s" -- "$BIN/wmr-replay" /nonexistent.db --settle-s "$v"
  refused --exit-after "$v" "[0, 86400] s" -- "$BIN/wmr-board" --exit-after "$v"
done
for v in nan 0 -2 1e300; do
  refused --rate "$v" "[0.001, 1e+06]" -- "$BIN/wmr-replay" /nonexistent.db --rate "$v"
done
for v in -1 4294967296 1e3 0x10 ten; do
  refused --max-periods "$v" "0..4294967295" -- "$BIN/wmr-robot" --max-periods "$v"
  refused --task-id "$v" "0..4294967295" -- "$BIN/wmr-supervisor" "$TASK" --task-id "$v"
done
for v in -1 18446744073709551616 0x10; do
  refused --seed "$v" "0..18446744073709551615" -- "$BIN/wmr-sim" forward_parking --seed "$v"
  refused --seed "$v" "0..18446744073709551615" -- "$BIN/wmr-robot" --seed "$v"
done
for v in 233 4294967301 -1 0x10 1e2; do
  refused --domain "$v" "0..232" -- "$BIN/wmr-launch" "$DEPLOY/local_lockstep.yaml" --check --domain "$v"
  refused --domain "$v" "0..232" -- "$BIN/wmr-run" "$TASK" --domain "$v"
  refused --domain "$v" "0..232" -- "$BIN/wmr-robot" --domain "$v"
done
# The environment: WMR_DOMAIN=4294967301 wrapped to domain 5 in wmr-bench-realtime.
for v in 4294967301 -1 x; do
  refused WMR_DOMAIN "$v" "0..232" -- env WMR_DOMAIN="$v" "$BIN/wmr-bench-realtime" --cycles 10
  refused WMR_DOMAIN "$v" "0..232" -- env WMR_DOMAIN="$v" "$BIN/wmr-run" "$TASK"
done
# A typo in a level or a mode is not silently something else.
refused --log-level "inof" "trace|debug" -- "$BIN/wmr-robot" --log-level inof

# wmr-compose and --compose/--realtime: an unknown component, a bad group or setting is named.
refused component "nobody" "expected one of: robot, odometry" -- "$BIN/wmr-compose" nobody --mode lockstep
refused component "robot" "runs once per process" -- "$BIN/wmr-compose" robot -- robot
refused --exit-with "nobody" "expected one of" -- "$BIN/wmr-compose" --exit-with nobody planner
refused --compose "g=robot,nobody" "no component 'nobody'" -- "$BIN/wmr-run" "$TASK" --compose g=robot,nobody
refused --backend-of "robt=cyclonedds" "no such process" -- "$BIN/wmr-run" "$TASK" --backend-of robt=cyclonedds
refused --realtime "robot:sched_fifo=0" "expected 1..99" -- "$BIN/wmr-bench-realtime" --cycles 10 --realtime robot:sched_fifo=0
for c in "" "robot --" "-- robot"; do
  # shellcheck disable=SC2086
  out="$(timeout 10 "$BIN/wmr-compose" $c 2>&1)"; rc=$?
  if [[ $rc -ne 2 || "$out" != *"wmr-compose"* ]]; then
    echo "FAIL: wmr-compose '$c': exit $rc (expected 2 with a reason): $out" >&2
    failures=$((failures + 1))
  fi
done
# One identity per process: DDS Security in a composed process is refused, naming it.
out="$(timeout 20 env WMR_DOMAIN=231 "$BIN/wmr-compose" planner --secure /nonexistent 2>&1)"; rc=$?
if [[ $rc -ne 2 || "$out" != *"DDS Security in a composed process is not supported"* ]]; then
  echo "FAIL: wmr-compose planner --secure: exit $rc: $out" >&2; failures=$((failures + 1))
fi

# A period whose frames the 4800 bit/s radio cannot carry (every command would arrive stale):
# refused, naming both numbers.
out="$("$BIN/wmr-sim" forward_parking --law dfl_posture --profile supermario --set period_s=0.01 --json 2>&1)"
rc=$?
if [[ $rc -ne 2 || "$out" != *"period_s = 0.01"*"20.8333 ms"*"4800 bit/s"* ]]; then
  echo "FAIL: wmr-sim with a 10 ms period on the radio: exit $rc: $out" >&2; failures=$((failures + 1))
fi

echo "$failures failed"
[[ $failures -eq 0 ]]
