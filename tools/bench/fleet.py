#!/usr/bin/python3
"""wmr bench fleet: one set of processes serving N emulated robots in real time (docs/FLEET.md).

  tools/wmr bench fleet [--robots 10,50,100,200,500] [--backend fastdds|cyclonedds]
                        [--seconds 10] [--rate-hz 20] [--no-recorder]
                        [--compose GROUP=a,b,...] [--json]

Per N it writes a fleet file of N robots (a mix of the paper's laws: forward and parallel
parking, the eight; starts on a grid), starts robot, odometry, planner, controller, supervisor
and recorder with --fleet on a domain of their own, lets the robot process run --seconds of
periods, stops the rest by PID and reads:
  missed      answers (wheel_cmd{k} of a robot) not in within half of period k, of all the
              robot-periods: the robot's deadline (--report `unanswered`)
  latency     sense-to-actuate (encoders{k} written -> wheel_cmd{k} taken by the robot process),
              median and p99 over every robot-period, µs
  cpu, rss    per process: user+system CPU over the run (% of one core) and peak RSS (MiB),
              from wait4(); --compose GROUP=a,b runs those components in one process
              (wmr-compose, intra-process delivery), reported under GROUP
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
    names = [c for c in ORDER + ["robot"] if not (c == "recorder" and o.no_recorder)]
    readers = 2 + (0 if o.no_recorder else 1)  # clock: planner, controller (+ recorder)
    args["robot"] = ["--wait-readers", "--wait-for", str(readers), "--wait-for-encoders",
                     str(1 + (0 if o.no_recorder else 1)), "--match-timeout", "60",
                     "--max-periods", str(int(round(o.seconds * o.rate_hz))), "--report", report]
    # The processes: each group of --compose, and every other component alone; the robot's last.
    groups = {}
    for name, members in o.groups:
        groups[name] = [m for m in members if m in names]
    grouped = {m for ms in groups.values() for m in ms}
    processes = [(c, [c]) for c in names if c not in grouped] + list(groups.items())
    processes.sort(key=lambda p: "robot" in p[1])
    log = open(os.path.join(tmp, "log%d.txt" % n), "w")
    procs = {}
    usage = {}
    robot_process = None
    try:
        t0 = time.monotonic()
        for pname, members in processes:
            if len(members) == 1:
                cmd = [os.path.join(o.bin, "wmr-" + members[0])] + common + args[members[0]]
            else:
                cmd = [os.path.join(o.bin, "wmr-compose")]
                if "robot" in members:
                    cmd += ["--exit-with", "robot"]
                for i, m in enumerate(members):
                    cmd += (["--"] if i else []) + [m] + common + args[m]
            if "robot" in members:
                robot_process = pname
                t0 = time.monotonic()
            procs[pname] = subprocess.Popen(cmd, stdout=log, stderr=log)
        # A case that cannot keep up may crawl: it is cut after 3 times its length + 60 s.
        limit = time.monotonic() + 3 * o.seconds + 60
        while True:
            pid, status, ru = os.wait4(procs[robot_process].pid, os.WNOHANG)
            if pid != 0:
                break
            if time.monotonic() > limit:
                os.kill(procs[robot_process].pid, signal.SIGKILL)
                _, status, ru = os.wait4(procs[robot_process].pid, 0)
                break
            time.sleep(0.05)
        wall = time.monotonic() - t0
        usage[robot_process] = (status, ru)
        others = [p for p in procs if p != robot_process]
        for c in others:
            if procs[c].poll() is None:
                os.kill(procs[c].pid, signal.SIGINT)
        deadline = time.monotonic() + 20
        for c in others:
            while True:
                pid, st, ru = os.wait4(procs[c].pid, os.WNOHANG)
                if pid != 0:
                    usage[c] = (st, ru)
                    break
                if time.monotonic() > deadline:
                    os.kill(procs[c].pid, signal.SIGKILL)
                    _, st, ru = os.wait4(procs[c].pid, 0)
                    usage[c] = (st, ru)
                    break
                time.sleep(0.05)
    finally:
        for c, p in procs.items():
            if c not in usage:
                try:
                    os.kill(p.pid, signal.SIGKILL)
                    os.waitpid(p.pid, 0)
                except (ProcessLookupError, ChildProcessError):
                    pass
        log.close()
    status = usage[robot_process][0]
    if os.WIFSIGNALED(status) and os.WTERMSIG(status) == signal.SIGKILL:
        # Broken: the robot process did not get through its periods (reported, not an error).
        return {"robots": n, "backend": o.backend, "compose": o.compose, "rate_hz": o.rate_hz,
                "broken": "the robot process did not finish %d periods in %.0f s: cut" %
                          (int(round(o.seconds * o.rate_hz)), wall),
                "processes": {c: {"cpu_pct": round(100.0 * (ru.ru_utime + ru.ru_stime) /
                                                   max(wall, 1e-9), 1),
                                  "rss_mib": round(ru.ru_maxrss / 1024.0, 1)}
                              for c, (st, ru) in usage.items()}}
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
        "robots": n, "backend": o.backend, "compose": o.compose, "rate_hz": o.rate_hz, "periods": r["periods"],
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
    ap.add_argument("--compose", action="append", default=[],
                    help="GROUP=a,b,...: those components in one process (wmr-compose)")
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
    o.groups = []
    for g in o.compose:
        name, _, members = g.partition("=")
        members = [m for m in members.split(",") if m]
        if not name or len(members) < 2 or any(m not in ORDER + ["robot"] for m in members):
            sys.exit("wmr bench fleet: --compose %s: expected GROUP=a,b,... of %s" %
                     (g, ", ".join(ORDER + ["robot"])))
        o.groups.append((name, members))
    rows = []
    with tempfile.TemporaryDirectory(prefix="wmr-bench-fleet-") as tmp:
        for n in sizes:
            rows.append(run_case(o, n, o.domain, tmp))
            if not o.json:
                print_row(rows[-1], header=len(rows) == 1)
    if o.json:
        print(json.dumps(rows, indent=2))


def print_row(r, header):
    procs = list(r["processes"])
    if header:
        print("fleet in real time, %s, %g Hz%s: robot-periods answered within half a period" %
              (r["backend"], r["rate_hz"],
               "".join(", --compose " + c for c in r["compose"])))
        print("%5s %8s %7s %8s %8s  %s  %10s" % (
            "N", "periods", "missed", "med µs", "p99 µs",
            " ".join("%-16s" % (p + " cpu%/MiB") for p in procs), "samples/s"))
    if "broken" in r:
        print("%5d  BROKEN: %s" % (r["robots"], r["broken"]), flush=True)
        return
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
