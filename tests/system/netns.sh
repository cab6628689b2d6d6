#!/usr/bin/env bash
# Multi-host runs on this machine: three hosts in network namespaces (wmr run --hosts netns,
# docs/DEPLOYMENT.md). Needs root. Every case checks that no namespace is left behind.
#   netns.sh BIN_DIR DOMAIN CASE TASKS_DIR
# CASE:
#   realtime   a real-time run across the hosts reaches its goal; sockets bind the hosts'
#              addresses only; no host has a route out of its namespace
#   teardown   the namespaces go after a failed run, after SIGINT, and (wmr-netns down) after
#              SIGKILL of the run
#   allowlist  a deployment naming a wildcard, a multicast address, or an address its host does
#              not have: each refused with its message; a Cyclone component on a host with
#              another network names it (Cyclone 0.10 receives on 0.0.0.0), and the generated
#              firewall drops what that network sends to the DDS ports
#   linkdown   the robot's link down for 1 s mid-run: the wheels stop (watchdog, 3 periods), the
#              run resumes and reaches its goal
#   dsrestart  the discovery server killed mid-run: restarted by the launcher, the run goes on
#   radio      the robot's link capped at 4800 bit/s: the run fails (the robot not discovered,
#              or the task timed out), the supervisor says which, the watchdog stops the wheels
set -uo pipefail
source "$(dirname "$0")/common.sh"
BIN="$1" DOMAIN="$2" CASE="$3" TASKS="$4"
PREFIX="wmrn$DOMAIN"
WORK="$(mktemp -d /tmp/wmr-netns-XXXXXX)"
RUN_PID=""
cleanup() {
  [[ -n "$RUN_PID" ]] && kill -KILL "$RUN_PID" 2>/dev/null
  "$BIN/wmr-netns" down "$PREFIX" >/dev/null 2>&1
  rm -rf "$WORK"
}
trap cleanup EXIT
require_netns

no_leftovers() {
  local left
  left="$("$BIN/wmr-netns" list "$PREFIX")"
  [[ -z "$left" ]] || fail "$1: namespaces left behind: $left"
}

# Waits (at most $2 s) until the file $1 has a line matching $3.
wait_for_line() {
  local file="$1" timeout="$2" pattern="$3" i
  for ((i = 0; i < timeout * 20; i++)); do
    grep -q -- "$pattern" "$file" 2>/dev/null && return 0
    [[ -n "$RUN_PID" ]] && ! kill -0 "$RUN_PID" 2>/dev/null && break
    sleep 0.05
  done
  fail "no line '$pattern' in $file within $timeout s: $(tail -n 20 "$file")"
}

json_field() {  # json_field FILE KEY: a top-level value of the run's JSON
  /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])' "$1" "$2"
}

TASK="$TASKS/forward_parking_dfl_posture.yaml"
RT=("$BIN/wmr-run" "$TASK" --profile supermario --mode realtime --hosts netns --domain "$DOMAIN"
    --json)

start_run() {  # start_run EXTRA...: a real-time run in the background, its log in $WORK/err
  "${RT[@]}" "$@" > "$WORK/run.json" 2> "$WORK/err" &
  RUN_PID=$!
}

finish_run() {  # finish_run: waits; sets RC
  wait "$RUN_PID"
  RC=$?
  RUN_PID=""
}

