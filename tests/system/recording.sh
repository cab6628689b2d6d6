#!/usr/bin/env bash
# Recordings end to end (docs/TELEMETRY.md):
# 1. a lockstep run recorded: every per-period topic has every sample (clock, ground truth and
#    control_state one per period, encoders = pose = wheel_cmd one per measured period: their seq
#    gaps are exactly the radio's lost reports), and self-describing metadata;
# 2. wmr-recording info and export --csv (row counts = samples);
# 3. wmr-replay --with-commands on another domain (no robot there), recorded again by
#    wmr-recorder: the same rows;
# 3b. wmr-replay stops at SIGINT during a long gap between samples;
# 3c. replay is safe by default (docs/SECURITY.md): without --with-commands the command topics
#     (wheel_cmd, task, clock, emergency_stop) are not published — re-recorded: those tables
#     empty, every other row equal; --topics naming one is refused (exit 2); --with-commands with
#     a robot on the domain is refused (exit 2) and publishes nothing;
# 4. bad input: not a recording, unknown topic, an existing --record file, a bad --rate.
#   recording.sh BIN_DIR DOMAIN TASK_FILE
set -uo pipefail
source "$(dirname "$0")/common.sh"
BIN="$1" DOMAIN="$2" TASK="$3"
WORK="$(mktemp -d /tmp/wmr-rectest-XXXXXX)"
REC_PID=""
cleanup() {
  [[ -n "$REC_PID" ]] && kill "$REC_PID" 2>/dev/null
  rm -rf "$WORK"
}
trap cleanup EXIT
PY=/usr/bin/python3

# 1. the run (supermario, the radio losing 5 % of the frames: measured < periods)
"$BIN/wmr-run" "$TASK" --profile supermario --set radio.p_loss=0.05 --record "$WORK/a.db" --quiet \
  > "$WORK/run.txt" \
  2> "$WORK/run.err" || { cat "$WORK/run.err" >&2; fail "wmr-run failed"; }
"$PY" - "$WORK/a.db" "$TASK" <<'PY' || fail "the lockstep recording is not complete"
import sys as _sys
def check(ok, *why):  # an explicit verdict: assert is a no-op under PYTHONOPTIMIZE
    if not ok:
        _sys.exit("FAIL: " + " ".join(str(w) for w in why))
import json, sqlite3, sys
db = sqlite3.connect(sys.argv[1])
meta = dict(db.execute("select key, value from metadata"))
check(meta["format"] == "wmr-recording/1", meta["format"])
check(meta["mode"] == "lockstep" and meta["profile"] == "supermario", meta)
check(meta["end_time"] and meta["start_time"], meta)
check(meta["task_file"].endswith(sys.argv[2].split("/")[-1]), meta["task_file"])
check("steps:" in meta["task_yaml"])
laws = json.loads(meta["laws"])
check(laws and all(l["law"] for l in laws if l["kind"] != "wait"), laws)
check(float(meta["v_max"]) > 0 and float(meta["omega_max"]) > 0)
topics = {r[0]: r[1:] for r in db.execute("select table_name, samples, seq_gaps, out_of_order from topics")}
seqs = lambda t: [r[0] for r in db.execute(f'select seq from "mario/{t}" order by rowid')]
unmeasured = {r[0] for r in db.execute('select seq from "mario/clock" where measured = 0')}
recorded_gaps = 0
for t, (n, gaps, ooo) in topics.items():
    check(db.execute(f'select count(*) from "{t}"').fetchone()[0] == n, t)
    check(ooo == 0, (t, ooo))
    # The only seq gaps are the periods whose encoder report the radio lost: nothing is measured,
    # so nothing is estimated or commanded for them. The recorder lost nothing.
    s = seqs(t.split("/")[1]) if t.split("/")[1] not in ("task", "task_status") else []
    lost_on_radio = len([k for k in unmeasured if s and s[0] < k < s[-1]])
    if t.split("/")[1] in ("encoders", "pose", "wheel_cmd"):
        check(gaps == lost_on_radio, (t, gaps, lost_on_radio))
    else:
        check(gaps == 0, (t, gaps))
    recorded_gaps += gaps
check(db.execute("select sum(missing) from gaps").fetchone()[0] == recorded_gaps)
clock = seqs("clock")
check(clock == list(range(len(clock))), "clock seq not 0..N")
check(seqs("ground_truth") == clock, "one ground truth per period")
measured = [r[0] for r in db.execute('select seq from "mario/clock" where measured = 1 order by rowid')]
check(0 < len(measured) < len(clock), (len(measured), len(clock)))  # the radio lost some
for t in ("encoders", "pose"):
    check(seqs(t) == measured, t)
# the controller steps every period until the run's end (the robot may begin one more) and
# commands the measured ones
cs = seqs("control_state")
check(cs == clock[:len(cs)] and len(cs) >= len(clock) - 1, (len(cs), len(clock)))
check(seqs("wheel_cmd") == [k for k in cs if k not in unmeasured], "a command per measured period")
print(f"complete: {len(clock)} periods, {len(measured)} measured, "
      + ", ".join(f"{t}={v[0]}" for t, v in sorted(topics.items())))
