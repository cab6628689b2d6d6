#!/usr/bin/env bash
# Smoke check of wmr-bench-realtime (ctest tools.bench_realtime_smoke): 100 cycles at 50 Hz; the
# output has every field, the latency p99 is finite, every process was measured. Not a timing test.
#   bench_realtime_smoke.sh BENCH_EXE DOMAIN
set -uo pipefail
source "$(dirname "$0")/../../tests/system/common.sh"
BENCH="$1" DOMAIN="$2"
rc=0
msg="$("$BENCH" --cycles 3 --domain "$DOMAIN" 2>&1)" || rc=$?
[[ $rc -ne 0 && "$msg" == *"--cycles"*"'3'"*"10.."* ]] || fail "--cycles 3 not refused: $rc $msg"
out="$("$BENCH" --cycles 100 --set period_s=0.02 --domain "$DOMAIN" --json)" || fail "bench failed"
echo "$out"
echo "$out" | /usr/bin/python3 -c '
import json, math, sys
def check(ok, *why):  # an explicit verdict: assert is a no-op under PYTHONOPTIMIZE
    if not ok:
        sys.exit("FAIL: " + " ".join(str(w) for w in why))
r = json.load(sys.stdin)
check(r["cycles"] == 100 and r["period_s"] == 0.02, (r["cycles"], r["period_s"]))
lat, jit = r["sense_to_actuate_us"], r["wakeup_jitter_us"]
check(lat["count"] >= 50 and math.isfinite(lat["p99"]), lat)
check(0 < lat["median"] <= lat["p99"] <= lat["max"], lat)
check(jit["count"] >= 99 and math.isfinite(jit["p99"]) and jit["median"] <= jit["p99"] <= jit["max"], jit)
names = sorted(p["name"] for p in r["processes"])
check(names == sorted(["recorder", "odometry", "planner", "controller", "supervisor", "robot"]), names)
for p in r["processes"]:
    check(p["cpu_s"] > 0 and p["peak_rss_kib"] > 1000, p)
' || fail "bench output incomplete"
shm_check || fail "Fast DDS files left in /dev/shm"
echo OK
