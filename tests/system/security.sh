#!/usr/bin/env bash
# DDS Security (docs/SECURITY.md): what a secure deployment refuses and what it keeps out.
#   security.sh BIN_DIR DOMAIN CASE TASKS_DIR
# CASE:
#   files             identity files refused by name before any DDS traffic: a tampered
#                     permissions file, a certificate of another CA, an expired certificate, a
#                     key of another identity, an unknown identity, a missing folder
#   lockstep_fastdds  a secure lockstep run equals wmr-sim (every number of the JSON) while an
#   lockstep_cyclonedds  unauthenticated intruder on the domain listens to every topic and
#                     publishes NaN wheel commands: it receives 0 samples, and the robot counts
#                     no non-finite command (its guard counters equal the simulator's)
#   mixed             secure Fast DDS 2.9 <-> Cyclone 0.10 fails its handshake (upstream): wmr run
#                     refuses a mixed secure deployment by name; forced (WMR_SECURITY_ALLOW_MIXED=1)
#                     the run fails and Cyclone logs the handshake error. When this test fails
#                     because the run passed, interop works: lift the launcher's refusal.
#   control           the same intruder on a plain run: its commands reach the robot (counted
#                     as non_finite) and it receives samples — what the lockstep cases rule out
#   permission        an authenticated identity without the wheel_cmd permission (monitor)
#                     cannot create the writer: refused by wmr, and by each vendor itself
#                     ($WMR_SECURITY_VENDOR_ONLY=1)
set -uo pipefail
source "$(dirname "$0")/common.sh"
BIN="$1" DOMAIN="$2" CASE="$3" TASKS="$4"
WORK="$(mktemp -d /tmp/wmr-security-XXXXXX)"
INTRUDER_PID=""
stop_intruder() {  # SIGTERM, then SIGKILL after 10 s; its exit code
  kill "$INTRUDER_PID" 2>/dev/null
  local i
  for ((i = 0; i < 100; i++)); do kill -0 "$INTRUDER_PID" 2>/dev/null || break; sleep 0.1; done
  kill -0 "$INTRUDER_PID" 2>/dev/null && { echo "the intruder did not stop in 10 s: SIGKILL" >&2; kill -KILL "$INTRUDER_PID"; }
  wait "$INTRUDER_PID"
  local rc=$?
  INTRUDER_PID=""
  return $rc
}
cleanup() {
  [[ -n "$INTRUDER_PID" ]] && stop_intruder
  if [[ ${KEEP:-0} == 1 ]]; then echo "kept $WORK" >&2; else rm -rf "$WORK"; fi
}
trap cleanup EXIT
fail_keep() { KEEP=1; fail "$@"; }
json() { /usr/bin/python3 -c "import json,sys; print(eval(sys.argv[2], {}, {'j': json.load(open(sys.argv[1]))}))" "$@"; }

SEC="$WORK/sec"
"$BIN/wmr-security" init "$SEC" > "$WORK/init.out" || fail "wmr-security init failed"
"$BIN/wmr-security" check "$SEC" > "$WORK/check.out" || { cat "$WORK/check.out"; fail "a fresh folder does not check"; }
[[ $(grep -c ': ok$' "$WORK/check.out") -eq 9 ]] || fail "expected 9 identities ok: $(cat "$WORK/check.out")"

# refused LABEL TEXT -- CMD...: CMD exits 2 and its stderr contains TEXT.
refused() {
  local label="$1" text="$2"
  shift 3
  "$@" > "$WORK/out" 2> "$WORK/err"
  local rc=$?
  [[ $rc -eq 2 ]] || { cat "$WORK/err" >&2; fail "$label: exit $rc, expected 2"; }
  grep -qF -- "$text" "$WORK/err" || { cat "$WORK/err" >&2; fail "$label: no '$text' in the error"; }
  echo "ok: $label refused: $(grep -oF -- "$text" "$WORK/err" | head -1)"
}
INTRUDER=("$BIN/wmr-intruder" --domain "$DOMAIN" --log-level warn --out "$WORK/intruder.json")
intruder() { "${INTRUDER[@]}" "$@"; }  # in the foreground; in the background, "${INTRUDER[@]}" & (its own PID)

