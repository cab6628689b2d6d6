#!/usr/bin/env bash
# wmr-launch on throw-away components (sh, sleep; no DDS): a malformed file → 2 with file:line; a
# component that dies stops the rest → 3; the exit_with component's code is the launcher's; a
# stubborn component is SIGKILLed after the grace period; SIGINT to the launcher stops all → 130;
# restart: on-failure brings a killed component back (WMR_RESTART=n, doubling backoff), up to
# max_tries.
# Every PID the launcher reports is checked to be gone at the end.
#   launch.sh BIN_DIR
set -uo pipefail
source "$(dirname "$0")/common.sh"
BIN="$1"
WORK="$(mktemp -d /tmp/wmr-launchtest-XXXXXX)"
trap 'rm -rf "$WORK"' EXIT

pids_gone() {  # every "started NAME (pid N)" of a log has exited
  local pid
  for pid in $(grep -o '(pid [0-9]*)' "$1" | tr -dc '0-9\n'); do
    kill -0 "$pid" 2>/dev/null && { echo "pid $pid still runs" >&2; return 1; }
  done
  return 0
}

cat > "$WORK/bad.yaml" <<'YAML'
components:
  - name: a
    executable: sh
    exit_with: maybe
YAML
out="$("$BIN/wmr-launch" "$WORK/bad.yaml" 2>&1)"; rc=$?
echo "malformed: exit $rc: $out"
[[ $rc -eq 2 ]] || fail "malformed deployment gave $rc"
grep -q "bad.yaml:4: " <<<"$out" || fail "no file:line in: $out"

cat > "$WORK/dies.yaml" <<'YAML'
grace_s: 2
components:
  - name: sleeper
    executable: sleep
    args: ["30"]
  - name: crasher
    executable: sh
    args: [-c, "echo going down; exit 7"]
  - name: boss
    executable: sleep
    args: ["30"]
    exit_with: true
YAML
start=$(date +%s)
"$BIN/wmr-launch" "$WORK/dies.yaml" > "$WORK/dies.log" 2>&1; rc=$?
cat "$WORK/dies.log"
[[ $rc -eq 3 ]] || fail "a dying component gave $rc, expected 3"
grep -q "^crasher *| going down" "$WORK/dies.log" || fail "output not prefixed with the name"
(( $(date +%s) - start < 10 )) || fail "the others were not stopped at once"
pids_gone "$WORK/dies.log" || fail "processes left"

cat > "$WORK/end.yaml" <<YAML
grace_s: 0.5
env: {GREETING: "hello \${WMR_DOMAIN}"}
components:
  - name: stubborn
    executable: sh
    args: [-c, "trap '' INT; while true; do sleep 0.1; done"]
  - name: worker
    executable: sh
    args: [-c, "echo \$GREETING \$WMR_BACKEND; exec sleep 30"]
    backend: cyclonedds
  - name: boss
    executable: sh
    args: [-c, "sleep 0.5; exit 1"]
    exit_with: true
YAML
"$BIN/wmr-launch" "$WORK/end.yaml" --domain 17 > "$WORK/end.log" 2>&1; rc=$?
cat "$WORK/end.log"
[[ $rc -eq 1 ]] || fail "exit_with's code 1 gave $rc"
grep -q "^worker *| hello 17 cyclonedds" "$WORK/end.log" || fail "env, domain or backend not passed"
grep -q "stubborn did not stop within the grace period: SIGKILL" "$WORK/end.log" || fail "no SIGKILL"
pids_gone "$WORK/end.log" || fail "processes left"

# Restarts: killed twice, it comes back with WMR_RESTART=1, 2 and then ends by itself (0); the
# exit_with component waits for it. One that always dies stops the run after its last try (3).
cat > "$WORK/phoenix.sh" <<'SH'
echo "life ${WMR_RESTART:-0}"
[ "${WMR_RESTART:-0}" -ge 2 ] && exit 0
kill -9 $$
SH
cat > "$WORK/restart.yaml" <<YAML
grace_s: 1
components:
  - name: phoenix
    executable: sh
    args: [$WORK/phoenix.sh]
    restart: {policy: on-failure, max_tries: 3, backoff_s: 0.1}
  - name: boss
    executable: sh
    args: [-c, "sleep 1.5; exit 0"]
    exit_with: true
