#!/usr/bin/env bash
# wmr bench bridge: what wmr-bridge costs and how late its frames are (docs/PERFORMANCE.md).
# For each robot count N: wmr-bridge serves r0..r{N-1} (11 channels each) in real time; a client
# of npm's @foxglove/ws-protocol (tools/js/bridge_client.mjs bench) subscribes to every channel;
# wmr-bench-recorder --publish-only publishes the seven per-period topics of every robot at 20 Hz
# for SECONDS. Printed per N: messages delivered per second, latency from the DDS writer's stamp
# to the frame written by the bridge and to the client's reception (median, p99), the bridge's
# CPU (user + system over the load, /proc/PID/stat) and peak RSS, frames dropped.
#   tools/bench/bridge.sh BIN_DIR [ROBOTS=1,10] [SECONDS=20] [BACKEND=fastdds] [DOMAIN=229]
set -uo pipefail
BIN="$1" ROBOTS="${2:-1,10}" SECONDS_="${3:-20}" BACKEND="${4:-fastdds}" DOMAIN="${5:-229}"
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
JS="$ROOT/tools/js"
[[ -d "$JS/node_modules/@foxglove/ws-protocol" ]] || { echo "bench bridge: run tools/wmr setup first (npm ci in tools/js)" >&2; exit 2; }
WORK="$(mktemp -d /tmp/wmr-bench-bridge-XXXXXX)"
bridge=""
trap '[[ -n "$bridge" ]] && kill -TERM "$bridge" 2>/dev/null; wait 2>/dev/null; rm -rf "$WORK"' EXIT
cpu_s() { awk '{ print ($14 + $15) / 100 }' "/proc/$1/stat"; }  # USER_HZ = 100 on Linux
printf "%-7s %-8s %10s %10s %11s %11s %11s %11s %7s %7s %8s\n" robots channels published \
  delivered bridge_p50 bridge_p99 client_p50 client_p99 cpu_% rss_MB dropped
for n in ${ROBOTS//,/ }; do
  robots=()
  for ((r = 0; r < n; r++)); do robots+=(--robot "r$r"); done
  "$BIN/wmr-bridge" --mode realtime --backend "$BACKEND" --domain "$DOMAIN" --port 0 "${robots[@]}" \
    --report "$WORK/bridge.json" > "$WORK/bridge.log" 2>&1 &
  bridge=$!
  for _ in $(seq 200); do grep -q "serving" "$WORK/bridge.log" && break; sleep 0.05; done
  port="$(grep -o 'ws://127.0.0.1:[0-9]*' "$WORK/bridge.log" | sed 's/.*://')"
  [[ -n "$port" ]] || { cat "$WORK/bridge.log"; exit 1; }
  node "$JS/bridge_client.mjs" bench "ws://127.0.0.1:$port" $((SECONDS_ + 60)) > "$WORK/client.json" &
  client=$!
  for _ in $(seq 200); do
    [[ "$(grep -c "subscribed to" "$WORK/bridge.log")" -ge $((n * 11)) ]] && break
    sleep 0.05
  done
  cpu0="$(cpu_s "$bridge")"
  t0="$(date +%s.%N)"
  "$BIN/wmr-bench-recorder" --publish-only --robots "$n" --rate 20 --seconds "$SECONDS_" \
    --backend "$BACKEND" --domain "$DOMAIN" --log-level warn > "$WORK/load.txt" || exit 1
  cpu1="$(cpu_s "$bridge")"
  t1="$(date +%s.%N)"
  rss="$(awk '/VmHWM/ { print $2 / 1024 }' "/proc/$bridge/status")"
  sleep 0.5  # the last frames on their way
  kill -TERM "$client"; wait "$client"
  [[ -n "${WMR_BENCH_VERBOSE:-}" ]] && cat "$WORK/client.json" >&2
  kill -TERM "$bridge"; wait "$bridge"; bridge=""
  /usr/bin/python3 - "$WORK/bridge.json" "$WORK/client.json" "$WORK/load.txt" "$n" "$cpu0" "$cpu1" "$t0" "$t1" "$rss" <<'PY'
import json, sys
b, c = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
published = int(open(sys.argv[3]).read().split()[1])
n, cpu0, cpu1, t0, t1, rss = int(sys.argv[4]), *map(float, sys.argv[5:10])
print("%-7d %-8d %10d %10d %9.0fus %9.0fus %9.0fus %9.0fus %7.1f %7.1f %8d" % (
    n, b["channels"], published, c["messages"], b["source_to_frame_us"]["median"],
    b["source_to_frame_us"]["p99"], c["median_us"], c["p99_us"], 100 * (cpu1 - cpu0) / (t1 - t0),
    rss, b["frames_dropped"]))
PY
done
