#!/usr/bin/env bash
# Kill a component (SIGKILL) at a random moment of a run and check what docs/RELIABILITY.md says
# happens (ctest system.faults.*). In a /dev/shm of its own (own_dev_shm: root, else skipped).
#   faults.sh BIN_DIR realtime COMPONENT   forward_parking_polar in real time, every component
#       under restart: on-failure (wmr run --restart). The killed one comes back; when it was on
#       the command path the robot's watchdog stopped the wheels within 3 periods (150 ms) of the
#       kill; the run ends as the table says (0: the goal is reached; supervisor: 1, by rule).
#   faults.sh BIN_DIR lockstep COMPONENT   the eight in lockstep, no restarts: the launcher stops
#       the rest at once, wmr run exits 3 within 5 s of the kill.
#   faults.sh BIN_DIR launcher             wmr run itself is killed in real time: its components
#       get SIGTERM (PR_SET_PDEATHSIG) and end within 5 s.
# Every case: every process the launcher started is gone, nothing is left in /dev/shm, and the
# recording opens (wmr info).
set -uo pipefail
source "$(dirname "$0")/common.sh"
own_dev_shm "$@"
BIN="$1" MODE="$2" VICTIM="${3:-}"
TASKS="$(cd "$(dirname "$0")/../../deploy/tasks" && pwd)"
WORK="$(mktemp -d /tmp/wmr-faults-XXXXXX)"
RUN_PID=""
cleanup() {
  [[ -n "$RUN_PID" ]] && kill -TERM "$RUN_PID" 2>/dev/null
  wait 2>/dev/null
  [[ -n "${KEEP:-}" ]] || rm -rf "$WORK"
}
trap cleanup EXIT
die() { tail -n 60 "$WORK/run.log" >&2; fail "$@"; }
now_ns() { date +%s%N; }
child_of() {  # child_of PID NAME: the PID of the launcher's child process NAME
  pgrep -P "$1" -x "$2" | head -1
}
started_pids() { grep -o 'started [a-z]* (pid [0-9]*)' "$WORK/run.log" | grep -o '[0-9]*)' | tr -d ')'; }
all_gone() {  # every process the launcher started has ended (waits up to 5 s)
  local p left
  for _ in $(seq 50); do
    left=""
    for p in $(started_pids); do kill -0 "$p" 2>/dev/null && left+=" $p"; done
    [[ -z "$left" ]] && return 0
    sleep 0.1
  done
  echo "still running:$left" >&2
  return 1
}
shm_empty() {  # nothing of Fast DDS in this test's own /dev/shm
  local left
  left="$(fastdds_shm_files /dev/shm | tr '\n' ' ')"
  [[ -z "$left" ]] || { echo "left in /dev/shm: $left" >&2; return 1; }
}
wait_for_line() {  # wait_for_line REGEX SECONDS
  for _ in $(seq $(( $2 * 10 ))); do
    grep -qE "$1" "$WORK/run.log" && return 0
    sleep 0.1
  done
  return 1
}

case "$MODE" in
realtime)
  # The recorder on Cyclone when it is the victim: a Fast DDS 2.9 process started again after a
  # SIGKILL can hang at start on the shared-memory port its predecessor left, most often the
  # recorder's, the busiest reader (seen 2 times in about 10 loaded runs; docs/RELIABILITY.md).
  backend_of=()
  [[ "$VICTIM" == recorder ]] && backend_of=(--backend-of recorder=cyclonedds)
  "$BIN/wmr-run" "$TASKS/forward_parking_polar.yaml" --mode realtime --record "$WORK/rec.db" \
    --restart robot,odometry,planner,controller,supervisor,recorder "${backend_of[@]}" \
    > "$WORK/run.log" 2>&1 &
  RUN_PID=$!
  wait_for_line "first command accepted" 20 || die "the run did not start"
  # A random moment 1.5–4 s into the parking (it takes about 10 s).
  sleep "$(/usr/bin/python3 -c 'import random; print(round(1.5 + 2.5 * random.random(), 3))')"
  victim="$(child_of "$RUN_PID" "wmr-$VICTIM")"
  [[ -n "$victim" ]] || die "no wmr-$VICTIM under the launcher"
  t="$EPOCHREALTIME"  # bash's clock, read right before the builtin kill
  kill -KILL "$victim"
  killed_at="${t/./}000"
  wait "$RUN_PID"; rc=$?
  RUN_PID=""
  cat "$WORK/run.log" | grep -v "\[info\]" | tail -n 40
  grep -q "$VICTIM killed by signal 9" "$WORK/run.log" || die "the launcher did not see the kill"
  grep -q "restarting $VICTIM in" "$WORK/run.log" || die "$VICTIM was not restarted"
  expected=0
  [[ "$VICTIM" == supervisor ]] && expected=1  # by rule: it stops the robot, the run fails
  [[ $rc -eq $expected ]] || die "wmr run exited with $rc, expected $expected"
  if [[ "$VICTIM" == odometry || "$VICTIM" == controller ]]; then
    # On the command path: the watchdog stopped the wheels, within 3 periods of the kill.
    /usr/bin/python3 - "$WORK/rec.robot.json" "$killed_at" <<'PY' || die "the wheels did not stop in time"
