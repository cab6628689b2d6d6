#!/usr/bin/env bash
# wmr-bridge checked by Foxglove's own client library (ctest system.bridge.*; docs/TELEMETRY.md):
# during a real-time run of TASK (wmr-run, recorded), npm's @foxglove/ws-protocol client connects
# to the bridge, subscribes to mario/pose and decodes 40 samples with the schema the channel
# advertises; each must equal, field by field, the recording's sample with the same seq. Hostile
# requests (not JSON, no op, an unknown channel, a binary message) get status errors and the
# connection keeps working; a plain HTTP request and a WebSocket without the subprotocol are
# refused with 400 and the reason. The bridge's report counts what it sent and refused.
# Exit 77 (skipped) only without node or tools/js/node_modules (tools/wmr setup).
#   bridge.sh BIN_DIR DOMAIN TASK BACKEND
set -uo pipefail
source "$(dirname "$0")/common.sh"
BIN="$1" DOMAIN="$2" TASK="$3" BACKEND="$4"
JS="$(cd "$(dirname "$0")/../../tools/js" && pwd)"
command -v node > /dev/null || { echo "SKIP: node is missing (tools/wmr setup)"; exit 77; }
[[ -d "$JS/node_modules/@foxglove/ws-protocol" ]] || { echo "SKIP: $JS/node_modules missing: run tools/wmr setup (npm ci)"; exit 77; }
WORK="$(mktemp -d /tmp/wmr-bridge-XXXXXX)"
source "$(dirname "$0")/processes.sh" || exit 1

start bridge "$BIN/wmr-bridge" --mode realtime --domain "$DOMAIN" --backend "$BACKEND" --port 0 \
  --report "$WORK/bridge.json"
for _ in $(seq 200); do grep -q "serving" "$WORK/bridge.log" && break; sleep 0.05; done
PORT="$(grep -o 'ws://127.0.0.1:[0-9]*' "$WORK/bridge.log" | sed 's/.*://')"
[[ -n "$PORT" ]] || die "the bridge did not start serving"
URL="ws://127.0.0.1:$PORT"
start run "$BIN/wmr-run" "$TASK" --mode realtime --domain "$DOMAIN" --backend "$BACKEND" \
  --record "$WORK/run.db" --quiet

node "$JS/bridge_client.mjs" samples "$URL" mario/pose 40 60 > "$WORK/pose.jsonl" 2> "$WORK/client.err" \
  || { cat "$WORK/client.err"; die "the client did not get 40 poses"; }
node "$JS/bridge_client.mjs" hostile "$URL" > "$WORK/hostile.log" 2>&1 \
  || { cat "$WORK/hostile.log"; die "hostile requests broke the connection or were not answered"; }
# A plain HTTP request, and a WebSocket upgrade without the Foxglove subprotocol: 400 + why.
http_get() {  # http_get EXTRA_HEADERS: the status line and body of GET /
  exec 3<> "/dev/tcp/127.0.0.1/$PORT" || return 1
  printf 'GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n%s\r\n' "$1" >&3
  timeout 5 cat <&3
  exec 3<&-
}
http_get "" > "$WORK/http.txt"
grep -q "400 Bad Request" "$WORK/http.txt" && grep -q "Foxglove WebSocket server" "$WORK/http.txt" \
  || { cat "$WORK/http.txt"; die "a plain HTTP request was not refused with the reason"; }
http_get $'Connection: Upgrade\r\nUpgrade: websocket\r\nSec-WebSocket-Version: 13\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n' > "$WORK/noproto.txt"
grep -q "400 Bad Request" "$WORK/noproto.txt" && grep -q "expected the WebSocket subprotocol foxglove.websocket.v1" "$WORK/noproto.txt" \
  || { cat "$WORK/noproto.txt"; die "a WebSocket without the subprotocol was not refused"; }

for _ in $(seq 1200); do alive run || break; sleep 0.1; done
alive run && die "the run did not end in 120 s"
wait "$(pid run)"; rc=$?
# The run's own verdict is not this test's subject (the bridge is checked against its recording);
# a loaded machine may cut a real-time run's end short.
[[ "$rc" == 0 ]] || echo "note: wmr-run exit $rc: $(tail -n 1 "$WORK/run.log")"
kill -TERM "$(pid bridge)"; wait "$(pid bridge)" || die "the bridge did not exit 0"

/usr/bin/python3 - "$WORK/pose.jsonl" "$WORK/run.db" "$WORK/bridge.json" <<'PY' || die "the bridge's samples are not the bus's"
import json, sqlite3, sys
def check(ok, *why):
    if not ok:
        sys.exit("FAIL: " + " ".join(str(w) for w in why))
got = [json.loads(l) for l in open(sys.argv[1])]
db = sqlite3.connect(sys.argv[2])
cols = [c[1] for c in db.execute('pragma table_info("mario/pose")')][1:]
rows = {r[cols.index("seq")]: dict(zip(cols, r)) for r in db.execute('select %s from "mario/pose"' % ",".join('"%s"' % c for c in cols))}
check(len(got) == 40, len(got), "samples")
seqs = [g["msg"]["seq"] for g in got]
check(all(b > a for a, b in zip(seqs, seqs[1:])), "seq not increasing", seqs)
for g in got:
    m = g["msg"]
    check(g["topic"] == "mario/pose" and g["server"] == "wmr-bridge", g)
    r = rows.get(m["seq"])
    check(r is not None, "pose seq", m["seq"], "is not in the recording")
    for c in cols:
        want = str(r[c]) if c == "stamp_ns" else r[c]
        check(m[c] == want, "pose seq", m["seq"], c, "bridge", m[c], "recorded", want)
    check(0 < g["latency_us"] < 5e6, "latency", g["latency_us"])
rep = json.load(open(sys.argv[3]))
check(rep["frames_sent"] >= 41 and rep["clients_connected"] >= 2 and rep["refused"] >= 2, rep)
check(rep["protocol_errors"] >= 3 and rep["channels"] == 11, rep)
lat = sorted(g["latency_us"] for g in got)
print("40 poses equal the recording's; client latency median %.0f us; bridge: stamp -> frame median %s us, p99 %s us"
      % (lat[len(lat) // 2], rep["source_to_frame_us"]["median"], rep["source_to_frame_us"]["p99"]))
PY
shm_check || fail "Fast DDS files left in /dev/shm"
echo OK
