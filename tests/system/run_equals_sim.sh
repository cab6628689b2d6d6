#!/usr/bin/env bash
# A distributed lockstep run gives exactly what the in-process simulator gives: every number of
# `wmr-run TASK --mode lockstep --json` equals `wmr-sim --task TASK --json` (same profile, seed).
#   run_equals_sim.sh BIN_DIR DOMAIN|auto TASK_FILE PROFILE EXPECTED_EXIT [wmr-run options...]
# (auto: wmr-run picks a free domain)
# WMR_TRUNCATED_ERRORS=1: a refusal's text may be cut at string<128>; WMR_UPLINK_LOSSES_ONLY=1:
# frames_lost may count the uplink only (the radio loses frames). Everything else stays exact.
set -uo pipefail
source "$(dirname "$0")/common.sh"
BIN="$1" DOMAIN="$2" TASK="$3" PROFILE="$4" EXPECT="$5"
shift 5
[[ " $* " == *" --hosts netns "* ]] && require_netns
WORK="$(mktemp -d /tmp/wmr-systest-XXXXXX)"
# Kept when the test fails (the recording and the components' launch.log tell why).
trap 'if [[ ${KEEP:-0} == 1 ]]; then echo "kept $WORK" >&2; else rm -rf "$WORK"; fi' EXIT
fail_keep() { KEEP=1; fail "$@"; }

SIM_SETS=()  # the run's --set options apply to the simulator too
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  [[ "${args[i]}" == --set ]] && SIM_SETS+=(--set "${args[i + 1]}")
done
"$BIN/wmr-sim" --task "$TASK" --profile "$PROFILE" "${SIM_SETS[@]}" --json > "$WORK/sim.json"
sim_rc=$?
start=$(date +%s.%N)
DOMAIN_ARGS=()
[[ "$DOMAIN" != auto ]] && DOMAIN_ARGS=(--domain "$DOMAIN")
"$BIN/wmr-run" "$TASK" --mode lockstep --profile "$PROFILE" "${DOMAIN_ARGS[@]}" --json --quiet \
  --record "$WORK/rec.db" "$@" > "$WORK/run.json" 2> "$WORK/run.err"
run_rc=$?
wall=$(echo "$(date +%s.%N) - $start" | bc)
echo "wmr-run $(basename "$TASK") $PROFILE $*: exit $run_rc in ${wall} s wall"
tail -n 1 "$WORK/run.err"
[[ $sim_rc -eq $EXPECT ]] || fail "wmr-sim exited with $sim_rc, expected $EXPECT"
if [[ $run_rc -ne $EXPECT ]]; then
  cat "$WORK/run.err" >&2
  fail_keep "wmr-run exited with $run_rc, expected $EXPECT"
fi
if [[ "${WMR_TRUNCATED_ERRORS:-0}" == 1 || -n "${WMR_UPLINK_LOSSES_ONLY:-}" ]]; then
  # A refusal's text travels in task_status.message (string<128>): the run's ended_by is the
  # simulator's cut at that bound; every other value must be equal.
  /usr/bin/python3 - "$WORK/sim.json" "$WORK/run.json" <<'PY' || fail_keep "the distributed run differs from wmr-sim"
import sys as _sys
def check(ok, *why):  # an explicit verdict: assert is a no-op under PYTHONOPTIMIZE
    if not ok:
        _sys.exit("FAIL: " + " ".join(str(w) for w in why))
import json, sys
sim, run = (json.load(open(f)) for f in sys.argv[1:3])
for a, b in zip(sim["steps"], run["steps"]):
    if a["ended_by"].startswith("error: ") and a["ended_by"] != b["ended_by"]:
        check(len(b["ended_by"]) >= 128 and a["ended_by"].startswith(b["ended_by"]), (a, b))
        print("ended_by cut at the message bound:", len(a["ended_by"]), "->", len(b["ended_by"]))
        b["ended_by"] = a["ended_by"]
