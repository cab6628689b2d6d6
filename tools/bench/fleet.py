#!/usr/bin/python3
"""wmr bench fleet: one set of processes serving N emulated robots in real time (docs/FLEET.md).

  tools/wmr bench fleet [--robots 10,50,100,200,500] [--backend fastdds|cyclonedds]
                        [--seconds 10] [--rate-hz 20] [--no-recorder] [--json]

Per N it writes a fleet file of N robots (a mix of the paper's laws: forward and parallel
parking, the eight; starts on a grid), starts robot, odometry, planner, controller, supervisor
and recorder with --fleet on a domain of their own, lets the robot process run --seconds of
periods, stops the rest by PID and reads:
  missed      answers (wheel_cmd{k} of a robot) not in within half of period k, of all the
              robot-periods: the robot's deadline (--report `unanswered`)
  latency     sense-to-actuate (encoders{k} written -> wheel_cmd{k} taken by the robot process),
              median and p99 over every robot-period, µs
  cpu, rss    per process: user+system CPU over the run (% of one core) and peak RSS (MiB),
              from wait4()
  samples/s   every sample the recorder stored (all topics), per second of the run
A run whose robot process fails, or whose supervisor never started the robots, is an error, not a
number.
"""
import argparse
import json
import os
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TASKS = ["forward_parking_polar.yaml", "parallel_parking_dfl.yaml", "eight_matched.yaml",
         "forward_parking_smooth_tv.yaml", "parallel_parking_polar.yaml", "eight_offset.yaml"]
ORDER = ["odometry", "planner", "controller", "supervisor", "recorder"]


