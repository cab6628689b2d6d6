#!/usr/bin/env bash
# The robot never trusts the network (ctest components.robot.refusals): a real wmr-robot in real
# time against wmr-robot-probe, a controller that sends NaN, ±inf, out-of-range, replayed, older,
# future and stale wheel commands between valid ones, then goes silent. The robot's --report must
# count each refusal by reason exactly as the probe sent them, and the ground truth must show the
# wheels stopped by the watchdog within 3 periods of the last valid command (not earlier).
#   robot_refusals.sh BIN_DIR DOMAIN
set -uo pipefail
source "$(dirname "$0")/../../../tests/system/common.sh"
BIN="$1" DOMAIN="$2"
WORK="$(mktemp -d /tmp/wmr-refusals-XXXXXX)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  wait 2>/dev/null
  rm -rf "$WORK"
}
trap cleanup EXIT
common=(--mode realtime --profile ideal --domain "$DOMAIN" --robot probed)

# Bad input: the probe names the bad value.
out="$("$BIN/wmr-robot-probe" --out "$WORK/x.json" --domain "$DOMAIN" --periods 5 --mode realtime 2>&1)"
[[ $? -eq 2 && "$out" == *"--periods 5"* ]] || fail "--periods 5 not refused: $out"

"$BIN/wmr-robot-probe" "${common[@]}" --out "$WORK/probe.json" > "$WORK/probe.log" 2>&1 &
probe=$!
pids+=($probe)
"$BIN/wmr-robot" "${common[@]}" --driver emulator --report "$WORK/robot.json" \
  > "$WORK/robot.log" 2>&1 &
robot=$!
pids+=($robot)
wait "$probe"; rc=$?
kill -TERM "$robot"
wait "$robot"; robot_rc=$?
cat "$WORK/probe.log" "$WORK/robot.log"
[[ $rc -eq 0 ]] || fail "the probe exited with $rc"
[[ $robot_rc -eq 0 ]] || fail "the robot exited with $robot_rc"
/usr/bin/python3 - "$WORK/probe.json" "$WORK/robot.json" <<'PY' || fail "the robot did not refuse or stop as it must"
import sys as _sys
def check(ok, *why):  # an explicit verdict: assert is a no-op under PYTHONOPTIMIZE
    if not ok:
        _sys.exit("FAIL: " + " ".join(str(w) for w in why))
import json, sys
probe, robot = (json.load(open(f)) for f in sys.argv[1:3])
got = robot["commands"]
sent = probe["sent"]
print("sent by expected verdict:", sent)
print("robot's counters:", got)
check([c["i"] for c in probe["commands"]] == [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 21], "the probe skipped a period: %s" % [c["i"] for c in probe["commands"]])
check(sent == {"accepted": 11, "non_finite": 2, "out_of_range": 1, "out_of_sequence": 2, "stale": 2}, sent)
for reason in ("non_finite", "out_of_range", "out_of_sequence", "stale"):
    check(got[reason] == sent[reason], "%s: robot %d, sent %d" % (reason, got[reason], sent[reason]))
# The valid ones of the plan, and the warm-up ones that reached the robot (at least the one that
# made it move).
warm = probe["warmup_commands"]
check(sent["accepted"] + 1 <= got["accepted"] <= sent["accepted"] + warm, (got["accepted"], warm))
k0, last, n = probe["k0"], probe["last_valid_seq"], probe["periods"]
gt = {row[0]: (row[1], row[2]) for row in probe["ground_truth"]}
missing = [k for k in range(k0 + 1, k0 + n) if k not in gt]
check(not missing, "ground truth missing for %s" % missing)
moving = [k for k in range(k0 + 1, last + 4) if gt[k][0] <= 0.0 or gt[k][1] == 0.0]
check(not moving, "wheels stopped too early (refused commands must not stop them): %s" % moving)
still = [k for k in range(last + 4, k0 + n) if gt[k] != (0.0, 0.0)]
check(not still, "still moving %s after the last valid command of period %d" % (still, last))
print("last valid command %d; moving through ground_truth{%d}, stopped from {%d} on"
      % (last, last + 3, last + 4))
check(got["watchdog_stops"] >= (k0 + n) - (last + 4), got)
PY
shm_check || fail "Fast DDS files left in /dev/shm"
echo OK
