#!/usr/bin/env bash
# wmr bench security: DDS Security against plain, on each vendor (docs/PERFORMANCE.md, "DDS
# Security"): the netns bench (tools/bench/netns.sh: discovery time, lockstep wall time of the
# eight, bytes per period on each host's link; root for the network namespaces) plain and with
# --secure, then the real-time sense-to-actuate latency (wmr-bench-realtime) plain and secure.
#   tools/bench/security.sh BIN_DIR [CYCLES]   (CYCLES of the real-time bench, default 1200)
# $WMR_BENCH_REALTIME_ONLY=1: the real-time part only.
set -uo pipefail
BIN="$1"
CYCLES="${2:-1200}"
HERE="$(dirname "$0")"
SEC="$(mktemp -d /tmp/wmr-bench-security-XXXXXX)"
trap 'rm -rf "$SEC"' EXIT
"$BIN/wmr-security" init "$SEC/ids" > /dev/null || { echo "wmr-security init failed" >&2; exit 1; }
if [[ "${WMR_BENCH_REALTIME_ONLY:-0}" != 1 ]]; then
  echo "== plain"
  "$HERE/netns.sh" "$BIN"
  echo
  echo "== secure (--secure: governance of tools/wmr security init)"
  WMR_BENCH_RUN_ARGS="--secure $SEC/ids" "$HERE/netns.sh" "$BIN"
  echo
fi
printf '%-24s %10s %10s %10s  (sense-to-actuate, ms; %s cycles at 20 Hz)\n' "real time" median p99 max "$CYCLES"
for backend in fastdds cyclonedds; do
  for mode in plain secure; do
    args=(--backend "$backend" --cycles "$CYCLES" --json)
    [[ $mode == secure ]] && args+=(--secure "$SEC/ids")
    if "$BIN/wmr-bench-realtime" "${args[@]}" > "$SEC/rt.json" 2> "$SEC/rt.err"; then
      /usr/bin/python3 - "$SEC/rt.json" "$backend, $mode" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
l = j["sense_to_actuate_us"]
print(f"{sys.argv[2]:<24} {l['median'] / 1e3:10.3f} {l['p99'] / 1e3:10.3f} {l['max'] / 1e3:10.3f}")
PY
    else
      echo "$backend, $mode: wmr-bench-realtime failed: $(tail -n 2 "$SEC/rt.err")"
    fi
  done
done
