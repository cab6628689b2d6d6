#!/usr/bin/env bash
# wmr topic list | echo | hz against real processes in real time (ctest system.topic.*): a
# wmr-robot (emulator, 20 Hz), its wmr-odometry and a wmr-controller on BACKEND; wmr-topic on
# TOOL_BACKEND (default: the same; another one: the mixed deployment).
# Checks: `list` shows mario/encoders written by wmr-robot and read by wmr-odometry, mario/pose
# written by wmr-odometry and read by wmr-controller, wheel_cmd the other way, with their QoS; `echo --once`
# prints a robot_status of the emulator and an encoder sample of mario (JSON and the describe
# form); `hz` gives 20 Hz ± 15 % for mario/encoders; an unknown topic and a bad robot name exit 2
# naming the value and listing the valid topics.
#   topic.sh BIN_DIR DOMAIN BACKEND [TOOL_BACKEND]
set -uo pipefail
source "$(dirname "$0")/common.sh"
BIN="$1" DOMAIN="$2" BACKEND="$3" TOOL_BACKEND="${4:-$3}"
WORK="$(mktemp -d /tmp/wmr-topic-XXXXXX)"
source "$(dirname "$0")/processes.sh" || exit 1
c=(--mode realtime --profile ideal --domain "$DOMAIN" --backend "$BACKEND" --log-level warn)
t=(--domain "$DOMAIN" --backend "$TOOL_BACKEND" --log-level warn)

start odometry "$BIN/wmr-odometry" "${c[@]}" --robot mario
start controller "$BIN/wmr-controller" "${c[@]}" --robot mario
start robot "$BIN/wmr-robot" "${c[@]}" --robot mario --wait-readers --wait-for 1 \
  --wait-for-encoders 1

# list: until every endpoint checked below is there, both sides of each topic (discovery takes a moment: a Fast DDS
# participant may need the others' announcement period, 3 s, to see them).
for _ in $(seq 20); do
  "$BIN/wmr-topic" list --json --wait-s 1 "${t[@]}" > "$WORK/list.json" 2> "$WORK/list.err" ||
    die "wmr-topic list exited with $? ($(cat "$WORK/list.err"))"
  /usr/bin/python3 - "$WORK/list.json" <<'PY' && break
import json, sys
t = {x["name"]: x for x in json.load(open(sys.argv[1]))["topics"]}
n = lambda topic, side: len(t.get(topic, {}).get(side, []))
sys.exit(0 if all(n(topic, side) for topic in ("mario/encoders", "mario/pose", "mario/wheel_cmd")
                  for side in ("readers", "writers")) else 1)
PY
done
/usr/bin/python3 - "$WORK/list.json" <<'PY' || die "wmr-topic list: wrong topics (above)"
import json, sys
j = json.load(open(sys.argv[1]))
t = {x["name"]: x for x in j["topics"]}
def check(ok, *why):
    if not ok:
        print(json.dumps(j, indent=1))
        sys.exit("FAIL: " + " ".join(str(w) for w in why))
def who(topic, side):
    return sorted(e["participant"] for e in t[topic][side])
check("mario/encoders" in t and "mario/pose" in t, "topics:", sorted(t))
check(t["mario/encoders"]["types"] == ["wmr::msg::EncoderSample"], t["mario/encoders"])
check(t["mario/encoders"]["known"], "mario/encoders not known")
check(who("mario/encoders", "writers") == ["wmr-robot"], who("mario/encoders", "writers"))
check(who("mario/encoders", "readers") == ["wmr-odometry"], who("mario/encoders", "readers"))
check(t["mario/encoders"]["writers"][0]["reliability"] == "best_effort", "radio is best effort")
check(who("mario/pose", "writers") == ["wmr-odometry"], who("mario/pose", "writers"))
check(who("mario/pose", "readers") == ["wmr-controller"], who("mario/pose", "readers"))
check(who("mario/wheel_cmd", "readers") == ["wmr-robot"], who("mario/wheel_cmd", "readers"))
check(t["mario/pose"]["writers"][0]["durability"] == "transient_local", "state is transient local")
check(who("mario/wheel_cmd", "writers") == ["wmr-controller"], who("mario/wheel_cmd", "writers"))
check(set(j["participants"]) >= {"wmr-robot", "wmr-odometry", "wmr-controller"}, j["participants"])
print("list: %d topics, %d participants" % (len(t), len(j["participants"])))
PY
# The human form names the same.
"$BIN/wmr-topic" list --robot mario --wait-s 4 "${t[@]}" > "$WORK/list.txt" || die "wmr-topic list (text)"
grep -q "^mario/encoders  wmr::msg::EncoderSample$" "$WORK/list.txt" || { cat "$WORK/list.txt"; die "list: no encoders line"; }
grep -q "writers 1: wmr-robot" "$WORK/list.txt" || die "list: no robot writer"

