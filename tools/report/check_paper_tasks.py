#!/usr/bin/python3
"""The report's matrix is `wmr sim all`'s, and each deploy/tasks/paper/SCENARIO_LAW.yaml runs
exactly `wmr sim SCENARIO --law LAW`: every number of `wmr-sim --task FILE --json` equals the
scenario's (both profiles). Usage: check_paper_tasks.py WMR_SIM"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import wmr_report  # noqa: E402

sim = sys.argv[1]
failures = []
# 1. The matrix is the one `wmr sim all` runs (`wmr-sim scenarios`: "NAME  desc", "    laws: ...").
listed, scenario = [], None
for line in subprocess.run([sim, "scenarios"], stdout=subprocess.PIPE, text=True,
                           check=True).stdout.splitlines():
    if line.strip().startswith("laws:"):
        listed += [(scenario, law) for law in line.split(":", 1)[1].split()]
    elif line and not line.startswith(" "):
        scenario = line.split()[0]
matrix = [(s, l) for s, l, _ in wmr_report.MATRIX]
if matrix != listed:
    failures.append(f"report matrix {matrix} != wmr sim all's {listed}")
# 2. Every entry's task file runs the scenario, number for number.
shipped = sorted(f for f in os.listdir(wmr_report.TASKS) if f.endswith(".yaml"))
expected = sorted(f"{s}_{l}.yaml" for s, l in matrix)
if shipped != expected:
    failures.append(f"{wmr_report.TASKS} holds {shipped}; expected exactly {expected}")
for s, l in matrix:
    for profile in ("ideal", "supermario"):
        task = wmr_report.task_file(s, l)
        a = json.loads(subprocess.run([sim, "--task", task, "--json", "--profile", profile],
                                      stdout=subprocess.PIPE, text=True).stdout)
        b = json.loads(subprocess.run([sim, s, "--law", l, "--json", "--profile", profile],
                                      stdout=subprocess.PIPE, text=True).stdout)
        keys = wmr_report.METRICS + ["law", "profile", "period_s"]
        diff = [k for k in keys if a.get(k) != b.get(k)]
        ends = [x["ended_by"] for x in a["steps"]], [x["ended_by"] for x in b["steps"]]
        if ends[0] != ends[1]:
            diff.append(f"steps ended by {ends[0]} vs {ends[1]}")
        if diff:
            failures.append(f"{os.path.basename(task)} ({profile}) differs from `wmr sim {s} "
                            f"--law {l}` in: {', '.join(diff)}")
        else:
            print(f"ok: {os.path.basename(task)} ({profile}) = wmr sim {s} --law {l}")
for f in failures:
    print("FAIL: " + f, file=sys.stderr)
sys.exit(1 if failures else 0)
