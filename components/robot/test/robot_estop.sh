#!/usr/bin/env bash
# The emergency stop in real time (ctest components.robot.estop; docs/SECURITY.md):
# 1. a real-time run of TASK (controller, odometry, planner, robot, supervisor, recorder); about
#    1 s after the robot was first served, `wmr-estop` raises the stop (and holds it). Checks: the
#    robot obeyed it within one period of its publication (its --report: the period E it was
#    seen in and the delay from the sample's source stamp); the recorded ground truth shows the
#    robot moving before E and standing still, twist zero, from E + 1 on; the supervisor failed
#    with exit 1 and the task_status "emergency stop by <source>: <reason>"; robot_status says
#    engaged from E, naming the sample (estop_seq) the tool's acknowledgement matched.
# 2. latched for late joiners: with the stop still held, a new robot starts against a steady
#    controller (wmr-robot-probe --steady): it is stopped from its first period, refuses every
#    command (estopped), never moves.
# 3. released: `wmr-estop --release` is acknowledged, the holder exits 0, and the new robot
#    accepts commands and moves from the period of the release on.
#   robot_estop.sh BIN_DIR DOMAIN TASK_FILE
set -uo pipefail
source "$(dirname "$0")/../../../tests/system/common.sh"
BIN="$1" DOMAIN="$2" TASK="$3"
WORK="$(mktemp -d /tmp/wmr-estop-XXXXXX)"
source "$(dirname "$0")/../../../tests/system/processes.sh" || exit 1
c=(--mode realtime --profile ideal --domain "$DOMAIN")
wait_log() {  # wait_log NAME TEXT SECONDS: until NAME's log has TEXT
  for _ in $(seq $(($3 * 20))); do
    grep -q -- "$2" "$WORK/$1.log" && return 0
    sleep 0.05
  done
  return 1
}
ends() {  # ends NAME SECONDS: waits for NAME to exit; its exit code in $rc ("timeout")
  for _ in $(seq $(($2 * 10))); do alive "$1" || break; sleep 0.1; done
  if alive "$1"; then rc=timeout; return; fi
  wait "$(pid "$1")"; rc=$?
}
SOURCE=estop-test REASON="person in the arena"

# 1. The run, the stop raised mid-run.
start recorder "$BIN/wmr-recorder" "${c[@]}" --out "$WORK/run.db"
wait_log recorder "recording" 20 || die "the recorder did not start"
start controller "$BIN/wmr-controller" "${c[@]}" --initial-pose-from "$TASK"
start odometry "$BIN/wmr-odometry" "${c[@]}" --initial-pose-from "$TASK"
start planner "$BIN/wmr-planner" "${c[@]}"
start supervisor "$BIN/wmr-supervisor" "$TASK" "${c[@]}"
start robot1 "$BIN/wmr-robot" "${c[@]}" --wait-readers --wait-for 3 --wait-for-encoders 2 \
  --initial-pose-from "$TASK" --report "$WORK/robot1.json"
wait_log robot1 "first command accepted" 20 || die "the robot was not served in 20 s"
sleep 1  # the scenario: mid-run (a delay of the scenario, not a wait for an event)
start holder "$BIN/wmr-estop" --domain "$DOMAIN" --source "$SOURCE" --reason "$REASON"
wait_log holder "acknowledged by the robot" 10 || die "the robot did not acknowledge the stop"
ends supervisor 10
[[ "$rc" == 1 ]] || die "the supervisor exit code is $rc during an emergency stop, expected 1"
for n in robot1 controller planner; do
  ends "$n" 10
  [[ "$rc" == 0 ]] || die "$n: exit $rc after the idle task (expected 0)"
done
kill -TERM "$(pid odometry)"; wait "$(pid odometry)"
# The recorder matches the holder's writer on its own schedule (discovery of a new participant
# can take more than a second on a loaded machine): stop it once the stop is in the recording
# (committed at least once a second, readable beside the running writer: WAL).
stop_recorded() {
  /usr/bin/python3 -c 'import sqlite3, sys
n = sqlite3.connect(sys.argv[1]).execute("select count(*) from \"mario/emergency_stop\"").fetchone()[0]
sys.exit(0 if n else 1)' "$WORK/run.db" 2>/dev/null
}
for _ in $(seq 200); do stop_recorded && break; sleep 0.05; done
kill -TERM "$(pid recorder)"; wait "$(pid recorder)" || die "the recorder failed"
alive holder || die "the holder ended before the release"

/usr/bin/python3 - "$WORK/robot1.json" "$WORK/run.db" "$SOURCE" "$REASON" <<'PY' || die "the stop was not obeyed"
import sys as _sys
def check(ok, *why):  # an explicit verdict: assert is a no-op under PYTHONOPTIMIZE
    if not ok:
        _sys.exit("FAIL: " + " ".join(str(w) for w in why))