case "$CASE" in
  realtime)
    start_run
    wait_for_line "$WORK/err" 60 "starts at period"
    for host in robot control ops; do
      ns="$PREFIX-$host"
      binds="$(ip netns exec "$ns" ss -uln | awk 'NR > 1 {print $4}')"
      echo "$ns binds: $(echo $binds)"
      [[ -n "$binds" ]] || fail "$ns: no UDP socket during the run"
      bad="$(grep -v '^10\.77\.0\.' <<<"$binds")"
      [[ -z "$bad" ]] || fail "$ns: sockets bound outside its host's address: $bad"
      route="$(ip -n "$ns" route show default)"
      [[ -z "$route" ]] || fail "$ns has a default route: $route"
    done
    finish_run
    [[ $RC -eq 0 ]] || fail "the real-time run across the hosts exited with $RC: $(tail -n 30 "$WORK/err")"
    [[ "$(json_field "$WORK/run.json" ok)" == True ]] || fail "the run did not reach its goal"
    grep -q "wmr run: host robot link: sent" "$WORK/err" || fail "no link bytes of the robot host"
    grep "wmr run: host" "$WORK/err"
    no_leftovers "after a real-time run"
    ;;

  teardown)
    # A failed run (the smooth time-varying law times out by design: exit 1).
    "$BIN/wmr-run" "$TASKS/forward_parking_smooth_tv.yaml" --hosts netns --domain "$DOMAIN" \
      --quiet > /dev/null 2> "$WORK/err"
    rc=$?
    [[ $rc -eq 1 ]] || fail "the failing task exited with $rc, expected 1: $(tail "$WORK/err")"
    no_leftovers "after a failed run"
    # SIGINT in the middle of a run.
    start_run
    wait_for_line "$WORK/err" 60 "starts at period"
    [[ -n "$("$BIN/wmr-netns" list "$PREFIX")" ]] || fail "no namespaces during the run"
    kill -INT "$RUN_PID"
    finish_run
    [[ $RC -eq 130 ]] || fail "an interrupted run exited with $RC, expected 130"
    no_leftovers "after SIGINT"
    # SIGKILL: nothing can clean up in the run itself; wmr-netns down removes what it left.
    start_run
    wait_for_line "$WORK/err" 60 "starts at period"
    kill -KILL "$RUN_PID"
    finish_run
    sleep 0.5  # its components die with it (PR_SET_PDEATHSIG); their namespaces stay
    left="$("$BIN/wmr-netns" list "$PREFIX")"
    echo "left by a SIGKILLed run: $(echo $left)"
    [[ -n "$left" ]] || fail "a SIGKILLed run left nothing: the check cannot see leftovers"
    "$BIN/wmr-netns" down "$PREFIX" || fail "wmr-netns down failed"
    no_leftovers "after SIGKILL and wmr-netns down"
    ;;

  allowlist)
    deployment() {  # deployment ADDRESS_OF_ROBOT > file
      cat <<EOF
name: allow_test
hosts:
  - {name: robot, address: $1}
  - {name: control, address: 10.77.0.2}
components:
  - {name: robot, host: robot, executable: wmr-robot, args: [--mode, realtime]}
  - {name: controller, host: control, executable: wmr-controller, args: [--mode, realtime]}
EOF
    }
    for bad in 0.0.0.0 239.1.2.3; do
      deployment "$bad" > "$WORK/bad.yaml"
      out="$("$BIN/wmr-launch" "$WORK/bad.yaml" --check 2>&1)"
      rc=$?
      echo "host address $bad: exit $rc: $out"
      [[ $rc -eq 2 ]] || fail "host address $bad: exit $rc, expected 2"
      grep -q "bad.yaml:3: robot.address '$bad': a wildcard, multicast or broadcast" <<<"$out" ||
        fail "host address $bad: not refused with its line: $out"
    done
    # The namespaces have 10.77.0.1 for the robot; the deployment says 10.77.0.5.
    "$BIN/wmr-netns" up "$PREFIX" robot=10.77.0.1 control=10.77.0.2 > /dev/null ||
      fail "wmr-netns up failed"
    deployment 10.77.0.5 > "$WORK/foreign.yaml"
    out="$(timeout 60 "$BIN/wmr-launch" "$WORK/foreign.yaml" --netns "$PREFIX" --domain "$DOMAIN" 2>&1)"
    rc=$?
    echo "foreign address: exit $rc"
    [[ $rc -eq 3 ]] || fail "a host address its namespace does not have: exit $rc, expected 3: $out"
    grep -q "robot .*'10.77.0.5' is not an address of this machine" <<<"$out" ||
      fail "the robot did not refuse 10.77.0.5: $out"
    grep -q "controller .*breaks the address guard" <<<"$out" &&
      fail "the controller refused its own, correct address: $out"
    # What the guard cannot close: a Cyclone participant receives on every address of its
    # host (0.0.0.0). The robot's host gets a second network, to an intruder namespace
    # (PREFIX-intruder: wmr-netns down removes it too). The Cyclone component says so, naming
    # it; the Fast DDS one binds its own address only and says nothing. Then the generated
    # firewall (--print-firewall) drops what the intruder sends to the DDS ports, while the
    # deployment's own traffic passes.
    ip netns add "$PREFIX-intruder" &&
      ip -n "$PREFIX-robot" link add extra0 type veth peer name eth0 netns "$PREFIX-intruder" &&
      ip -n "$PREFIX-robot" addr add 192.168.77.1/24 dev extra0 &&
      ip -n "$PREFIX-robot" link set extra0 up &&
      ip -n "$PREFIX-intruder" addr add 192.168.77.2/24 dev eth0 &&
      ip -n "$PREFIX-intruder" link set eth0 up || fail "cannot add a second network to the robot"
    deployment 10.77.0.1 | sed 's/executable: wmr-robot,/executable: wmr-robot, backend: cyclonedds,/' \
      > "$WORK/exposed.yaml"
    "$BIN/wmr-launch" "$WORK/exposed.yaml" --host robot --print-firewall --domain "$DOMAIN" \
      > "$WORK/fw.nft" || fail "--print-firewall failed"
    "$BIN/wmr-launch" "$WORK/exposed.yaml" --netns "$PREFIX" --domain "$DOMAIN" > "$WORK/err" 2>&1 &
    RUN_PID=$!
    wait_for_line "$WORK/err" 30 "robot .*backend cyclonedds"
    wait_for_line "$WORK/err" 30 "controller .*backend fastdds"
    grep "receives on every address" "$WORK/err"
    grep -q "robot .*receives on every address of this machine, also on 192.168.77.1 (extra0)" \
      "$WORK/err" || fail "the Cyclone robot did not name the other network: $(cat "$WORK/err")"
    grep -q "controller .*receives on every address" "$WORK/err" &&
      fail "the Fast DDS controller claimed an exposure"
    ip netns exec "$PREFIX-robot" nft -f "$WORK/fw.nft" || fail "nft -f of the generated firewall"
    # The local address column ($4) of the robot's sockets: one bound to 0.0.0.0.
    port="$(ip netns exec "$PREFIX-robot" ss -ulnp |
            awk '/wmr-robot/ && $4 ~ /^0\.0\.0\.0:[0-9]+$/ { split($4, a, ":"); print a[2]; exit }')"
    [[ -n "$port" ]] || fail "no 0.0.0.0 socket of the Cyclone robot: $(ip netns exec "$PREFIX-robot" ss -ulnp)"
    for i in 1 2 3 4 5; do
      ip netns exec "$PREFIX-intruder" bash -c "echo RTPS-junk-$i > /dev/udp/192.168.77.1/$port"
    done
    counters() { ip netns exec "$PREFIX-robot" nft list chain inet wmr_dds input; }
    dropped="$(counters | grep ' drop' | grep -o 'packets [0-9]*' | awk '{print $2}')"
    echo "intruder → 192.168.77.1:$port: $dropped dropped"
    [[ -n "$dropped" && "$dropped" -ge 5 ]] || fail "the firewall did not drop the intruder's datagrams: $(counters)"
    accepted=0
    for _ in $(seq 100); do
      accepted="$(counters | grep ' accept' | grep -o 'packets [0-9]*' | awk '{print $2}')"
      [[ "$accepted" -gt 0 ]] && break
      sleep 0.1
    done
    echo "from the deployment's hosts: $accepted accepted"
    [[ "$accepted" -gt 0 ]] || fail "the firewall let none of the deployment's own traffic in: $(counters)"
    kill -INT "$RUN_PID"
    finish_run
    "$BIN/wmr-netns" down "$PREFIX"
    no_leftovers "after the allow-list cases"
    ;;

  linkdown)
    start_run
    wait_for_line "$WORK/err" 60 "starts at period"
    sleep 2  # the robot is moving (2 s into the 10 s parking)
    "$BIN/wmr-netns" link "$PREFIX" robot down || fail "cannot take the robot's link down"
    sleep 1
    "$BIN/wmr-netns" link "$PREFIX" robot up || fail "cannot bring the robot's link up"
    finish_run
    grep "robot .*watchdog stops" "$WORK/err"
    [[ $RC -eq 0 ]] || fail "after 1 s without its link the run exited with $RC: $(tail -n 30 "$WORK/err")"
    [[ "$(json_field "$WORK/run.json" ok)" == True ]] || fail "the run did not reach its goal"
    stops="$(grep -o "watchdog stops [0-9][0-9]*" "$WORK/err" | tail -n 1 | awk '{print $3}')"
    [[ -n "$stops" && "$stops" -ge 1 ]] ||
      fail "the robot's watchdog never stopped the wheels during the outage (stops: '$stops')"
    no_leftovers "after the link outage"
    ;;

  dsrestart)
    start_run --discovery server
    wait_for_line "$WORK/err" 60 "starts at period"
    pid="$(grep -o "started discovery_server (pid [0-9]*)" "$WORK/err" | head -n 1 | grep -o "[0-9]*")"
    [[ -n "$pid" ]] || fail "no discovery server started"
    sleep 1
    kill -KILL "$pid"
    wait_for_line "$WORK/err" 10 "restarting discovery_server"
    finish_run
    [[ $RC -eq 0 ]] || fail "after a discovery server restart the run exited with $RC: $(tail -n 30 "$WORK/err")"
    [[ "$(json_field "$WORK/run.json" ok)" == True ]] || fail "the run did not reach its goal"
    no_leftovers "after the discovery server restart"
    ;;

  radio)
    # Sometimes the participants' announcements squeeze through and the task starts, sometimes
    # not: either way the run fails with a status that says why, and the wheels are stopped.
    start_run --host-rate robot=4800bit
    finish_run
    grep -E "supervisor .*(discovered|timed out)" "$WORK/err"
    [[ $RC -eq 1 ]] || fail "over 4800 bit/s the run exited with $RC, expected 1 (a failed run)"
    grep -qE "supervisor .*(not discovered: robot \(on host robot\)|timed out \(--wall-timeout-s\))" \
      "$WORK/err" || fail "the supervisor did not say why the run failed: $(tail -n 20 "$WORK/err")"
    stops="$(grep -o "watchdog stops [0-9][0-9]*" "$WORK/err" | tail -n 1 | awk '{print $3}')"
    [[ -n "$stops" && "$stops" -ge 1 ]] || fail "the robot's watchdog never stopped the wheels"
    no_leftovers "after the radio case"
    ;;

  *) fail "unknown case $CASE" ;;
esac
echo "PASS netns $CASE"