PY

# 2. info and export
"$BIN/wmr-recording" info "$WORK/a.db" > "$WORK/info.txt" || fail "wmr-recording info failed"
grep -q "samples lost:" "$WORK/info.txt" || { cat "$WORK/info.txt" >&2; fail "info: no gaps listed"; }
grep -q "mario/encoders: 1 after seq" "$WORK/info.txt" || { cat "$WORK/info.txt" >&2; fail "info: where?"; }
"$BIN/wmr-recording" export "$WORK/a.db" --csv "$WORK/csv" > /dev/null || fail "export failed"
for t in clock pose control_state task; do
  rows=$(($(wc -l < "$WORK/csv/mario/$t.csv") - 1))
  want=$("$PY" -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute('select samples from topics where table_name=?', ('mario/$t',)).fetchone()[0])" "$WORK/a.db")
  [[ "$rows" -eq "$want" ]] || fail "export: $t.csv has $rows rows, the recording $want"
done
head -1 "$WORK/csv/mario/pose.csv" | grep -q '^recv_ns,robot,seq,stamp_ns,x,y,theta' || fail "pose.csv header"

# 3. replay → record again (lockstep readers: reliable, keep all), compare every row
"$BIN/wmr-recorder" --mode lockstep --domain "$DOMAIN" --out "$WORK/b.db" > "$WORK/rec_b.log" 2>&1 &
REC_PID=$!
"$BIN/wmr-replay" "$WORK/a.db" --domain "$DOMAIN" --rate 5 --wait-readers 1 --with-commands \
  > "$WORK/replay.log" 2>&1 || { cat "$WORK/replay.log" >&2; fail "wmr-replay failed"; }
# No sleep: wmr-replay exits 0 only once the recorder acknowledged every sample (reliable readers),
# and the recorder takes what it holds before it closes the file.
kill -INT "$REC_PID"
wait "$REC_PID" || { cat "$WORK/rec_b.log" >&2; fail "the second recorder failed"; }
REC_PID=""
"$PY" - "$WORK/a.db" "$WORK/b.db" <<'PY' || { cat "$WORK/replay.log" "$WORK/rec_b.log" >&2; fail "the replayed stream differs from the recording"; }
import sys as _sys
def check(ok, *why):  # an explicit verdict: assert is a no-op under PYTHONOPTIMIZE
    if not ok:
        _sys.exit("FAIL: " + " ".join(str(w) for w in why))
import sqlite3, sys
a, b = (sqlite3.connect(f) for f in sys.argv[1:3])
tables = [r[0] for r in a.execute("select table_name from topics")]
for t in tables:
    cols = [r[1] for r in a.execute(f'pragma table_info("{t}")')][1:]  # without recv_ns
    q = f'select {", ".join(chr(34) + c + chr(34) for c in cols)} from "{t}" order by rowid'
    ra, rb = a.execute(q).fetchall(), b.execute(q).fetchall()
    if ra != rb:
        check(False, f"{t}: {len(ra)} rows recorded, {len(rb)} replayed" + (
            "" if len(ra) != len(rb) else f"; first difference {next(x for x in zip(ra, rb) if x[0] != x[1])}"))
print("replay: every row of", len(tables), "topics equal")
PY

# 3b. a long gap between two samples (an hour) does not make wmr-replay deaf to SIGINT: it stops
#     within a second, during the gap.
cp "$WORK/a.db" "$WORK/gap.db"
"$PY" - "$WORK/gap.db" <<'PY' || fail "could not make the recording with a gap"
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
first = db.execute('select min(rowid) from "mario/pose"').fetchone()[0]
db.execute('update "mario/pose" set recv_ns = recv_ns + 3600000000000 where rowid > ?', (first,))
db.commit()
PY
"$BIN/wmr-replay" "$WORK/gap.db" --domain "$DOMAIN" --topics pose > "$WORK/gap.log" 2>&1 &
GAP_PID=$!
for _ in $(seq 200); do grep -q "replaying" "$WORK/gap.log" && break; sleep 0.05; done
grep -q "replaying" "$WORK/gap.log" || { kill -9 "$GAP_PID"; cat "$WORK/gap.log" >&2; fail "replay did not start"; }
kill -INT "$GAP_PID"
stopped=""
for _ in $(seq 40); do kill -0 "$GAP_PID" 2>/dev/null || { stopped=1; break; }; sleep 0.05; done
if [[ -z "$stopped" ]]; then
  kill -9 "$GAP_PID"; wait "$GAP_PID" 2>/dev/null
  fail "wmr-replay ignored SIGINT for 2 s in a long gap between samples"
fi
wait "$GAP_PID"
grep -q "interrupted" "$WORK/gap.log" || { cat "$WORK/gap.log" >&2; fail "replay: no 'interrupted'"; }
echo "replay: interrupted during an hour-long gap"

