#!/usr/bin/env bash
# The recorder binary under faults (ctest system.recorder.*; docs/RELIABILITY.md).
#   recorder_faults.sh BIN_DIR DOMAIN kill
#     A real-time robot (the 20 Hz emulator) and two recorders of its ground truth: the reference
#     runs throughout, the victim is SIGKILLed three times at a random moment (a new file each
#     time). Every sample the reference got more than 250 ms before a kill is in that victim's
#     file: the promise is at most one commit period (200 ms) and the commit under way (50 ms
#     allowed: a commit thread woken late on a loaded machine). In a
#     /dev/shm of its own (own_dev_shm: root).
#   recorder_faults.sh BIN_DIR DOMAIN full
#     A lockstep run of the eight (wmr-run) recording onto a full disk (a 768 KiB tmpfs; root).
#     The recorder says which file and that the disk is full, keeps reading so that no writer
#     waits for it: the run still ends, its steps succeeded; the recorder exits 1 (incomplete),
#     wmr-run 4, and what it committed is readable.
set -uo pipefail
source "$(dirname "$0")/common.sh"
[[ "$3" == kill ]] && own_dev_shm "$@"
BIN="$1" DOMAIN="$2" CASE="$3"
WORK="$(mktemp -d /tmp/wmr-recfault-XXXXXX)"
source "$(dirname "$0")/processes.sh" || exit 1
c=(--mode realtime --profile ideal --domain "$DOMAIN" --robot mario --log-level warn)

rows() {  # rows FILE: ground_truth rows committed so far
  /usr/bin/python3 - "$1" <<'PY'
import sqlite3, sys
try:
    db = sqlite3.connect("file:%s?mode=ro" % sys.argv[1], uri=True)  # never creates it
    print(db.execute('SELECT COUNT(*) FROM "mario/ground_truth"').fetchone()[0])
except sqlite3.Error:
    print(0)
PY
}

case "$CASE" in
kill)
  start robot "$BIN/wmr-robot" "${c[@]}"
  start reference "$BIN/wmr-recorder" "${c[@]}" --topics ground_truth --out "$WORK/reference.db"
  : > "$WORK/kills"
  for i in 1 2 3; do
    start "victim$i" "$BIN/wmr-recorder" "${c[@]}" --topics ground_truth --out "$WORK/victim$i.db"
    for _ in $(seq 100); do
      [[ "$(rows "$WORK/victim$i.db")" -gt 0 ]] && break
      sleep 0.1
    done
    [[ "$(rows "$WORK/victim$i.db")" -gt 0 ]] || die "victim $i recorded nothing in 10 s"
    # A random moment within the next 0.6–1.6 s, so that a kill falls anywhere in a commit period.
    sleep "$(/usr/bin/python3 -c 'import random; print(0.6 + random.random())')"
    victim="$(pid "victim$i")"
    t="$EPOCHREALTIME"  # bash's clock, read right before the builtin kill
    kill -KILL "$victim"
    echo "$i ${t/./}000" >> "$WORK/kills"
    wait "$(pid "victim$i")" 2>/dev/null
  done
  sleep 0.5
  kill -INT "$(pid reference)"
  wait "$(pid reference)"; rc=$?
  [[ $rc -eq 0 ]] || die "the reference recorder exited with $rc"
  alive robot || die "the robot ended early"
  # A SIGKILLed Fast DDS process leaves its port segments; remove them (the launcher does the
  # same for its children) so that shm_check below sees only what the others left.
  for f in $(shm_zombies); do fastdds_shm_remove /dev/shm "$f"; done
  /usr/bin/python3 - "$WORK" <<'PY' || die "a SIGKILL lost more than one commit period"
import sqlite3, sys
work = sys.argv[1]
def gt(f):
    return sqlite3.connect("file:%s?mode=ro" % f, uri=True).execute('SELECT seq, recv_ns FROM "mario/ground_truth"').fetchall()
ref = gt(work + "/reference.db")
bad = []
for line in open(work + "/kills"):
    i, killed = (int(x) for x in line.split())
    victim = gt("%s/victim%d.db" % (work, i))
    have = {s for s, _ in victim}
    first = min(r for _, r in victim)
    due = [s for s, r in ref if first <= r < killed - 250_000_000]
    lost = [s for s in due if s not in have]
    window = (killed - max(r for _, r in victim)) / 1e6
    print("kill %d: %d samples committed, the newest %.1f ms before the kill; %d of %d due lost"
          % (i, len(victim), window, len(lost), len(due)))
    if lost or not due:
        bad.append(i)
sys.exit(1 if bad else 0)
PY
  ;;
full)
  # A 768 KiB tmpfs in a mount namespace of its own (nothing else sees it; it goes with the
  # namespace): the schema and the first commits fit, the rest of the eight (≈ 2.5 MB) does not.
  [[ "$(id -u)" == 0 ]] || { echo "SKIP: a tmpfs of its own needs root"; exit 77; }
  unshare -m true 2>/dev/null || { echo "SKIP: no mount namespace here (unshare -m)"; exit 77; }
  mkdir -p "$WORK/disk" "$WORK/kept"
  unshare -m bash -c '
    set -u
    mount -t tmpfs -o size=768k wmrfull "$1/disk" || exit 90
    "$2/wmr-run" "$3" --record "$1/disk/full.db" > "$1/run.log" 2>&1
    echo $? > "$1/run.rc"
    cp "$1/disk/"full.db* "$1/kept/"' _ "$WORK" "$BIN" "$(dirname "$0")/../../deploy/tasks/eight_matched.yaml"
  [[ $? -eq 90 ]] && { echo "SKIP: cannot mount a tmpfs here"; exit 77; }
  cat "$WORK/run.log"
  grep -q "recorder.*$WORK/disk/full.db.*disk is full" "$WORK/run.log" ||
    die "the recorder did not say which file is full"
  grep -q "recorder.*recording incomplete" "$WORK/run.log" || die "no 'recording incomplete'"
  grep -qi "terminate called\|Aborted\|recorder died\|recorder killed" "$WORK/run.log" &&
    die "the recorder aborted"
  grep -q "succeeded" "$WORK/run.log" || die "the run did not end with its steps succeeded"
  "$BIN/wmr-recording" info "$WORK/kept/full.db" > "$WORK/info.txt" 2>&1 ||
    { cat "$WORK/info.txt"; die "wmr info cannot read what was committed"; }
  cat "$WORK/info.txt"
  /usr/bin/python3 - "$WORK/kept/full.db" <<'PY' || die "nothing committed is readable"
import sqlite3, sys
db = sqlite3.connect("file:%s?mode=ro" % sys.argv[1], uri=True)
tables = [t for (t,) in db.execute("SELECT table_name FROM topics")]
n = sum(db.execute('SELECT COUNT(*) FROM "%s"' % t).fetchone()[0] for t in tables)
print("committed before the disk was full: %d samples in %d tables" % (n, len(tables)))
sys.exit(0 if n > 0 else 1)
PY
  [[ "$(cat "$WORK/run.rc")" == 4 ]] || die "wmr-run exited with $(cat "$WORK/run.rc"), expected 4 (incomplete)"
  ;;
*) fail "unknown case '$CASE': expected kill or full" ;;
esac
shm_check || fail "Fast DDS files left in /dev/shm"
echo OK
