#!/usr/bin/env bash
# Smoke check of wmr-bench-realtime (ctest tools.bench_realtime_smoke): 100 cycles at 50 Hz; the
# output has every field, the latency p99 is finite, every process was measured. Not a timing test.
#   bench_realtime_smoke.sh BENCH_EXE DOMAIN
set -uo pipefail
source "$(dirname "$0")/../../tests/system/common.sh"
BENCH="$1" DOMAIN="$2"
rc=0
msg="$("$BENCH" --cycles 3 --domain "$DOMAIN" 2>&1)" || rc=$?
[[ $rc -eq 2 && "$msg" == *"--cycles 3: expected at least 10"* ]] || fail "--cycles 3 not refused: $rc $msg"
out="$("$BENCH" --cycles 100 --set period_s=0.02 --domain "$DOMAIN" --json)" || fail "bench failed"
echo "$out"
echo "$out" | /usr/bin/python3 -c '
import json, math, sys
r = json.load(sys.stdin)
assert r["cycles"] == 100 and r["period_s"] == 0.02, (r["cycles"], r["period_s"])
lat, jit = r["sense_to_actuate_us"], r["wakeup_jitter_us"]
assert lat["count"] >= 50 and math.isfinite(lat["p99"]), lat
assert 0 < lat["median"] <= lat["p99"] <= lat["max"], lat
assert jit["count"] >= 99 and math.isfinite(jit["p99"]) and jit["median"] <= jit["p99"] <= jit["max"], jit
names = sorted(p["name"] for p in r["processes"])
assert names == sorted(["recorder", "odometry", "planner", "controller", "supervisor", "robot"]), names
for p in r["processes"]:
    assert p["cpu_s"] > 0 and p["peak_rss_kib"] > 1000, p
' || fail "bench output incomplete"
shm_check || fail "Fast DDS files left in /dev/shm"
echo OK