# 3c. safe by default: the command topics stay off the bus unless asked for.
"$BIN/wmr-recorder" --mode lockstep --domain "$DOMAIN" --out "$WORK/c.db" > "$WORK/rec_c.log" 2>&1 &
REC_PID=$!
"$BIN/wmr-replay" "$WORK/a.db" --domain "$DOMAIN" --rate 5 --wait-readers 1 > "$WORK/replay_c.log" \
  2>&1 || { cat "$WORK/replay_c.log" >&2; fail "wmr-replay (no commands) failed"; }
kill -INT "$REC_PID"
wait "$REC_PID" || { cat "$WORK/rec_c.log" >&2; fail "the third recorder failed"; }
REC_PID=""
"$PY" - "$WORK/a.db" "$WORK/c.db" <<'PY' || { cat "$WORK/replay_c.log" >&2; fail "replay without --with-commands"; }
import sys as _sys
def check(ok, *why):
    if not ok:
        _sys.exit("FAIL: " + " ".join(str(w) for w in why))
import sqlite3, sys
a, c = (sqlite3.connect(f) for f in sys.argv[1:3])
commands = {"wheel_cmd", "task", "clock", "emergency_stop"}
tables = [r[0] for r in a.execute("select table_name from topics")]
check({t.split("/")[1] for t in tables} >= commands, tables)
for t in tables:
    cols = [r[1] for r in a.execute(f'pragma table_info("{t}")')][1:]
    q = f'select {", ".join(chr(34) + x + chr(34) for x in cols)} from "{t}" order by rowid'
    ra, rc = a.execute(q).fetchall(), c.execute(q).fetchall()
    if t.split("/")[1] in commands:
        check(rc == [], t, "replayed without --with-commands:", len(rc), "rows")
    else:
        check(ra == rc, t, len(ra), "recorded,", len(rc), "replayed")
check(sum(a.execute(f'select count(*) from "mario/{t}"').fetchone()[0] for t in commands) > 0,
      "the recording has no command samples: nothing was tested")
print("replay without --with-commands: command topics left out, every other row equal")
PY
"$BIN/wmr-replay" "$WORK/a.db" --domain "$DOMAIN" --topics wheel_cmd > "$WORK/replay_t.log" 2>&1
rc=$?
[[ $rc -eq 2 ]] || { cat "$WORK/replay_t.log" >&2; fail "--topics wheel_cmd without --with-commands: exit $rc, expected 2"; }
# A (lockstep, waiting) robot on the domain: --with-commands refused, nothing published.
"$BIN/wmr-robot" --domain "$DOMAIN" --mode lockstep --match-timeout 60 > "$WORK/robot.log" 2>&1 &
ROBOT_PID=$!
"$BIN/wmr-recorder" --mode realtime --domain "$DOMAIN" --out "$WORK/d.db" > "$WORK/rec_d.log" 2>&1 &
REC_PID=$!
for _ in $(seq 200); do grep -q "recording" "$WORK/rec_d.log" && break; sleep 0.05; done
"$BIN/wmr-replay" "$WORK/a.db" --domain "$DOMAIN" --with-commands --discovery-s 10 \
  > "$WORK/replay_r.log" 2>&1
rc=$?
kill -INT "$REC_PID"; wait "$REC_PID"; REC_PID=""
kill -TERM "$ROBOT_PID"; wait "$ROBOT_PID"
[[ $rc -eq 2 ]] || { cat "$WORK/replay_r.log" >&2; fail "--with-commands with a robot on the domain: exit $rc, expected 2"; }
grep -q "wmr-robot" "$WORK/replay_r.log" || { cat "$WORK/replay_r.log" >&2; fail "the refusal does not name the robot"; }
n=$("$PY" -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute(\"select sum(samples) from topics where table_name not like '%/robot_status'\").fetchone()[0])" "$WORK/d.db")
[[ "$n" == 0 ]] || fail "the refused replay published $n samples"
echo "replay: command topics only with --with-commands, refused with a robot on the domain"

# 4. bad input
out=$("$BIN/wmr-recording" info /etc/hostname 2>&1); rc=$?
[[ $rc -eq 2 && "$out" == *"not an SQLite file"* ]] || fail "info on a text file: $rc $out"
out=$("$BIN/wmr-recording" export "$WORK/a.db" --csv "$WORK/x" --topics mario/odometry 2>&1); rc=$?
[[ $rc -eq 2 && "$out" == *"no topic mario/odometry"* ]] || fail "export of an unknown topic: $rc $out"
out=$("$BIN/wmr-run" "$TASK" --record "$WORK/a.db" 2>&1); rc=$?
[[ $rc -eq 2 && "$out" == *"never overwritten"* ]] || fail "--record on an existing file: $rc $out"
out=$("$BIN/wmr-replay" "$WORK/a.db" --domain "$DOMAIN" --rate 0 2>&1); rc=$?
[[ $rc -ne 0 && "$out" == *"--rate"*"'0'"* ]] || fail "replay --rate 0: $rc $out"
shm_check || fail "processes left /dev/shm files"
echo "PASS"
