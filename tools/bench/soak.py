#!/usr/bin/python3
"""wmr bench soak: N robots in real time for M minutes, every process sampled (docs/PERFORMANCE.md).

    tools/wmr bench soak [--minutes 30] [--robots 10] [--sample-s 10] [--backend fastdds]
                         [--domain 229] [--out DIR]

One wmr-launch deployment on this host: per robot r0..r{N-1} a wmr-robot (the emulator, 20 Hz,
--report every sample period), a wmr-odometry, a wmr-planner and a wmr-supervisor running a
posture step that parks and then holds the robot at its goal for the whole soak (every period
still carries encoders, a pose, a command); one wmr-controller and one wmr-recorder serve them
all. Every --sample-s: each process's RSS (VmRSS), open fds and threads, and each robot's
sense-to-actuate p99 over that window. At the end: per process kind the RSS growth after a
one-minute warm-up until the last two samples (MB, and MB/hour), the fd and thread counts seen,
the p99 per window (min, median, max), commands unanswered, and the samples the recording lost
(seq gaps). `--summarize-only DIR`: the summary of an earlier soak's samples again.
Writes DIR/samples.jsonl, DIR/summary.json and DIR/soak.db (the recording).
"""
import argparse
import json
import os
import signal
import statistics
import subprocess
import sys
import time


def proc_stat(pid):
    out = {}
    try:
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    out["rss_kb"] = int(line.split()[1])
                elif line.startswith("Threads:"):
                    out["threads"] = int(line.split()[1])
        out["fds"] = len(os.listdir("/proc/%d/fd" % pid))
    except (FileNotFoundError, ProcessLookupError, PermissionError):
        return None
    return out


def children(pid):
    try:
        with open("/proc/%d/task/%d/children" % (pid, pid)) as f:
            return [int(p) for p in f.read().split()]
    except FileNotFoundError:
        return []


def name_of(pid):
    try:
        with open("/proc/%d/cmdline" % pid, "rb") as f:
            argv = f.read().split(b"\0")
    except FileNotFoundError:
        return None
    exe = os.path.basename(argv[0].decode())
    robots = [argv[i + 1].decode() for i, a in enumerate(argv[:-1]) if a == b"--robot"]
    return exe + ("" if len(robots) != 1 else ":" + robots[0])


def deployment(a, task, out):
    robots = ["r%d" % i for i in range(a.robots)]
    common = ["--mode", "realtime", "--profile", "supermario", "--log-level", "warn"]
    comps = []
    rec = ["--out", os.path.join(out, "soak.db")] + common
    ctl = list(common)
    for r in robots:
        rec += ["--robot", r]
        ctl += ["--robot", r]
    comps.append({"name": "recorder", "executable": "wmr-recorder", "args": rec})
    comps.append({"name": "controller", "executable": "wmr-controller", "args": ctl,
                  "ok_exit": [0, 1]})
    for i, r in enumerate(robots):
        mine = ["--robot", r] + common
        comps.append({"name": "odometry_" + r, "executable": "wmr-odometry",
                      "args": mine + ["--initial-pose-from", task]})
        comps.append({"name": "planner_" + r, "executable": "wmr-planner", "args": mine})
        sup = {"name": "supervisor_" + r, "executable": "wmr-supervisor", "args": mine + [task]}
        if i == 0:
            sup["exit_with"] = True
        comps.append(sup)
        comps.append({"name": "robot_" + r, "executable": "wmr-robot",
                      "args": mine + ["--driver", "emulator", "--initial-pose-from", task,
                                      "--report", os.path.join(out, "robot_%s.json" % r),
                                      "--report-every-s", str(a.sample_s)]})
    return {"name": "soak", "domain": a.domain, "backend": a.backend, "grace_s": 5,
            "components": comps}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("bin")
    ap.add_argument("--minutes", type=float, default=30.0)
    ap.add_argument("--robots", type=int, default=10)
    ap.add_argument("--sample-s", type=float, default=10.0)
    ap.add_argument("--backend", default="fastdds", choices=["fastdds", "cyclonedds"])
    ap.add_argument("--domain", type=int, default=229)
    ap.add_argument("--out", default="out/soak")
    ap.add_argument("--summarize-only", action="store_true",
                    help="only summarize the samples already in --out")
    a = ap.parse_args()
    if a.summarize_only:
        print(json.dumps(summarize(os.path.abspath(a.out), a, 0), indent=1))
        return 0
    if not (0 < a.minutes <= 24 * 60):
        sys.exit("--minutes %g: expected (0, 1440]" % a.minutes)
    if not (1 <= a.robots <= 64):
        sys.exit("--robots %d: expected 1 to 64" % a.robots)
    if not (1 <= a.sample_s <= 600):
        sys.exit("--sample-s %g: expected 1 to 600 s" % a.sample_s)
    out = os.path.abspath(a.out)
    os.makedirs(out, exist_ok=True)
    for f in os.listdir(out):
        if f.startswith("soak.db") or f.startswith("robot_") or f.endswith(".jsonl"):
            os.remove(os.path.join(out, f))
    task = os.path.join(out, "soak_task.yaml")
    hold_s = a.minutes * 60.0
    with open(task, "w") as f:
        f.write("name: soak\ninitial_pose: [-0.5, -0.5, 0.0]\nsteps:\n"
                "  - label: park, then hold at the goal\n    posture: [0.0, 0.0, 0.0]\n"
                "    law: polar\n    params: {k1: 1, k2: 3, k3: 2}\n"
                "    duration_s: %g\n" % hold_s)
    dep = os.path.join(out, "soak.yaml")
    with open(dep, "w") as f:
        json.dump(deployment(a, task, out), f, indent=1)  # JSON is YAML
    log = open(os.path.join(out, "launch.log"), "w")
    launcher = subprocess.Popen([a.bin + "/wmr-launch", dep], stdout=log, stderr=subprocess.STDOUT)
    samples = open(os.path.join(out, "samples.jsonl"), "w")
    start = time.monotonic()
    print("soak: %d robots, %d processes, %g min; sampling every %g s into %s" % (
        a.robots, 4 * a.robots + 2, a.minutes, a.sample_s, out), flush=True)
    try:
        while launcher.poll() is None:
            time.sleep(a.sample_s)
            t = time.monotonic() - start
            row = {"t_s": round(t, 1), "procs": {}, "p99_us": {}}
            for pid in children(launcher.pid):
                n = name_of(pid)
                st = proc_stat(pid)
                if n and st:
                    row["procs"][n] = st
            for i in range(a.robots):
                try:
                    with open(os.path.join(out, "robot_r%d.json" % i)) as f:
                        w = json.load(f).get("window", {}).get("sense_to_actuate_us", {})
                    if w.get("p99") is not None:
                        row["p99_us"]["r%d" % i] = w["p99"]
                except (FileNotFoundError, json.JSONDecodeError):
                    pass
            samples.write(json.dumps(row) + "\n")
            samples.flush()
            rss = sum(p["rss_kb"] for p in row["procs"].values()) / 1024
            p99 = max(row["p99_us"].values()) if row["p99_us"] else float("nan")
            print("t %6.0f s: %d processes, RSS %.0f MB in all, worst window p99 %.0f us" % (
                t, len(row["procs"]), rss, p99), flush=True)
    except KeyboardInterrupt:
        launcher.send_signal(signal.SIGINT)
    rc = launcher.wait()
    samples.close()
    summary = summarize(out, a, rc)
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    print(json.dumps(summary, indent=1))
    return 0 if rc == 0 else 1