import json, sys
j = json.load(open(sys.argv[1]))
killed = int(sys.argv[2])
stops = [e for e in j["watchdog_events"] if e["stopped"] and e["wall_ns"] > killed - 50_000_000]
if not stops:
    sys.exit("no watchdog stop after the kill: %s" % j["watchdog_events"])
after_ms = (stops[0]["wall_ns"] - killed) / 1e6
again = [e for e in j["watchdog_events"] if not e["stopped"] and e["wall_ns"] > stops[0]["wall_ns"]]
print("wheels stopped by the watchdog %.1f ms after the kill (period %d); commands again %s" % (
    after_ms, stops[0]["period"],
    "%.0f ms after the kill" % ((again[0]["wall_ns"] - killed) / 1e6) if again else "never"))
# 3 periods, and 30 ms for the robot's own wake-up on a loaded machine.
sys.exit(0 if after_ms <= 150 + 30 else "more than 3 periods (150 ms) + 30 ms")
PY
  fi
  # Who noticed over DDS, and when (docs/RELIABILITY.md, "Who notices"): the survivor's log line
  # within the radio deadline (75 ms), plus 150 ms for a loaded machine. (The liveliness of the
  # `state` topics is not asserted: Fast DDS 2.9 did not report a killed writer within the run.)
  case "$VICTIM" in
    controller) notice="robot|mario/wheel_cmd: nothing within its deadline|75" ;;
    robot) notice="odometry|mario/encoders: nothing within its deadline|75" ;;
    *) notice="" ;;
  esac
  if [[ -n "$notice" ]]; then
    /usr/bin/python3 - "$WORK/run.log" "$killed_at" "$notice" <<'PY' || die "nobody noticed in time"
import datetime, re, sys
log, killed, notice = sys.argv[1], int(sys.argv[2]), sys.argv[3]
who, text, bound = notice.split("|")
kill = datetime.datetime.fromtimestamp(killed / 1e9)
for line in open(log):
    m = re.match(r"^(\w+) +\| \[(\d\d):(\d\d):(\d\d)\.(\d\d\d)\] .*" + re.escape(text), line)
    if not m or m.group(1) != who:
        continue
    h, mi, se, ms = (int(g) for g in m.groups()[1:])
    at = kill.replace(hour=h, minute=mi, second=se, microsecond=ms * 1000)
    after = (at - kill).total_seconds() * 1e3
    if after < -5:
        continue  # an earlier notice (a late sample before the kill)
    print("%s noticed %.0f ms after the kill: %s" % (who, after, text))
    sys.exit(0 if after <= float(bound) + 150 else "later than %s ms + 150 ms" % bound)
sys.exit("no '%s' from %s after the kill" % (text, who))
PY
  fi
  if [[ "$VICTIM" == recorder ]]; then
    [[ -e "$WORK/rec.1.db" ]] || die "the restarted recorder made no second part"
  fi
  ;;
lockstep)
  "$BIN/wmr-run" "$TASKS/eight_matched.yaml" --record "$WORK/rec.db" > "$WORK/run.log" 2>&1 &
  RUN_PID=$!
  wait_for_line "lockstep: clock readers" 20 || die "the run did not start"
  sleep "$(/usr/bin/python3 -c 'import random; print(round(0.1 + 0.6 * random.random(), 3))')"
  victim="$(child_of "$RUN_PID" "wmr-$VICTIM")"
  [[ -n "$victim" ]] || die "no wmr-$VICTIM under the launcher (the run ended first?)"
  t="$EPOCHREALTIME"
  kill -KILL "$victim"
  killed_at="${t/./}000"
  wait "$RUN_PID"; rc=$?
  ended_at="$(now_ns)"
  RUN_PID=""
  grep -v "\[info\]" "$WORK/run.log" | tail -n 20
  grep -q "$VICTIM killed by signal 9" "$WORK/run.log" || die "the launcher did not see the kill"
  [[ $rc -eq 3 ]] || die "wmr run exited with $rc, expected 3 (a component died)"
  echo "wmr run ended $(( (ended_at - killed_at) / 1000000 )) ms after the kill"
  (( ended_at - killed_at < 5000000000 )) || die "more than 5 s to stop the rest"
  ;;
launcher)
  "$BIN/wmr-run" "$TASKS/forward_parking_polar.yaml" --mode realtime --record "$WORK/rec.db" \
    > "$WORK/run.log" 2>&1 &
  RUN_PID=$!
  wait_for_line "first command accepted" 20 || die "the run did not start"
  sleep 2
  kill -KILL "$RUN_PID"
  wait "$RUN_PID" 2>/dev/null
  RUN_PID=""
  ;;
*) fail "unknown mode '$MODE': expected realtime, lockstep or launcher" ;;
esac

all_gone || die "processes left after the run"
shm_empty || die "Fast DDS files left in /dev/shm"
"$BIN/wmr-recording" info "$WORK/rec.db" > "$WORK/info.txt" 2>&1 ||
  { cat "$WORK/info.txt"; die "the recording does not open"; }
grep -E "parts|samples" "$WORK/info.txt" | head -3
echo OK
