#!/usr/bin/env bash
# wmr bench radio: can DDS itself cross SuperMARIO's radio (docs/PERFORMANCE.md)? Two hosts in
# network namespaces, the writer's link capped both ways at RATE (tc tbf); wheel commands at 20 Hz
# on each QoS profile for SECONDS; the reader's JSON line per case. Needs root.
#   tools/bench/radio.sh BIN_DIR [RATE=4800bit] [SECONDS=30] [BACKEND=fastdds]
set -uo pipefail
BIN="$1" RATE="${2:-4800bit}" SECONDS_="${3:-30}" BACKEND="${4:-fastdds}"
PREFIX="wmrradio"
WORK="$(mktemp -d /tmp/wmr-bench-radio-XXXXXX)"
trap '"$BIN/wmr-netns" down "$PREFIX" > /dev/null 2>&1; rm -rf "$WORK"' EXIT
cat > "$WORK/radio.yaml" <<YAML
name: bench_radio
hosts:
  - {name: robot, address: 10.77.0.1}
  - {name: desk, address: 10.77.0.2}
components:
  - {name: w, host: robot, executable: wmr-bench-radio, args: [--role, writer]}
  - {name: r, host: desk, executable: wmr-bench-radio, args: [--role, reader]}
YAML
"$BIN/wmr-netns" up "$PREFIX" --deployment "$WORK/radio.yaml" --rate "robot=$RATE" > /dev/null || exit 2
for qos in radio_flow radio state; do
  [[ "$BACKEND" == cyclonedds && "$qos" == radio_flow ]] && continue  # no flow controller there
  for side in robot:writer desk:reader; do
    host="${side%%:*}" role="${side##*:}"
    "$BIN/wmr-launch" --print-dds "$BACKEND" --host "$host" "$WORK/radio.yaml" > "$WORK/$host.xml"
  done
  export WMR_DDS_ALLOW=10.77.0.1,10.77.0.2 WMR_BACKEND="$BACKEND" WMR_DOMAIN=60
  WMR_DDS_PROFILE="$WORK/desk.xml" ip netns exec "$PREFIX-desk" "$BIN/wmr-bench-radio" --role reader \
    --qos "$qos" --seconds "$SECONDS_" --log-level warn > "$WORK/reader.json" &
  reader=$!
  WMR_DDS_PROFILE="$WORK/robot.xml" ip netns exec "$PREFIX-robot" "$BIN/wmr-bench-radio" --role writer \
    --qos "$qos" --seconds "$SECONDS_" --log-level warn
  wait "$reader"
  echo "$BACKEND $RATE $qos: $(cat "$WORK/reader.json")"
done
