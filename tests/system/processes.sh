# Shared by the real-time tests (robot_swap.sh, robot_estop.sh, bridge.sh): the processes a test
# starts, each with its log and PID file in $WORK, all stopped (SIGTERM, by PID) at exit.
# Source after tests/system/common.sh and after setting WORK; LOG_TAIL: lines of each log shown
# when the test fails (default 12).
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  wait 2>/dev/null
  [[ -n "${KEEP:-}" ]] || rm -rf "$WORK"
}
trap cleanup EXIT
start() {  # start NAME CMD...: background, log in $WORK/NAME.log, PID in $WORK/NAME.pid
  local name=$1; shift
  "$@" > "$WORK/$name.log" 2>&1 &
  pids+=($!)
  echo $! > "$WORK/$name.pid"
}
pid() { cat "$WORK/$1.pid"; }
alive() { kill -0 "$(pid "$1")" 2>/dev/null; }
show_logs() { for f in "$WORK"/*.log; do echo "== $f"; tail -n "${LOG_TAIL:-12}" "$f"; done; }
die() { show_logs; fail "$@"; }