def summarize(out, a, rc):
    rows = [json.loads(l) for l in open(os.path.join(out, "samples.jsonl"))]
    # After a one-minute warm-up, and before the end (the last two samples may see processes
    # stopping: fewer threads and fds).
    end = rows[-1]["t_s"] - 2 * a.sample_s if rows else 0.0
    warm = [r for r in rows if 60.0 <= r["t_s"] <= end] or rows
    kinds = {}
    for r in warm:
        for n, st in r["procs"].items():
            kinds.setdefault(n.split(":")[0], {}).setdefault(n, []).append((r["t_s"], st))
    per_kind = {}
    for kind, procs in sorted(kinds.items()):
        growth = []
        fds = set()
        threads = set()
        for series in procs.values():
            (t0, s0), (t1, s1) = series[0], series[-1]
            growth.append(((s1["rss_kb"] - s0["rss_kb"]) / 1024, max(t1 - t0, 1.0)))
            fds |= {s["fds"] for _, s in series}
            threads |= {s["threads"] for _, s in series}
        worst = max(growth, key=lambda g: g[0])
        per_kind[kind] = {
            "processes": len(procs),
            "rss_mb_first": round(min(s["rss_kb"] for p in procs.values() for _, s in p[:1]) / 1024, 1),
            "rss_growth_mb_max": round(worst[0], 2),
            "rss_growth_mb_per_hour_max": round(worst[0] * 3600 / worst[1], 2),
            "fds_seen": sorted(fds), "threads_seen": sorted(threads)}
    p99s = [v for r in warm for v in r["p99_us"].values()]
    unanswered = 0
    for i in range(a.robots):
        try:
            unanswered += json.load(open(os.path.join(out, "robot_r%d.json" % i)))["unanswered_once_served"]
        except (FileNotFoundError, KeyError, json.JSONDecodeError):
            pass
    info = subprocess.run([a.bin + "/wmr-recording", "info", os.path.join(out, "soak.db")],
                          capture_output=True, text=True)
    gaps = 0
    for line in info.stdout.splitlines():
        parts = line.split()
        if len(parts) >= 6 and "/" in parts[0] and parts[-2].isdigit():
            gaps += int(parts[-2])
    return {"robots": a.robots, "minutes": a.minutes, "backend": a.backend, "exit_code": rc,
            "samples": len(rows), "per_kind": per_kind,
            "window_p99_us": {"min": min(p99s), "median": statistics.median(p99s),
                              "max": max(p99s)} if p99s else None,
            "commands_unanswered_once_served": unanswered,
            "recording_seq_gaps": gaps, "recording_info_rc": info.returncode}


if __name__ == "__main__":
    sys.exit(main())
