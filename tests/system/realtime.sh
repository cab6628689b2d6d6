#!/usr/bin/env bash
# The same processes in real time (20 Hz loops on the monotonic clock): the task succeeds and its
# outcome is the simulator's within a few periods (the first periods may pass before every process
# listens; real-time scheduling is not bit-exact).
#   realtime.sh BIN_DIR DOMAIN TASK_FILE
set -uo pipefail
source "$(dirname "$0")/common.sh"
BIN="$1" DOMAIN="$2" TASK="$3"
WORK="$(mktemp -d /tmp/wmr-systest-XXXXXX)"
trap 'rm -rf "$WORK"' EXIT
"$BIN/wmr-sim" --task "$TASK" --json > "$WORK/sim.json" || fail "wmr-sim failed"
"$BIN/wmr-run" "$TASK" --mode realtime --domain "$DOMAIN" --json --quiet > "$WORK/run.json" \
  2> "$WORK/run.err"
rc=$?
cat "$WORK/run.err"
[[ $rc -eq 0 ]] || fail "wmr-run --mode realtime exited with $rc"
/usr/bin/python3 - "$WORK/sim.json" "$WORK/run.json" <<'PY' || fail "real-time run too far from wmr-sim"
import sys as _sys
def check(ok, *why):  # an explicit verdict: assert is a no-op under PYTHONOPTIMIZE
    if not ok:
        _sys.exit("FAIL: " + " ".join(str(w) for w in why))
import json, sys
sim, run = (json.load(open(f)) for f in sys.argv[1:3])
print("duration sim %.2f s, real time %.2f s; final error sim %s, real time %s"
      % (sim["duration_s"], run["duration_s"], sim["final_error"], run["final_error"]))
check(run["ok"] and [s["ended_by"] for s in run["steps"]] == [s["ended_by"] for s in sim["steps"]])
check(abs(run["duration_s"] - sim["duration_s"]) <= 0.5)
check(abs(run["path_m"] - sim["path_m"]) <= 0.05)
PY
shm_check || fail "Fast DDS files left in /dev/shm"
echo OK
