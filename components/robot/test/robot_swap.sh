#!/usr/bin/env bash
# Swapping the robot process mid-deployment (ctest components.robot.swap): one wmr-controller
# serving two robots (mario, luigi) in real time, each with its odometry, planner and supervisor
# running forward_parking_polar. About 3 s in, mario's wmr-robot gets SIGTERM (by its PID) and a new
# one starts with the same name (--resume, from the old one's final true pose). Checks: the old
# robot exited cleanly; the new one continued the period numbering and its reports were answered
# (wheel commands reach it, so poses kept coming); the odometry re-baselined on it; both tasks
# succeed; no other process restarted (the same PIDs alive through the swap, each ends once).
#   robot_swap.sh BIN_DIR DOMAIN TASK_FILE
set -uo pipefail
source "$(dirname "$0")/../../../tests/system/common.sh"
BIN="$1" DOMAIN="$2" TASK="$3"
WORK="$(mktemp -d /tmp/wmr-swap-XXXXXX)"
LOG_TAIL=8
source "$(dirname "$0")/../../../tests/system/processes.sh" || exit 1
c=(--mode realtime --profile ideal --domain "$DOMAIN")

start controller "$BIN/wmr-controller" "${c[@]}" --robot mario --robot luigi --initial-pose-from "$TASK"
for r in mario luigi; do
  start "odometry_$r" "$BIN/wmr-odometry" "${c[@]}" --robot $r --initial-pose-from "$TASK"
  start "planner_$r" "$BIN/wmr-planner" "${c[@]}" --robot $r
  start "supervisor_$r" "$BIN/wmr-supervisor" "$TASK" "${c[@]}" --robot $r
done
# Every robot starts once its readers are up (clock: controller + planner; encoders: odometry)
# and the controller's wheel_cmd writer matched: --wait-readers, no fixed sleep.
w=(--wait-readers --wait-for 2 --wait-for-encoders 1)
start robot_luigi "$BIN/wmr-robot" "${c[@]}" "${w[@]}" --robot luigi --initial-pose-from "$TASK" \
  --report "$WORK/luigi.json"
start robot_mario_1 "$BIN/wmr-robot" "${c[@]}" "${w[@]}" --robot mario --initial-pose-from "$TASK" \
  --report "$WORK/mario_1.json"
others=(controller odometry_mario odometry_luigi planner_mario planner_luigi supervisor_mario
        supervisor_luigi robot_luigi)

# The scenario: swap 1.5 s (30 periods) after the first robot was served (a delay of the
# scenario, not a wait for an event).
served() {  # served NAME: waits up to 20 s for its first accepted command
  for _ in $(seq 200); do
    grep -q "first command accepted" "$WORK/$1.log" && return 0
    alive "$1" || return 1
    sleep 0.1
  done
  return 1
}
served robot_mario_1 || die "the first mario robot was not served in 20 s"
sleep 1.5
kill -TERM "$(pid robot_mario_1)"
wait "$(pid robot_mario_1)"; rc=$?
[[ $rc -eq 0 ]] || die "the first mario robot exited with $rc after SIGTERM"
for n in "${others[@]}"; do alive "$n" || die "$n ended when the robot was stopped"; done
pose="$(/usr/bin/python3 -c 'import json,sys; p=json.load(open(sys.argv[1]))["true_pose"]; print("%r,%r,%r" % (p["x"], p["y"], p["theta"]))' "$WORK/mario_1.json")" \
  || die "no report of the first mario robot"
start robot_mario_2 "$BIN/wmr-robot" "${c[@]}" "${w[@]}" --robot mario --resume --initial-pose "$pose" \
  --report "$WORK/mario_2.json"
served robot_mario_2 || die "the new mario robot was not served in 20 s"
for n in "${others[@]}"; do alive "$n" || die "$n ended after the new robot started"; done

# Both tasks must succeed (the supervisors exit 0), within 40 s.
for r in mario luigi; do
  for _ in $(seq 400); do alive "supervisor_$r" || break; sleep 0.1; done
  alive "supervisor_$r" && die "supervisor_$r did not finish in 40 s"
  wait "$(pid "supervisor_$r")"; rc=$?
  [[ $rc -eq 0 ]] || die "the task of $r failed (supervisor exit $rc)"
done
# Robots, controller and planners end by themselves at the idle task; the odometry (real time:
# it outlives a robot) is stopped here.
for n in robot_mario_2 robot_luigi controller planner_mario planner_luigi; do
  for _ in $(seq 50); do alive "$n" || break; sleep 0.1; done
  alive "$n" && die "$n did not end at the idle task"
  wait "$(pid "$n")"; rc=$?
  [[ $rc -eq 0 ]] || die "$n exited with $rc"
done
for r in mario luigi; do
  kill -TERM "$(pid "odometry_$r")"; wait "$(pid "odometry_$r")"
done
grep -q "from 2 encoder writer(s)" "$WORK/odometry_mario.log" || die "odometry_mario did not re-baseline on the new robot"
grep -q "from 1 encoder writer(s)" "$WORK/odometry_luigi.log" || die "odometry_luigi saw another writer"
for n in controller odometry_mario odometry_luigi planner_mario planner_luigi; do
  [[ $(grep -c "\] exit " "$WORK/$n.log") -eq 1 ]] || die "$n did not run exactly once"
done
/usr/bin/python3 - "$WORK/mario_1.json" "$WORK/mario_2.json" "$WORK/luigi.json" <<'PY' || die "the new robot was not served"
import sys as _sys
def check(ok, *why):  # an explicit verdict: assert is a no-op under PYTHONOPTIMIZE
    if not ok:
        _sys.exit("FAIL: " + " ".join(str(w) for w in why))
import json, sys
a, b, l = (json.load(open(f)) for f in sys.argv[1:4])
print("first mario: periods %d..%d, %d accepted; new mario: periods %d..%d, %d accepted, "
      "%d reports answered; luigi: %d periods, %d accepted"
      % (a["first_period"], a["next_period"] - 1, a["commands"]["accepted"], b["first_period"],
         b["next_period"] - 1, b["commands"]["accepted"], b["sense_to_actuate_us"]["count"],
         l["periods"], l["commands"]["accepted"]))
check(a["first_period"] == 0 and a["commands"]["accepted"] >= 20, a)
check(a["next_period"] - 2 <= b["first_period"] <= a["next_period"], (a["next_period"], b["first_period"]))
check(b["periods"] >= 20 and b["commands"]["accepted"] >= 20, b)
check(b["sense_to_actuate_us"]["count"] >= 0.9 * b["periods"], b)  # a loaded VM misses a few
check(all(b["commands"][r] == 0 for r in ("non_finite", "out_of_range", "out_of_sequence")), b)
check(l["first_period"] == 0 and l["commands"]["accepted"] >= 100, l)
PY
shm_check || fail "Fast DDS files left in /dev/shm"
echo OK