YAML
"$BIN/wmr-launch" "$WORK/restart.yaml" > "$WORK/restart.log" 2>&1; rc=$?
cat "$WORK/restart.log"
[[ $rc -eq 0 ]] || fail "a restarted component that recovered gave $rc, expected 0"
grep -q "restarting phoenix in 0.1 s (restart 1 of at most 3)" "$WORK/restart.log" || fail "no first restart"
grep -q "restarting phoenix in 0.2 s (restart 2 of at most 3)" "$WORK/restart.log" || fail "no doubled backoff"
grep -q "^phoenix *| life 2" "$WORK/restart.log" || fail "WMR_RESTART not passed"
grep -q "phoenix exited with 0" "$WORK/restart.log" || fail "the third life did not end by itself"
pids_gone "$WORK/restart.log" || fail "processes left"
cat > "$WORK/doomed.yaml" <<'YAML'
components:
  - name: doomed
    executable: sh
    args: [-c, "exit 9"]
    restart: {policy: on-failure, max_tries: 2, backoff_s: 0}
  - name: boss
    executable: sleep
    args: ["30"]
    exit_with: true
YAML
"$BIN/wmr-launch" "$WORK/doomed.yaml" > "$WORK/doomed.log" 2>&1; rc=$?
cat "$WORK/doomed.log"
[[ $rc -eq 3 ]] || fail "a component that keeps dying gave $rc, expected 3"
grep -q "doomed died (after 2 restarts, its most): stopping every component" "$WORK/doomed.log" ||
  fail "no 'after 2 restarts'"
pids_gone "$WORK/doomed.log" || fail "processes left"

cat > "$WORK/int.yaml" <<'YAML'
components:
  - name: a
    executable: sleep
    args: ["30"]
  - name: b
    executable: sleep
    args: ["30"]
    exit_with: true
YAML
"$BIN/wmr-launch" "$WORK/int.yaml" > "$WORK/int.log" 2>&1 &
launcher=$!
sleep 0.5
kill -INT "$launcher"
wait "$launcher"; rc=$?
cat "$WORK/int.log"
[[ $rc -eq 130 ]] || fail "SIGINT gave $rc, expected 130"
pids_gone "$WORK/int.log" || fail "processes left"

# A multi-host deployment: one host's part, its environment and its generated DDS files.
cat > "$WORK/hosts.yaml" <<'YAML'
name: two
hosts:
  - {name: robot_pc, address: 10.77.0.1}
  - {name: desk, address: 10.77.0.2}
  - {name: spare, address: 10.77.0.3}
components:
  - name: probe
    host: desk
    executable: sh
    args: [-c, 'echo "env $WMR_COMPONENT@$WMR_HOST expect=$WMR_EXPECT allow=$WMR_DDS_ALLOW"; grep -c "<address>10.77.0.2</address>" "$WMR_DDS_PROFILE"']
  - name: robot
    host: robot_pc
    executable: sh
    args: [-c, "echo robot ran"]
YAML
out="$("$BIN/wmr-launch" "$WORK/hosts.yaml" 2>&1)"; rc=$?
echo "no --host: exit $rc: $out"
[[ $rc -eq 2 ]] || fail "a multi-host deployment without --host gave $rc"
grep -q "robot_pc: robot; desk: probe; spare: nothing" <<<"$out" || fail "the hosts' parts not listed: $out"
out="$("$BIN/wmr-launch" "$WORK/hosts.yaml" --host nowhere 2>&1)"; rc=$?
[[ $rc -eq 2 ]] && grep -q "no host 'nowhere' (its hosts: robot_pc, desk, spare)" <<<"$out" ||
  fail "an unknown host: exit $rc: $out"
out="$("$BIN/wmr-launch" "$WORK/hosts.yaml" --host spare 2>&1)"; rc=$?
[[ $rc -eq 2 ]] && grep -q "host spare runs no component of deployment two" <<<"$out" ||
  fail "a host with nothing to run: exit $rc: $out"
