#!/usr/bin/env bash
# Smoke check of tools/bench/fleet.py (ctest tools.bench_fleet_smoke): a real-time fleet of 4
# robots for 2 s, split and composed; every robot served (commands accepted, sense-to-actuate
# measured), every process measured, bad arguments refused. Not a timing test: the figures are
# `tools/wmr bench fleet` (docs/PERFORMANCE.md, "A fleet").
#   bench_fleet_smoke.sh BIN_DIR DOMAIN
set -uo pipefail
source "$(dirname "$0")/../../tests/system/common.sh"
BIN="$1" DOMAIN="$2"
BENCH=(/usr/bin/python3 "$(dirname "$0")/fleet.py" "$BIN" --domain "$DOMAIN")
msg="$("${BENCH[@]}" --robots 0 2>&1)" && fail "--robots 0 not refused"
[[ "$msg" == *"--robots 0: expected counts of 1..1000"* ]] || fail "--robots 0: $msg"
msg="$("${BENCH[@]}" --compose oops 2>&1)" && fail "--compose oops not refused"
[[ "$msg" == *"--compose oops: expected GROUP=a,b"* ]] || fail "--compose oops: $msg"
for compose in "" "--compose=control=odometry,planner,controller"; do
  out="$("${BENCH[@]}" --robots 4 --seconds 2 --json $compose)" || fail "bench failed ($compose)"
  echo "$out"
  echo "$out" | EXPECT="$compose" /usr/bin/python3 -c '
import json, os, sys
def check(ok, *why):  # an explicit verdict: assert is a no-op under PYTHONOPTIMIZE
    if not ok:
        sys.exit("FAIL: " + " ".join(str(w) for w in why))
[r] = json.load(sys.stdin)
check(r["robots"] == 4 and r["periods"] == 40 and r["robot_periods"] == 160, r)
check(r["accepted"] > 0 and r["latency_us"]["count"] > 0, r["accepted"], r["latency_us"])
names = set(r["processes"])
want = {"control", "robot", "supervisor", "recorder"} if os.environ["EXPECT"] else \
    {"robot", "odometry", "planner", "controller", "supervisor", "recorder"}
check(names == want, names)
check(all(p["rss_mib"] > 1 for p in r["processes"].values()), r["processes"])
check(r["samples_per_s"] > 0, r)
' || fail "bench output incomplete ($compose)"
done
shm_check || fail "Fast DDS files left in /dev/shm"
echo OK