# echo --once: a latched topic (robot_status, state: the newest value at once) and a best-effort
# one (encoders, radio), as JSON; then the describe form.
timeout 20 "$BIN/wmr-topic" echo mario/robot_status --once --json --timeout-s 10 "${t[@]}" \
  > "$WORK/status.json" || die "echo mario/robot_status exited with $?"
timeout 20 "$BIN/wmr-topic" echo mario/encoders --once --json --timeout-s 10 "${t[@]}" \
  > "$WORK/encoders.json" || die "echo mario/encoders exited with $?"
/usr/bin/python3 - "$WORK/status.json" "$WORK/encoders.json" <<'PY' || die "echo: wrong samples"
import json, sys
def check(ok, *why):
    if not ok:
        sys.exit("FAIL: " + " ".join(str(w) for w in why))
lines = [open(f).read().splitlines() for f in sys.argv[1:3]]
check(all(len(l) == 1 for l in lines), "--once printed", [len(l) for l in lines], "lines")
status, enc = (json.loads(l[0]) for l in lines)
check(status["topic"] == "mario/robot_status", status["topic"])
check(status["data"]["robot"] == "mario" and status["data"]["driver"] == "emulator", status["data"])
check(status["data"]["link_state"] == 0, "link_state", status["data"]["link_state"])
check(enc["topic"] == "mario/encoders" and enc["data"]["robot"] == "mario", enc)
check(enc["data"]["seq"] > 0 and enc["source_timestamp_ns"] > 0, enc)
print("echo: robot_status of the %s driver, encoders seq %d" % (status["data"]["driver"], enc["data"]["seq"]))
PY
timeout 20 "$BIN/wmr-topic" echo mario/encoders --count 2 --timeout-s 10 "${t[@]}" > "$WORK/enc.txt" ||
  die "echo --count 2 exited with $?"
[[ "$(grep -c '^---$' "$WORK/enc.txt")" == 2 ]] || { cat "$WORK/enc.txt"; die "echo --count 2: not two samples"; }
grep -q '^{robot: "mario", seq: ' "$WORK/enc.txt" || { cat "$WORK/enc.txt"; die "echo: not the describe form"; }

# hz: the robot's 20 Hz. 6 s: Fast DDS may take a few seconds to discover the robot (its
# announcements are seconds apart), and at least 40 intervals must remain after that.
timeout 25 "$BIN/wmr-topic" hz mario/encoders --duration 6 --json "${t[@]}" > "$WORK/hz.json" ||
  die "hz exited with $?"
/usr/bin/python3 - "$WORK/hz.json" <<'PY' || die "hz: not 20 Hz"
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
s = lines[-1]["summary"]
print("hz: %.2f Hz over %d intervals, std dev %.4f s; %d per-second reports"
      % (s["rate_hz"], s["intervals"], s["std_dev_s"], len(lines) - 1))
if not (17 <= s["rate_hz"] <= 23 and s["intervals"] >= 40 and len(lines) >= 3):
    sys.exit("FAIL: expected about 20 Hz over at least 40 intervals: %s" % s)
PY

# Bad input: exit 2, the value named, the valid topics listed.
"$BIN/wmr-topic" echo mario/posee --once "${t[@]}" > /dev/null 2> "$WORK/bad1.err"; rc=$?
[[ $rc -eq 2 ]] || die "echo mario/posee exited with $rc, expected 2"
grep -q "unknown topic 'posee' in 'mario/posee': expected one of: wheel_cmd, encoders" "$WORK/bad1.err" ||
  { cat "$WORK/bad1.err"; die "echo mario/posee: message"; }
"$BIN/wmr-topic" hz 9mario/pose "${t[@]}" > /dev/null 2> "$WORK/bad2.err"; rc=$?
[[ $rc -eq 2 ]] || die "hz 9mario/pose exited with $rc, expected 2"
grep -q "robot name '9mario' in '9mario/pose'" "$WORK/bad2.err" || { cat "$WORK/bad2.err"; die "hz 9mario/pose: message"; }

for n in robot odometry controller; do alive "$n" || die "$n ended early"; done
for n in robot odometry controller; do kill -TERM "$(pid "$n")"; done
for n in robot odometry controller; do
  wait "$(pid "$n")"; rc=$?
  [[ $rc -eq 0 ]] || die "$n exited with $rc after SIGTERM"
done
shm_check || fail "Fast DDS files left in /dev/shm"
echo OK