out="$("$BIN/wmr-launch" "$WORK/hosts.yaml" --host desk 2>&1)"; rc=$?
echo "--host desk: exit $rc: $out"
[[ $rc -eq 0 ]] || fail "--host desk gave $rc"
grep -q "robot ran" <<<"$out" && fail "--host desk ran the robot_pc's component"
grep -q "env probe@desk expect=probe@desk,robot@robot_pc allow=10.77.0.1,10.77.0.2,10.77.0.3" <<<"$out" ||
  fail "the component's environment: $out"
# The Fast DDS file binds 10.77.0.2 (whitelist + metatraffic) and peers with it (3 times in all).
grep -q "^probe *| 3$" <<<"$out" || fail "the generated Fast DDS file of desk: $out"
fast="$("$BIN/wmr-launch" "$WORK/hosts.yaml" --host desk --print-dds fastdds)"
for want in "<interfaceWhiteList><address>10.77.0.2</address>" "<useBuiltinTransports>false" \
            "<initialPeersList><locator><udpv4><address>10.77.0.1</address></udpv4></locator><locator><udpv4><address>10.77.0.2</address>"; do
  grep -qF "$want" <<<"$fast" || fail "fastdds file of desk lacks $want: $fast"
done
grep -qi "multicast" <<<"$fast" && fail "the fastdds file names multicast"
cyc="$("$BIN/wmr-launch" "$WORK/hosts.yaml" --host desk --print-dds cyclonedds)"
for want in '<NetworkInterface address="10.77.0.2" />' "<AllowMulticast>false</AllowMulticast>" \
            '<Peer address="10.77.0.3" />'; do
  grep -qF "$want" <<<"$cyc" || fail "cyclonedds file of desk lacks $want: $cyc"
done
sed 's/^components:/discovery_server: {host: desk}\ncomponents:/' "$WORK/hosts.yaml" |
  sed 's/    host: desk/    host: desk\n    backend: cyclonedds/' > "$WORK/ds.yaml"
out="$("$BIN/wmr-launch" "$WORK/ds.yaml" --check 2>&1)"; rc=$?
[[ $rc -eq 2 ]] && grep -q "cannot be a client of the Fast DDS discovery server" <<<"$out" ||
  fail "cyclonedds with a discovery server: exit $rc: $out"
sed 's/    host: desk/    host: lab/' "$WORK/hosts.yaml" > "$WORK/nohost.yaml"
out="$("$BIN/wmr-launch" "$WORK/nohost.yaml" --check 2>&1)"; rc=$?
[[ $rc -eq 2 ]] && grep -q "nohost.yaml:8: probe.host 'lab' is not one of the hosts" <<<"$out" ||
  fail "a component on an unknown host: exit $rc: $out"
# Real-time settings: the child runs SCHED_FIFO on the CPUs given, and is told to lock its memory.
# (Root only: without CAP_SYS_NICE the component does not start, and the line says why.)
cat > "$WORK/rt.yaml" <<'YAML'
components:
  - name: rt
    executable: sh
    args: ["-c", "chrt -p $$; taskset -cp $$; echo mlock=$WMR_MLOCKALL"]
    exit_with: true
    realtime: {sched_fifo: 7, cpus: [0], mlockall: true}
YAML
out="$("$BIN/wmr-launch" "$WORK/rt.yaml" 2>&1)"; rc=$?
echo "$out"
if [[ $(id -u) -eq 0 ]]; then
  [[ $rc -eq 0 ]] || fail "realtime settings: exit $rc"
  grep -q "scheduling policy: SCHED_FIFO" <<<"$out" || fail "not SCHED_FIFO: $out"
  grep -q "scheduling priority: 7" <<<"$out" || fail "not priority 7: $out"
  grep -q "affinity list: 0$" <<<"$out" || fail "not on CPU 0 alone: $out"
  grep -q "mlock=1" <<<"$out" || fail "WMR_MLOCKALL not set: $out"
else
  grep -q "needs root, CAP_SYS_NICE" <<<"$out" || fail "no reason for the refused SCHED_FIFO: $out"
fi
echo OK