case "$CASE" in
files)
  for backend in fastdds cyclonedds; do
    b=(--backend "$backend" --seconds 0.1)
    # A permissions file changed after signing (odometry grants itself wheel_cmd).
    cp -r "$SEC" "$WORK/t1"
    sed -i 's|\*/pose|*/wheel_cmd|' "$WORK/t1/identities/odometry/permissions.p7s"
    refused "tampered permissions ($backend)" "$WORK/t1/identities/odometry/permissions.p7s': its signature does not verify" -- \
      intruder "${b[@]}" --secure "$WORK/t1" --identity odometry
    # A certificate of another CA (a second folder's controller).
    "$BIN/wmr-security" init "$WORK/other" > /dev/null
    cp -r "$SEC" "$WORK/t2"
    cp "$WORK/other/identities/controller/"{cert,key}.pem "$WORK/t2/identities/controller/"
    refused "certificate of another CA ($backend)" "identity certificate '$WORK/t2/identities/controller/cert.pem' (CN=controller,O=wmr) is refused against the identity CA" -- \
      intruder "${b[@]}" --secure "$WORK/t2" --identity controller
    # An expired certificate, signed by the right CA.
    cp -r "$SEC" "$WORK/t3"
    d="$WORK/t3/identities/planner"
    openssl req -new -key "$d/key.pem" -subj "/O=wmr/CN=planner" -out "$WORK/csr.pem" 2>/dev/null
    openssl x509 -req -in "$WORK/csr.pem" -CA "$SEC/ca.cert.pem" -CAkey "$SEC/ca/ca.key.pem" \
      -set_serial 77 -days -1 -out "$d/cert.pem" 2>/dev/null || fail "openssl could not make the expired certificate"
    refused "expired certificate ($backend)" "'$d/cert.pem' (CN=planner,O=wmr) is refused against the identity CA '$WORK/t3/ca.cert.pem': certificate has expired" -- \
      intruder "${b[@]}" --secure "$WORK/t3" --identity planner
    # The key of another identity.
    cp -r "$SEC" "$WORK/t4"
    cp "$SEC/identities/robot/key.pem" "$WORK/t4/identities/supervisor/key.pem"
    refused "key of another identity ($backend)" "private key '$WORK/t4/identities/supervisor/key.pem' does not belong to the certificate" -- \
      intruder "${b[@]}" --secure "$WORK/t4" --identity supervisor
    # The permissions of another identity (signed, but not for this subject).
    cp -r "$SEC" "$WORK/t5"
    cp "$SEC/identities/controller/permissions.p7s" "$WORK/t5/identities/monitor/permissions.p7s"
    refused "permissions of another identity ($backend)" "has no grant for CN=monitor,O=wmr" -- \
      intruder "${b[@]}" --secure "$WORK/t5" --identity monitor
    refused "unknown identity ($backend)" "no identity 'mallory' in '$SEC/identities' (known: " -- \
      intruder "${b[@]}" --secure "$SEC" --identity mallory
    refused "missing folder ($backend)" "DDS Security folder '$WORK/none': not a directory" -- \
      intruder "${b[@]}" --secure "$WORK/none" --identity monitor
    rm -rf "$WORK"/t? "$WORK/other"
  done
  ;;
lockstep_*)
  case "$CASE" in
  lockstep_fastdds) run=(--backend fastdds) ;;
  lockstep_cyclonedds) run=(--backend cyclonedds) ;;
  esac
  ibackend=fastdds
  [[ "$CASE" == lockstep_cyclonedds ]] && ibackend=cyclonedds
  "${INTRUDER[@]}" --backend "$ibackend" --mode lockstep --command &
  INTRUDER_PID=$!
  "$(dirname "$0")/run_equals_sim.sh" "$BIN" "$DOMAIN" "$TASKS/eight_matched.yaml" supermario 0 \
    "${run[@]}" --secure "$SEC" || fail "the secure run differs from wmr-sim (or failed)"
  stop_intruder
  rc=$?
  [[ $rc -eq 0 ]] || fail "the intruder exited with $rc"
  received=$(json "$WORK/intruder.json" "j['received_total']")
  sent=$(json "$WORK/intruder.json" "j['sent']")
  echo "intruder ($ibackend, no certificate): received $received samples, sent $sent NaN wheel commands"
  [[ "$received" -eq 0 ]] || fail_keep "the unauthenticated intruder received $received samples of a secure run"
  [[ "$sent" -gt 100 ]] || fail "the intruder sent only $sent commands: it did not run during the run"
  ;;
