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
/usr/bin/python3 "$ROOT/tools/report/wmr_report.py" --quick --out "$WORK/r" --wmr-run "$BIN/wmr-run" \
  > "$WORK/out" 2> "$WORK/err"
rc=$?
echo "wmr report --quick: exit $rc in $(echo "$(date +%s.%N) - $start" | bc) s wall"
cat "$WORK/err"
[[ $rc -eq 0 ]] || fail_keep "wmr report exited with $rc, expected 0"
R="$WORK/r"
for f in report.md report.html; do [[ -s "$R/$f" ]] || fail_keep "$f missing"; done
# Progress on stderr, one [i/N] line per run start and end.
grep -q '^\[0/2\] .* eight_matched dfl \.\.\.' "$WORK/err" || fail_keep "no progress line for run 1"
grep -q '^\[2/2\] .* forward_parking polar: ok' "$WORK/err" || fail_keep "no progress line for run 2"
# The table rows, with numbers from the runs' JSON.
/usr/bin/python3 - "$R" <<'PY' || fail_keep "report.md does not hold the runs' numbers"
import json, sys, re
r = sys.argv[1]
md = open(f"{r}/report.md", encoding="utf-8").read()
for name, scenario, law in (("forward_parking_polar", "forward_parking", "polar"),
                            ("eight_matched_dfl", "eight_matched", "dfl")):
    j = json.load(open(f"{r}/runs/{name}.json"))
    assert j["profile"] == "ideal", j["profile"]
    row = [l for l in md.splitlines() if l.startswith(f"| {scenario} | {law} |")]
    assert len(row) == 1, (scenario, law, row)
    cells = [c.strip() for c in row[0].strip("|").split("|")]
    assert cells[3] == str(j["inversions"]), cells
    assert cells[4] == f"{j['path_m']:.2f}", cells
    assert cells[5] == f"{j['sat_v_s']:.2f}" and cells[6] == f"{j['sat_w_s']:.2f}", cells
    if j["mean_ep_m"] is None:
        assert cells[2] == f"{j['settle_s']:.2f}", cells
    else:
        assert cells[7] == f"{100 * j['mean_ep_m']:.2f} cm", cells
        assert cells[8] == f"{100 * j['max_ep_m']:.2f} cm", cells
    assert cells[11] == "✔ every number", cells  # lockstep: the distributed run = wmr sim
    print("row ok:", row[0][:100])
assert "average error 0.38 cm" in md and "fast natural" in md, "the paper's claims are missing"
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
import csv, sys
sys.path.insert(0, sys.argv[1])
import wmr_plot
for run in ("forward_parking_polar", "eight_matched_dfl"):
    r = wmr_plot.load(f"{sys.argv[2]}/{run}.db")
    rows = list(csv.DictReader(open(f"{sys.argv[3]}/{run}.csv")))
    assert len(r.t) == len(rows), (run, len(r.t), len(rows))
    for i, row in enumerate(rows):
        assert r.step[i] == int(row["step"]), (run, i)
        for got, col in ((r.t, "t"), (r.x, "x"), (r.y, "y"), (r.th, "theta"), (r.xe, "x_est"),
                         (r.ye, "y_est"), (r.xr, "x_ref"), (r.yr, "y_ref"), (r.thr, "theta_ref"),
                         (r.v, "v_cmd"), (r.w, "omega_cmd")):
            want = float(row[col])  # the CSV has 9 significant digits
            assert abs(got[i] - want) <= 1e-8 * max(1.0, abs(want)), (run, i, col, got[i], want)
    print(f"{run}: {len(rows)} periods read as the simulator's trace")
PY
# Self-contained HTML: the figures embedded (12 PNG), no external resource but the SVG links.
[[ $(grep -o 'src=.data:image/png;base64,' "$R/report.html" | wc -l) -eq 12 ]] ||
  fail_keep "report.html does not embed the 12 PNG figures"
grep -q '<td>forward_parking</td><td>polar</td>' "$R/report.html" || fail_keep "report.html lacks its rows"
shm_check || fail "Fast DDS files left in /dev/shm"
echo "OK: report.md, report.html and 24 figure files"
