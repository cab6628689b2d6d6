#!/usr/bin/env bash
# wmr bench netns: the multi-host figures of docs/PERFORMANCE.md. For each configuration, one
# lockstep run of eight_matched (2513 periods) with --hosts netns (root) and one on loopback:
# the supervisor's discovery time (its participant created → every other component discovered),
# wall time per period, and the bytes each host sent and received on its link per period.
#   tools/bench/netns.sh BIN_DIR [TASK]
# $WMR_BENCH_RUN_ARGS: more wmr-run options for every run (tools/bench/security.sh: --secure DIR).
set -uo pipefail
read -r -a EXTRA <<< "${WMR_BENCH_RUN_ARGS:-}"
BIN="$1"
TASK="${2:-$(dirname "$0")/../../deploy/tasks/eight_matched.yaml}"
WORK="$(mktemp -d /tmp/wmr-bench-netns-XXXXXX)"
trap 'rm -rf "$WORK"' EXIT
printf '%-34s %12s %10s %10s  %s\n' configuration discovery_s wall_s ms/period "link bytes per period (sent + received)"
run() {
  local label="$1"; shift
  local start end
  start=$(date +%s.%N)
  "$BIN/wmr-run" "$TASK" --profile supermario "$@" "${EXTRA[@]}" > /dev/null 2> "$WORK/err" || {
    echo "$label: wmr-run failed: $(tail -n 3 "$WORK/err")"; return; }
  end=$(date +%s.%N)
  local disc periods links
  disc="$(grep -o "all [0-9]* components discovered after [0-9.]* s" "$WORK/err" | awk '{print $6}')"
  periods="$(grep -o "[0-9]* periods in" "$WORK/err" | awk '{print $1}')"
  links="$(grep "wmr run: host" "$WORK/err" | sed -E 's/.*host ([a-z]+) link:.*\(([0-9]+) \+ ([0-9]+) B per period\)/\1 \2+\3/' | tr '\n' ' ')"
  printf '%-34s %12s %10.2f %10.3f  %s\n' "$label" "${disc:-?}" "$(echo "$end - $start" | bc)" \
    "$(echo "($end - $start) * 1000 / ${periods:-1}" | bc -l)" "${links:--}"
}
run "loopback, fastdds"
run "loopback, cyclonedds" --backend cyclonedds
run "netns peers, fastdds" --hosts netns
run "netns peers, cyclonedds" --hosts netns --backend cyclonedds
run "netns discovery server, fastdds" --hosts netns --discovery server

# Discovery traffic: a run of one period (tests/system/tasks/wait_one_period.yaml) is almost only
# discovery; every byte each host's link carried, both ways, from the namespaces' creation to
# the end.
echo
printf '%-34s %12s  %s\n' "discovery (1-period run)" discovery_s "bytes on each host's link (sent + received)"
ONE="$(dirname "$0")/../../tests/system/tasks/wait_one_period.yaml"
discovery() {
  local label="$1"; shift
  "$BIN/wmr-run" "$ONE" "$@" --hosts netns "${EXTRA[@]}" > /dev/null 2> "$WORK/err" || {
    echo "$label: wmr-run failed: $(tail -n 3 "$WORK/err")"; return; }
  local disc links
  disc="$(grep -o "all [0-9]* components discovered after [0-9.]* s" "$WORK/err" | awk '{print $6}')"
  links="$(grep "wmr run: host" "$WORK/err" | sed -E 's/.*host ([a-z]+) link: sent ([0-9]+) B, received ([0-9]+) B.*/\1 \2+\3/' | tr '\n' ' ')"
  printf '%-34s %12s  %s\n' "$label" "${disc:-?}" "$links"
}
discovery "peers, fastdds"
discovery "peers, cyclonedds" --backend cyclonedds
discovery "discovery server, fastdds" --discovery server