def fleet_file(path, n):
    lines = ["fleet: bench", "robots:"]
    for i in range(n):
        task = os.path.join(ROOT, "deploy", "tasks", TASKS[i % len(TASKS)])
        lines.append("  - {name: r%03d, task: %s}" % (i, task))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def run_case(o, n, domain, tmp):
    fleet = os.path.join(tmp, "fleet%d.yaml" % n)
    fleet_file(fleet, n)
    report = os.path.join(tmp, "robot%d.json" % n)
    db = os.path.join(tmp, "rec%d.db" % n)
    common = ["--fleet", fleet, "--mode", "realtime", "--domain", str(domain),
              "--backend", o.backend, "--log-level", "warn"]
    period_s = 1.0 / o.rate_hz
    if abs(period_s - 0.05) > 1e-12:
        common += ["--set", "period_s=%g" % period_s]
    args = {
        "odometry": [], "planner": [], "controller": [], "supervisor": [],
        "recorder": ["--out", db],
    }
    names = [c for c in ORDER if not (c == "recorder" and o.no_recorder)]
    log = open(os.path.join(tmp, "log%d.txt" % n), "w")
    procs = {}
    try:
        for c in names:
            procs[c] = subprocess.Popen([os.path.join(o.bin, "wmr-" + c)] + common + args[c],
                                        stdout=log, stderr=log)
        readers = 2 + (0 if o.no_recorder else 1)  # clock: planner, controller (+ recorder)
        robot = [os.path.join(o.bin, "wmr-robot")] + common + [
            "--wait-readers", "--wait-for", str(readers), "--wait-for-encoders",
            str(1 + (0 if o.no_recorder else 1)), "--match-timeout", "60",
            "--max-periods", str(int(round(o.seconds * o.rate_hz))), "--report", report]
        t0 = time.monotonic()
        procs["robot"] = subprocess.Popen(robot, stdout=log, stderr=log)
        usage = {}
        _, status, ru = os.wait4(procs["robot"].pid, 0)
        wall = time.monotonic() - t0
        usage["robot"] = (status, ru)
        for c in names:
            if procs[c].poll() is None:
                os.kill(procs[c].pid, signal.SIGINT)
        deadline = time.monotonic() + 20
        for c in names:
            while True:
                pid, status, ru = os.wait4(procs[c].pid, os.WNOHANG)
                if pid != 0:
                    usage[c] = (status, ru)
                    break
                if time.monotonic() > deadline:
                    os.kill(procs[c].pid, signal.SIGKILL)
                    _, status, ru = os.wait4(procs[c].pid, 0)
                    usage[c] = (status, ru)
                    break
                time.sleep(0.05)
    finally:
        for p in procs.values():
            if p.returncode is None:
                try:
                    os.kill(p.pid, signal.SIGKILL)
                    os.waitpid(p.pid, 0)
                except (ProcessLookupError, ChildProcessError):
                    pass
        log.close()
    status = usage["robot"][0]
    if not os.WIFEXITED(status) or os.WEXITSTATUS(status) != 0 or not os.path.exists(report):
        tail = open(os.path.join(tmp, "log%d.txt" % n)).read()[-3000:]
        sys.exit("wmr bench fleet: N=%d: the robot process failed (status %d):\n%s" %
                 (n, status, tail))
    with open(report) as f:
        r = json.load(f)
    if r["commands"]["accepted"] == 0:
        sys.exit("wmr bench fleet: N=%d: no command was accepted (did the supervisor start?)" % n)
    robot_periods = sum(p["periods"] for p in r["per_robot"])
    expected = robot_periods  # every robot-period is answered or missed
    out = {
        "robots": n, "backend": o.backend, "rate_hz": o.rate_hz, "periods": r["periods"],
        "wall_s": round(wall, 3),
        "robot_periods": robot_periods,
        "missed": r["unanswered"], "late_periods": r["late_periods"],
        "overruns": r["overruns"],
        "accepted": r["commands"]["accepted"],
        "latency_us": r["sense_to_actuate_us"],
        "processes": {},
    }
    period_wall = r["periods"] * period_s
    for c, (st, ru) in usage.items():
        out["processes"][c] = {
            "cpu_pct": round(100.0 * (ru.ru_utime + ru.ru_stime) / max(wall, 1e-9), 1),
            "rss_mib": round(ru.ru_maxrss / 1024.0, 1),
        }
    if not o.no_recorder and os.path.exists(db):
        con = sqlite3.connect(db)
        total = con.execute("SELECT SUM(samples) FROM topics").fetchone()[0] or 0
        con.close()
        out["samples_per_s"] = round(total / max(period_wall, 1e-9))
    del expected
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("bin")
    ap.add_argument("--robots", default="10,50,100,200,500")
    ap.add_argument("--backend", default="fastdds", choices=["fastdds", "cyclonedds"])
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--rate-hz", type=float, default=20.0)
    ap.add_argument("--domain", type=int, default=229)
    ap.add_argument("--no-recorder", action="store_true")
    ap.add_argument("--json", action="store_true")
    o = ap.parse_args()
    try:
        sizes = [int(x) for x in o.robots.split(",") if x.strip()]
    except ValueError:
        sys.exit("wmr bench fleet: --robots %s: expected a comma-separated list of counts" %
                 o.robots)
    if not sizes or any(n < 1 or n > 1000 for n in sizes):
        sys.exit("wmr bench fleet: --robots %s: expected counts of 1..1000" % o.robots)
    if not (1.0 <= o.rate_hz <= 200.0) or not (1.0 <= o.seconds <= 600.0):
        sys.exit("wmr bench fleet: --rate-hz in 1..200 and --seconds in 1..600 expected")
    rows = []
    with tempfile.TemporaryDirectory(prefix="wmr-bench-fleet-") as tmp:
        for n in sizes:
            rows.append(run_case(o, n, o.domain, tmp))
            if not o.json:
                print_row(rows[-1], header=len(rows) == 1)
    if o.json:
        print(json.dumps(rows, indent=2))


def print_row(r, header):
    procs = ["robot", "odometry", "planner", "controller", "supervisor", "recorder"]
    if header:
        print("fleet in real time, %s, %g Hz: robot-periods answered within half a period" %
              (r["backend"], r["rate_hz"]))
        print("%5s %8s %7s %8s %8s  %s  %10s" % (
            "N", "periods", "missed", "med µs", "p99 µs",
            " ".join("%-16s" % (p + " cpu%/MiB") for p in procs), "samples/s"))
    lat = r["latency_us"]
    cells = []
    for p in procs:
        q = r["processes"].get(p)
        cells.append("%-16s" % ("%5.1f / %5.1f" % (q["cpu_pct"], q["rss_mib"]) if q else "-"))
    print("%5d %8d %7d %8s %8s  %s  %10s" % (
        r["robots"], r["robot_periods"], r["missed"],
        "%.0f" % lat["median"] if lat["median"] is not None else "-",
        "%.0f" % lat["p99"] if lat["p99"] is not None else "-",
        " ".join(cells), r.get("samples_per_s", "-")), flush=True)


if __name__ == "__main__":
    main()