mixed)
  mixed=("$BIN/wmr-run" "$TASKS/eight_matched.yaml" --mode lockstep --domain "$DOMAIN" --json
         --secure "$SEC" --backend fastdds --backend-of robot=cyclonedds)
  refused "a mixed secure deployment" "DDS Security with both fastdds and cyclonedds components: secure Fast DDS 2.9 and Cyclone DDS 0.10 participants fail their handshake" -- "${mixed[@]}"
  WMR_SECURITY_ALLOW_MIXED=1 "${mixed[@]}" > "$WORK/run.json" 2> "$WORK/run.err"
  rc=$?
  echo "forced mixed secure run: exit $rc"
  [[ $rc -ne 0 ]] || fail "a mixed secure run passed: secure interop works now; lift the refusal in tools/launch/launcher.cpp and docs/SECURITY.md"
  grep -q "robot .*fsm: Begin handshake reply failed: Failed to convert octet sequence to ASN1 integer" "$WORK/run.err" ||
    { tail -n 20 "$WORK/run.err" >&2; fail "the forced mixed run failed otherwise than by the documented handshake error"; }
  echo "ok: Cyclone logged $(grep -c 'fsm: Begin handshake reply failed' "$WORK/run.err") failed handshakes with Fast DDS participants"
  ;;
control)
  # The topics the robot waits for readers of (clock, encoders) are left out: a plain intruder
  # reading them would be counted as one of the components the robot waits for.
  "${INTRUDER[@]}" --mode lockstep --command --burst 50 \
    --topics wheel_cmd,pose,reference,control_state,task,task_status,robot_status,ground_truth &
  INTRUDER_PID=$!
  # The intruder's NaN commands (seq 0, 1, 2, …) drive the plain robot through periods the
  # controller has not answered; the planner, which serves the newest clock, may then never give
  # the reference the controller waits for, and the run would last until the supervisor's wall
  # time-out. The run is stopped after 30 s at most (SIGINT); the robot's report says what it
  # refused either way.
  timeout -s INT 30 "$BIN/wmr-run" "$TASKS/eight_matched.yaml" --mode lockstep --profile supermario \
    --domain "$DOMAIN" --quiet --record "$WORK/plain.db" > /dev/null 2> "$WORK/run.err"
  echo "plain run with the intruder: exit $? (a compromised plain run may fail or be stopped)"
  stop_intruder || fail "the intruder exited with $?"
  received=$(json "$WORK/intruder.json" "j['received_total']")
  non_finite=$(json "$WORK/plain.robot.json" "j['commands']['non_finite']")
  echo "plain run: the intruder received $received samples; the robot refused $non_finite non-finite commands"
  [[ "$received" -gt 0 ]] || fail_keep "the intruder received nothing of a plain run: the lockstep cases prove nothing"
  [[ "$non_finite" -gt 0 ]] || fail_keep "the intruder's commands did not reach the plain robot: the lockstep cases prove nothing"
  ;;
permission)
  for backend in fastdds cyclonedds; do
    intruder --backend "$backend" --seconds 0.1 --secure "$SEC" --identity monitor --command \
      > "$WORK/out" 2> "$WORK/err"
    rc=$?
    [[ $rc -eq 3 ]] || { cat "$WORK/err" >&2; fail "monitor's wheel_cmd writer on $backend: exit $rc, expected 3"; }
    grep -qF "identity 'monitor' may not publish 'mario/wheel_cmd': its permissions '$SEC/identities/monitor/permissions.p7s' allow none" "$WORK/err" ||
      { cat "$WORK/err" >&2; fail "no clear refusal on $backend"; }
    echo "ok: $backend: $(grep -o "may not publish.*allow none" "$WORK/err")"
    WMR_SECURITY_VENDOR_ONLY=1 intruder --backend "$backend" --seconds 0.1 --secure "$SEC" \
      --identity monitor --command > "$WORK/out" 2> "$WORK/err"
    rc=$?
    [[ $rc -eq 3 ]] || { cat "$WORK/err" >&2; fail "$backend itself let monitor create a wheel_cmd writer (exit $rc)"; }
    echo "ok: $backend itself refuses: $(grep -o 'cannot create a writer.*' "$WORK/err" | head -1)"
    # The controller's identity may.
    intruder --backend "$backend" --seconds 0.1 --secure "$SEC" --identity controller --command \
      > "$WORK/out" 2> "$WORK/err" || { cat "$WORK/err" >&2; fail "the controller's identity may not publish wheel_cmd on $backend"; }
  done
  ;;
*) fail "unknown case '$CASE'" ;;
esac
shm_check || fail "Fast DDS files left in /dev/shm"
echo "PASS: security $CASE"
