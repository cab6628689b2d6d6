#!/usr/bin/python3
"""wmr bench lockstep: the wall time of a lockstep task run, split into six processes, composed
(wmr-compose) and in process (wmr sim --task), on both vendors.

  tools/wmr bench lockstep [--task deploy/tasks/eight_matched.yaml] [--runs 5] [--json]

Each case runs --runs times, interleaved (case after case, round after round), so that a change of
the machine's load touches every case alike. It prints per case the median and the minimum of the
wall time `wmr run` reports (the deployment from the first process started to the last one
reaped) and of the whole command (with the report from the recording). Every run must exit 0 and
report the same JSON as `wmr sim --task` (the lockstep runs are bit for bit equal): a run that
does not is an error, not a number.
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import time

CASES = [
    # name, wmr run arguments (None: wmr sim --task, in process)
    ("split fastdds", ["--backend", "fastdds"]),
    ("split cyclonedds", ["--backend", "cyclonedds"]),
    ("composed control fastdds", ["--backend", "fastdds", "--compose",
                                  "control=odometry,planner,controller"]),
    ("composed control cyclonedds", ["--backend", "cyclonedds", "--compose",
                                     "control=odometry,planner,controller"]),
    ("composed all fastdds", ["--backend", "fastdds", "--compose",
                              "all=recorder,odometry,planner,controller,supervisor,robot"]),
    ("composed all cyclonedds", ["--backend", "cyclonedds", "--compose",
                                 "all=recorder,odometry,planner,controller,supervisor,robot"]),
    ("in process (wmr sim)", None),
]
WALL = re.compile(r"periods in ([0-9.e+-]+) s wall")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("bin", help="the build's bin folder (tools/wmr passes it)")
    ap.add_argument("--task", default=os.path.join(os.path.dirname(__file__), "..", "..",
                                                   "deploy", "tasks", "eight_matched.yaml"))
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--json", action="store_true")
    o = ap.parse_args()
    if o.runs < 1:
        sys.exit("wmr bench lockstep: --runs %d: expected 1 or more" % o.runs)
    sim = subprocess.run([os.path.join(o.bin, "wmr-sim"), "--task", o.task, "--json"],
                         capture_output=True, text=True)
    if sim.returncode != 0:
        sys.exit("wmr bench lockstep: wmr sim --task %s failed: %s" % (o.task, sim.stderr))
    expected = sim.stdout
    results = {name: {"deployment_s": [], "command_s": []} for name, _ in CASES}
    for r in range(o.runs):
        for name, args in CASES:
            t0 = time.monotonic()
            if args is None:
                p = subprocess.run([os.path.join(o.bin, "wmr-sim"), "--task", o.task, "--json"],
                                   capture_output=True, text=True)
            else:
                p = subprocess.run([os.path.join(o.bin, "wmr-run"), o.task, "--quiet", "--json"]
                                   + args, capture_output=True, text=True)
            took = time.monotonic() - t0
            if p.returncode != 0 or p.stdout != expected:
                sys.exit("wmr bench lockstep: %s, run %d: exit %d%s\n%s" % (
                    name, r + 1, p.returncode,
                    "" if p.stdout == expected else ", report differs from wmr sim",
                    p.stderr[-2000:]))
            m = WALL.search(p.stderr)
            results[name]["deployment_s"].append(float(m.group(1)) if m else took)
            results[name]["command_s"].append(took)
            print("run %d/%d %-28s %.3f s" % (r + 1, o.runs, name, took), file=sys.stderr)
    out = {"task": os.path.basename(o.task), "runs": o.runs, "cases": []}
    for name, args in CASES:
        d, c = results[name]["deployment_s"], results[name]["command_s"]
        out["cases"].append({"case": name, "args": args or ["wmr sim --task"],
                             "deployment_median_s": statistics.median(d),
                             "deployment_min_s": min(d),
                             "command_median_s": statistics.median(c), "command_min_s": min(c)})
    if o.json:
        print(json.dumps(out, indent=2))
        return
    print("%s, %d runs per case, interleaved; every report equal to wmr sim --task" % (
        out["task"], o.runs))
    print("%-28s %12s %10s %12s %10s" % ("case", "deploy med s", "min s", "command med", "min s"))
    for c in out["cases"]:
        print("%-28s %12.3f %10.3f %12.3f %10.3f" % (
            c["case"], c["deployment_median_s"], c["deployment_min_s"], c["command_median_s"],
            c["command_min_s"]))


if __name__ == "__main__":
    main()
