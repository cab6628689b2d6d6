#!/usr/bin/env bash
# wmr report --quick: two paper experiments on the six processes (lockstep, ideal profile, a free
# domain in 150..199 picked by wmr-run), recorded, plotted; report.md and a self-contained
# report.html with the measured rows, the paper's claims, the figures and the progress on stderr.
#   report_quick.sh BIN_DIR
set -uo pipefail
source "$(dirname "$0")/common.sh"
BIN="$1"
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
WORK="$(mktemp -d /tmp/wmr-systest-report-XXXXXX)"
trap 'if [[ ${KEEP:-0} == 1 ]]; then echo "kept $WORK" >&2; else rm -rf "$WORK"; fi' EXIT
fail_keep() { KEEP=1; fail "$@"; }

start=$(date +%s.%N)
# --retries 0: a run that breaks must fail this test, not pass on its retry.
/usr/bin/python3 "$ROOT/tools/report/wmr_report.py" --quick --retries 0 --out "$WORK/r" --wmr-run "$BIN/wmr-run" \
  > "$WORK/out" 2> "$WORK/err"
rc=$?
echo "wmr report --quick: exit $rc in $(echo "$(date +%s.%N) - $start" | bc) s wall"
cat "$WORK/err"
[[ $rc -eq 0 ]] || fail_keep "wmr report exited with $rc, expected 0"
grep -q "broke" "$WORK/err" "$WORK/r/report.md" && fail_keep "a run broke (see above)"
R="$WORK/r"
for f in report.md report.html; do [[ -s "$R/$f" ]] || fail_keep "$f missing"; done
# Progress on stderr, one [i/N] line per run start and end.
grep -q '^\[0/2\] .* eight_matched dfl \.\.\.' "$WORK/err" || fail_keep "no progress line for run 1"
grep -q '^\[2/2\] .* forward_parking polar: ok' "$WORK/err" || fail_keep "no progress line for run 2"
# The table rows, with numbers from the runs' JSON.
/usr/bin/python3 - "$R" "$ROOT/tools/report" <<'PY' || fail_keep "report.md does not hold the runs' numbers"
import sys as _sys
def check(ok, *why):  # an explicit verdict: assert is a no-op under PYTHONOPTIMIZE
    if not ok:
        _sys.exit("FAIL: " + " ".join(str(w) for w in why))
import json, sys, re
r = sys.argv[1]
sys.path.insert(0, sys.argv[2])
import wmr_report
md = open(f"{r}/report.md", encoding="utf-8").read()
for name, scenario, law in (("forward_parking_polar", "forward_parking", "polar"),
                            ("eight_matched_dfl", "eight_matched", "dfl")):
    j = json.load(open(f"{r}/runs/{name}.json"))
    check(j["profile"] == "ideal", j["profile"])
    row = [l for l in md.splitlines() if l.startswith(f"| {scenario} | {law} |")]
    check(len(row) == 1, (scenario, law, row))
    cells = [c.strip() for c in row[0].strip("|").split("|")]
    check(cells[3] == str(j["inversions"]), cells)
    check(cells[4] == f"{j['path_m']:.2f}", cells)
    check(cells[5] == f"{j['sat_v_s']:.2f}" and cells[6] == f"{j['sat_w_s']:.2f}", cells)
    if j["mean_ep_m"] is None:
        check(cells[2] == f"{j['settle_s']:.2f}", cells)
    else:
        check(cells[7] == f"{100 * j['mean_ep_m']:.2f} cm", cells)
        check(cells[8] == f"{100 * j['max_ep_m']:.2f} cm", cells)
    g = j["guard"]  # the robot's guard: refusals and watchdog stops, from the run's JSON
    check(cells[10].startswith(f"{g['refused']}") and cells[10].endswith(f" / {g['watchdog_stops']}"),
          cells)
    check(cells[12] == "✔ every number", cells)  # lockstep: the distributed run = wmr sim
    check(cells[13] == wmr_report.PAPER[(scenario, law)], "the paper's claim is not in its row", cells)
    print("row ok:", row[0][:100])
# The checked claims carry the measured numbers (not text that is a literal of the report's source).
fp = json.load(open(f"{r}/runs/forward_parking_polar.json"))
check(f"v {fp['sat_v_s']:.2f} s, ω {fp['sat_w_s']:.2f} s" in md, "the saturation claim lacks the measured numbers")
PY
for run in forward_parking_polar eight_matched_dfl; do
  n=$(ls "$R/figures/$run" | wc -l)
  [[ $n -eq 12 ]] || fail_keep "$run: $n figure files, expected 12"
  for f in "$R/figures/$run"/*.png; do
    [[ $(stat -c %s "$f") -gt 15000 ]] || fail_keep "$f is too small"
  done
  grep -q "figures/$run/path.png" "$R/report.md" || fail_keep "report.md does not link $run's path"
  [[ "$(head -c 15 "$R/runs/$run.db")" == "SQLite format 3" ]] || fail_keep "runs/$run.db is not an SQLite recording"
  grep -q "^- \`$run\`: .*, 0 seq gaps (wmr-recording/1)" "$R/report.md" || fail_keep "report.md lacks $run's recording line"
done
# wmr plot reads each real recording as the in-process simulator's trace of the same task: every
# period, the same step, truth, odometry, reference (trajectory or goal) and commands.
for run in forward_parking_polar eight_matched_dfl; do
  "$BIN/wmr-sim" --task "$ROOT/deploy/tasks/paper/$run.yaml" --profile ideal --out "$WORK/sim" >/dev/null
done
/usr/bin/python3 - "$ROOT/tools/plot" "$R/runs" "$WORK/sim" <<'PY' || fail_keep "a recording does not read as the simulator's trace"
import sys as _sys
def check(ok, *why):  # an explicit verdict: assert is a no-op under PYTHONOPTIMIZE
    if not ok:
        _sys.exit("FAIL: " + " ".join(str(w) for w in why))
import csv, sys
sys.path.insert(0, sys.argv[1])
import wmr_plot
for run in ("forward_parking_polar", "eight_matched_dfl"):
    r = wmr_plot.load(f"{sys.argv[2]}/{run}.db")
    rows = list(csv.DictReader(open(f"{sys.argv[3]}/{run}.csv")))
    check(len(r.t) == len(rows), (run, len(r.t), len(rows)))
    for i, row in enumerate(rows):
        check(r.step[i] == int(row["step"]), (run, i))
        for got, col in ((r.t, "t"), (r.x, "x"), (r.y, "y"), (r.th, "theta"), (r.xe, "x_est"),
                         (r.ye, "y_est"), (r.xr, "x_ref"), (r.yr, "y_ref"), (r.thr, "theta_ref"),
                         (r.v, "v_cmd"), (r.w, "omega_cmd")):
            want = float(row[col])  # the CSV has 9 significant digits
            check(abs(got[i] - want) <= 1e-8 * max(1.0, abs(want)), (run, i, col, got[i], want))
    print(f"{run}: {len(rows)} periods read as the simulator's trace")
PY
# Self-contained HTML: the figures embedded (12 PNG), no external resource but the SVG links.
[[ $(grep -o 'src=.data:image/png;base64,' "$R/report.html" | wc -l) -eq 12 ]] ||
  fail_keep "report.html does not embed the 12 PNG figures"
grep -q '<td>forward_parking</td><td>polar</td>' "$R/report.html" || fail_keep "report.html lacks its rows"
shm_check || fail "Fast DDS files left in /dev/shm"
echo "OK: report.md, report.html and 24 figure files"