import json, sqlite3, sys
rep = json.load(open(sys.argv[1]))
db = sqlite3.connect(sys.argv[2])
source, reason = sys.argv[3], sys.argv[4]
ev = rep["emergency_stops"]
check(len(ev) == 1 and ev[0]["engaged"] and ev[0]["source"] == source, ev)
E, latency_us = ev[0]["period"], ev[0]["latency_us"]
period_us = rep["period_s"] * 1e6
# Checked at the start of every period: at most one period after it was written (+ 25 ms of
# wake-up jitter and delivery on a loaded 2-core machine).
check(0 <= latency_us <= period_us + 25e3, "obeyed", latency_us, "us after it was written")
check(rep["estop_engaged"], rep)  # commands refused while held: part 2
gt = {s: (v, w, x, y, t) for s, v, w, x, y, t in
      db.execute('select seq, v, omega, x, y, theta from "mario/ground_truth"')}
last = max(gt)
# The supervisor's idle task ends the run at once (part 2 holds a robot still for 30 periods).
check(last >= E, "no ground truth of the stop period", E, last)
check(gt[E - 1][0] != 0.0, "not moving before the stop", gt[E - 1])
for k in range(E + 1, last + 1):
    check(k in gt, "ground truth", k, "missing")
    check(gt[k][0] == 0.0 and gt[k][1] == 0.0, "moving at", k, "after the stop at", E, gt[k])
    check(gt[k][2:] == gt[E + 1][2:], "the pose changed at", k, gt[k])
msgs = [m for (m,) in db.execute(
    "select message from \"mario/task_status\" where source = 'supervisor' and state = 'failed'")]
check(msgs == [f"emergency stop by {source}: {reason}"], msgs)
st = db.execute('select estop_engaged, estop_period, estop_source, estop_seq, estopped from '
                '"mario/robot_status" where estop_engaged = 1 order by rowid').fetchall()
check(st and st[0][1] == E and st[0][2] == source and st[0][3] != 0, st)
es = db.execute('select engaged, seq, source from "mario/emergency_stop"').fetchall()
check(es == [(1, st[0][3], source)], "recorded stop", es, st[0])
print(f"stop seen in period {E}, {latency_us / 1e3:.1f} ms after it was written; still for "
      f"{last - E} periods; {rep['commands']['estopped']} commands refused")
PY

# 2. A robot that joins while the stop is held.
start robot2 "$BIN/wmr-robot" "${c[@]}" --wait-readers --wait-for 1 --wait-for-encoders 0 \
  --report "$WORK/robot2.json"
# The scenario: robot2 knows the holder before it can start (it starts when the probe's clock
# reader matches); a holder discovered only later is obeyed from the period it arrives in.
sleep 1
start probe "$BIN/wmr-robot-probe" "${c[@]}" --steady --periods 100000 --out "$WORK/probe.json"
wait_log robot2 "emergency stop by $SOURCE" 20 || die "the new robot did not get the held stop"
sleep 1.5  # the scenario: 30 periods of commands refused
# 3. Released.
"$BIN/wmr-estop" --release --domain "$DOMAIN" --source "$SOURCE" > "$WORK/release.log" 2>&1 \
  || die "the release was not acknowledged (exit $?)"
ends holder 10
[[ "$rc" == 0 ]] || die "the holder: exit $rc after the release"
sleep 1  # the scenario: 20 periods free
kill -TERM "$(pid probe)"; ends probe 10; [[ "$rc" == 0 ]] || die "probe: exit $rc"
kill -TERM "$(pid robot2)"; ends robot2 10; [[ "$rc" == 0 ]] || die "robot2: exit $rc"

/usr/bin/python3 - "$WORK/robot2.json" "$WORK/probe.json" "$SOURCE" <<'PY' || die "late joiner / release"
import sys as _sys
def check(ok, *why):
    if not ok:
        _sys.exit("FAIL: " + " ".join(str(w) for w in why))
import json, sys
rep, probe = (json.load(open(f)) for f in sys.argv[1:3])
ev = rep["emergency_stops"]
check(len(ev) == 2 and ev[0]["engaged"] and not ev[1]["engaged"], ev)
P0, P1 = ev[0]["period"], ev[1]["period"]
check(P0 == rep["first_period"], "held stop obeyed from period", P0, "not the first", rep["first_period"])
c = rep["commands"]
check(c["estopped"] >= 10 and c["accepted"] >= 10 and not rep["estop_engaged"], c)
gt = {row[0]: row for row in probe["ground_truth"]}
check(gt and min(gt) <= P1 - 10 and max(gt) >= P1 + 10, "ground truth around the release", P1, min(gt), max(gt))
for k in sorted(gt):
    if k <= P1:
        check(gt[k][1] == 0.0 and gt[k][2] == 0.0 and gt[k][3:] == [0.0, 0.0, 0.0], "moved while stopped", gt[k])
check(any(gt[k][1] > 0.0 for k in gt if k > P1), "no motion after the release")
print(f"late robot: stopped from its first period {P0}, released at {P1}; "
      f"{c['estopped']} refused, {c['accepted']} accepted after")
PY
shm_check || fail "Fast DDS files left in /dev/shm"
echo OK
