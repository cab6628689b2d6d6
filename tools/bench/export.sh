#!/usr/bin/env bash
# wmr bench export: MCAP export throughput and size against the SQLite recording
# (docs/PERFORMANCE.md). Records REC (default: a lockstep run of the eight with two robots'
# deploy/tasks/eight_matched.yaml) or takes the recording given, exports it
# RUNS times (`wmr-recording export --mcap`), prints samples, SQLite and MCAP bytes, and the
# median throughput (samples/s, MB/s of MCAP written).
#   tools/bench/export.sh BIN_DIR [REC.db] [RUNS=5]
set -uo pipefail
BIN="$1" REC="${2:-}" RUNS="${3:-5}"
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
WORK="$(mktemp -d /tmp/wmr-bench-export-XXXXXX)"
trap 'rm -rf "$WORK"' EXIT
if [[ -z "$REC" ]]; then
  REC="$WORK/eight.db"
  "$BIN/wmr-run" "$ROOT/deploy/tasks/eight_matched.yaml" --record "$REC" --quiet > /dev/null 2>&1 || exit 1
fi
sqlite_bytes=0
for f in "$REC" "$REC-wal"; do [[ -f "$f" ]] && sqlite_bytes=$((sqlite_bytes + $(stat -c %s "$f"))); done
for ((i = 0; i < RUNS; i++)); do
  "$BIN/wmr-recording" export "$REC" --mcap "$WORK/out.mcap" --force
done > "$WORK/runs.txt" || exit 1
/usr/bin/python3 - "$WORK/runs.txt" "$sqlite_bytes" "$REC" <<'PY'
import re, statistics, sys
runs = [re.search(r": (\d+) messages on (\d+) channels, (\d+) bytes in ([\d.e-]+) s", l) for l in open(sys.argv[1])]
runs = [r for r in runs if r]
n, ch, size = int(runs[0][1]), int(runs[0][2]), int(runs[0][3])
secs = statistics.median(float(r[4]) for r in runs)
sq = int(sys.argv[2])
print("%s: %d samples on %d channels" % (sys.argv[3], n, ch))
print("  SQLite %d bytes, MCAP %d bytes (%.2f x; %.0f bytes per sample)" % (sq, size, size / sq, size / n))
print("  export: median of %d runs %.1f ms: %.0f samples/s, %.1f MB/s" % (len(runs), secs * 1e3, n / secs, size / 1e6 / secs))
PY