import os
if os.environ.get("WMR_TRUNCATED_ERRORS") == "1":
    # A law that refuses to start ends the run at once: the robot process has already begun the
    # next period and applies the controller's stop command there, one accepted command more than
    # the simulator, which stops at the step. Refusals and watchdog stops must be equal.
    g, h = sim["guard"], run["guard"]
    check(h["accepted"] in (g["accepted"], g["accepted"] + 1), "guard.accepted", g, h)
    check({k: v for k, v in g.items() if k != "accepted"} ==
          {k: v for k, v in h.items() if k != "accepted"}, "guard", g, h)
    run["guard"] = g
if os.environ.get("WMR_UPLINK_LOSSES_ONLY"):
    # frames_lost: the run sees the uplink's losses (unmeasured periods) only; the downlink's stay
    # inside the robot process. Every other value must be equal.
    check(0 < run["frames_lost"] <= sim["frames_lost"], (run["frames_lost"], sim["frames_lost"]))
    print("frames_lost: sim (both ways) %d, run (uplink) %d" % (sim["frames_lost"], run["frames_lost"]))
    run["frames_lost"] = sim["frames_lost"]
if sim != run:
    for k in sim:
        if sim[k] != run.get(k):
            print("differs:", k, sim[k], run.get(k), file=sys.stderr)
    sys.exit(1)
PY
elif ! cmp -s "$WORK/sim.json" "$WORK/run.json"; then
  diff "$WORK/sim.json" "$WORK/run.json" >&2
  fail_keep "the distributed run differs from wmr-sim"
fi
# wmr-run's exit code comes from the recording; the supervisor's (the launcher's) must agree.
grep -q "disagrees" "$WORK/run.err" && fail_keep "$(grep disagrees "$WORK/run.err")"
shm_check || fail "Fast DDS files left in /dev/shm"
if [[ -n "${WMR_TAMPER_PERIOD:-}" ]]; then
  # The report comes from what was published: --from-recording gives the same JSON again, and a
  # control_state whose reference is no reference{j} the planner sent (tampered here, period
  # WMR_TAMPER_PERIOD of a track step) is refused, naming the period, not reported.
  "$BIN/wmr-run" "$TASK" --from-recording "$WORK/rec.db" --mode lockstep --profile "$PROFILE" \
    "${SIM_SETS[@]}" --json > "$WORK/again.json" 2> "$WORK/again.err" || { cat "$WORK/again.err" >&2; fail_keep "--from-recording failed"; }
  # Every number but the guard's: a live run takes those from the robot's own --report, the
  # recording only has its last robot_status, which may come after the recorder stopped.
  /usr/bin/python3 - "$WORK/run.json" "$WORK/again.json" <<'PY' || fail_keep "--from-recording reports another JSON"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
a.pop("guard"); b.pop("guard")
if a != b:
    sys.exit("differs: %s" % sorted(k for k in a if a[k] != b.get(k)))
PY
  cp "$WORK/rec.db" "$WORK/tampered.db"
  sqlite3 "$WORK/tampered.db" "UPDATE \"mario/control_state\" SET ref_x = ref_x + 0.001 WHERE seq = $WMR_TAMPER_PERIOD" \
    || fail "cannot tamper with the recording"
  "$BIN/wmr-run" "$TASK" --from-recording "$WORK/tampered.db" --mode lockstep --profile "$PROFILE" \
    "${SIM_SETS[@]}" --json > /dev/null 2> "$WORK/tampered.err" && fail_keep "a tampered control_state was reported"
  grep -q "period $WMR_TAMPER_PERIOD: control_state says the law was given" "$WORK/tampered.err" \
    || { cat "$WORK/tampered.err" >&2; fail_keep "the refusal does not name period $WMR_TAMPER_PERIOD"; }
  echo "tampered control_state{$WMR_TAMPER_PERIOD} refused: $(tail -n 1 "$WORK/tampered.err")"
fi
echo "OK: identical JSON ($(wc -l < "$WORK/run.json") lines)"
