#!/usr/bin/env bash
# A lockstep fleet run equals N in-process runs, robot by robot (docs/FLEET.md): every robot's
# report in `wmr-run --fleet FLEET --mode lockstep --json` equals `wmr-sim --task <its task> --seed
# <seed + its index> --json`. Also: a fleet file's error names the file and line, and refusals.
#   fleet_equals_sim.sh BIN_DIR FLEET_FILE PROFILE EXPECTED_EXIT [wmr-run options...]
set -uo pipefail
source "$(dirname "$0")/common.sh"
BIN="$1" FLEET="$2" PROFILE="$3" EXPECT="$4"
shift 4
WORK="$(mktemp -d /tmp/wmr-systest-XXXXXX)"
trap 'if [[ ${KEEP:-0} == 1 ]]; then echo "kept $WORK" >&2; else rm -rf "$WORK"; fi' EXIT
fail_keep() { KEEP=1; fail "$@"; }

SEED=7
SIM_SETS=()  # the run's --set options apply to the simulator too
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  [[ "${args[i]}" == --set ]] && SIM_SETS+=(--set "${args[i + 1]}")
done
export SIM_SETS_TEXT="${SIM_SETS[*]}"
start=$(date +%s.%N)
"$BIN/wmr-run" --fleet "$FLEET" --mode lockstep --profile "$PROFILE" --seed $SEED --json --quiet \
  --record "$WORK/rec.db" "$@" > "$WORK/run.json" 2> "$WORK/run.err"
run_rc=$?
echo "wmr-run --fleet $(basename "$FLEET") $PROFILE $*: exit $run_rc in $(echo "$(date +%s.%N) - $start" | bc) s"
tail -n 2 "$WORK/run.err"
if [[ $run_rc -ne $EXPECT ]]; then
  cat "$WORK/run.err" >&2
  fail_keep "wmr-run --fleet exited with $run_rc, expected $EXPECT"
fi
/usr/bin/python3 - "$BIN" "$FLEET" "$PROFILE" "$SEED" "$WORK/run.json" <<'PY' || fail_keep "a robot of the fleet differs from its in-process run"
import json, os, re, subprocess, sys
bin_dir, fleet, profile, seed, run_file = sys.argv[1:6]
# The fleet files of this test write each robot as {name: N, task: T} on one line.
robots = re.findall(r"\{name:\s*(\w+),\s*task:\s*([^,}\s]+)", open(fleet).read())
run = json.load(open(run_file))
if len(run) != len(robots) or len(robots) < 2:
    sys.exit("FAIL: %d robots reported, %d in %s" % (len(run), len(robots), fleet))
uplink_lost = 0
for i, ((name, task), got) in enumerate(zip(robots, run)):
    if got["robot"] != name:
        sys.exit("FAIL: robot %d is %s, expected %s" % (i, got["robot"], name))
    task = os.path.join(os.path.dirname(fleet), task)
    sim = subprocess.run([os.path.join(bin_dir, "wmr-sim"), "--task", task, "--profile", profile,
                          "--seed", str(int(seed) + i), "--json"] +
                         os.environ["SIM_SETS_TEXT"].split(), capture_output=True, text=True)
    expected = json.loads(sim.stdout)
    # frames_lost: the run sees the uplink's losses (its unmeasured periods, Clock::unmeasured)
    # only; the downlink's stay inside the robot process. Every other value must be equal.
    lost_sim, lost_run = expected.get("frames_lost", 0), got["run"].get("frames_lost", 0)
    if not lost_run <= lost_sim:
        sys.exit("FAIL: %s: %d frames lost in the run, %d in wmr sim" % (name, lost_run, lost_sim))
    uplink_lost += lost_run
    got["run"]["frames_lost"] = lost_sim
    if got["run"] != expected:
        for key in expected:
            if expected[key] != got["run"].get(key):
                sys.exit("FAIL: %s (%s): '%s' differs from wmr sim:\n  sim %s\n  run %s" % (
                    name, os.path.basename(task), key, str(expected[key])[:400],
                    str(got["run"].get(key))[:400]))
        sys.exit("FAIL: %s differs from wmr sim" % name)
    print("%s: %s equals wmr sim --seed %d (%d steps, ok %s, frames lost: %d, %d of them "
          "uplink reports)" % (name, os.path.basename(task), int(seed) + i, len(expected["steps"]),
                               expected["ok"], lost_sim, lost_run))
if os.environ["SIM_SETS_TEXT"] and "p_loss" in os.environ["SIM_SETS_TEXT"] and uplink_lost == 0:
    sys.exit("FAIL: a lossy radio, but no robot had an unmeasured period")
PY
# Refusals, before anything starts (exit 2, naming the bad value).
printf 'fleet: f\nrobots:\n  - {name: a, task: nope.yaml}\n' > "$WORK/bad.yaml"
"$BIN/wmr-run" --fleet "$WORK/bad.yaml" > /dev/null 2> "$WORK/bad.err"
[[ $? -eq 2 ]] && grep -q "bad.yaml:3: robot 'a': .*nope.yaml" "$WORK/bad.err" \
  || { cat "$WORK/bad.err" >&2; fail "a fleet file naming a missing task was not refused by file:line"; }
"$BIN/wmr-robot" --fleet "$FLEET" --driver serial --device /dev/null > /dev/null 2> "$WORK/serial.err"
[[ $? -eq 2 ]] && grep -q "a fleet's robots are emulated" "$WORK/serial.err" \
  || { cat "$WORK/serial.err" >&2; fail "wmr-robot --fleet --driver serial was not refused"; }
"$BIN/wmr-odometry" --fleet "$FLEET" --robot x > /dev/null 2>&1
[[ $? -eq 2 ]] || fail "--fleet with --robot was not refused"
shm_check || fail "Fast DDS files left in /dev/shm"
echo "OK: every robot equals its in-process run"
