#!/usr/bin/env bash
# A short run of wmr-bench-latency: it must exit 0, and each case asked for must have its row in
# the table with every round trip measured (a column equal to the sample count, "300" or
# "300 (1 lost)": a best-effort sample lost on the way is sent again and counted).
#   bench_latency_smoke.sh BENCH DOMAIN
set -uo pipefail
BENCH="$1" DOMAIN="$2"
SAMPLES=300
CASES=(bus/fastdds-shm bus/cyclonedds 'bus/fastdds>cyclonedds' raw/cyclonedds)
out="$(mktemp)"
trap 'rm -f "$out"' EXIT
list="$(IFS=,; echo "${CASES[*]}")"
"$BENCH" --samples "$SAMPLES" --warmup 30 --domain "$DOMAIN" --cases "$list" > "$out"
rc=$?
cat "$out"
[[ $rc -eq 0 ]] || { echo "FAIL: wmr-bench-latency exited $rc" >&2; exit 1; }
failed=0
for c in "${CASES[@]}"; do
  if ! awk -F'|' -v c="$c" -v n="$SAMPLES" '
      { for (i = 1; i <= NF; ++i) { gsub(/^ +| +$/, "", $i) } }
      $2 == c { for (i = 3; i <= NF; ++i) if ($i == n || index($i, n " (") == 1) ok = 1 }
      END { exit !ok }' "$out"; then
    echo "FAIL: no row of $SAMPLES round trips for case $c" >&2
    failed=1
  fi
done
[[ $failed -eq 0 ]] && echo "PASS: ${#CASES[@]} cases, $SAMPLES round trips each"
exit $failed
