#!/usr/bin/python3
"""wmr bench degradation: the paper's laws on a misbehaving radio (docs/RELIABILITY.md).

    tools/wmr bench degradation [--seeds N] [--json]

The in-process simulator (wmr-sim), profile supermario (its 4800 bit/s radio and the robot's
non-idealities), for the tracking experiment (the matched eight: linear, nonlinear, dfl) and the
forward parking (smooth_tv, nonsmooth_tv, polar, dfl_posture), on the radio with no loss, 5 % and
20 % i.i.d. frame loss, and bursty loss (Gilbert-Elliott: a burst starts with 5 % a frame and ends
with 30 %: 14 % of frames lost, in bursts of 3.3 frames on average), each on N seeds (default 3).
Per law and case: valid cycles (commands the robot accepted / periods), watchdog stops, runs that
succeeded, and the tracking error (mean e_p) or the settle time, each averaged over the seeds.
Then, per law, how much worse its figure is at 20 % and bursty loss than with none; the law
with the fewest runs that never reach their figure there, then the least growth, degrades most
gracefully.
"""
import argparse
import json
import statistics
import subprocess
import sys

CASES = [
    ("none", []),
    ("iid 5%", ["radio.p_loss=0.05"]),
    ("iid 20%", ["radio.p_loss=0.2"]),
    ("bursty 14%", ["radio.p_good_to_bad=0.05", "radio.p_bad_to_good=0.3"]),
]
EXPERIMENTS = [
    ("eight_matched", ["linear", "nonlinear", "dfl"], "mean_ep_m", "mean e_p (cm)", 100.0),
    ("forward_parking", ["smooth_tv", "nonsmooth_tv", "polar", "dfl_posture"], "settle_s",
     "settle (s)", 1.0),
]


def run(sim, scenario, law, sets, seed):
    cmd = [sim, scenario, "--law", law, "--profile", "supermario", "--seed", str(seed), "--json"]
    for s in sets:
        cmd += ["--set", s]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("bin", help="the build's bin folder")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    if a.seeds < 1:
        sys.exit("--seeds %d: expected at least 1" % a.seeds)
    sim = a.bin + "/wmr-sim"
    rows = []
    for scenario, laws, key, label, scale in EXPERIMENTS:
        for law in laws:
            for case, sets in CASES:
                runs = [run(sim, scenario, law, sets, seed) for seed in range(1, a.seeds + 1)]
                periods = [round(r["duration_s"] / r["period_s"]) for r in runs]
                figures = [r[key] * scale for r in runs if r[key] is not None]
                rows.append({
                    "scenario": scenario, "law": law, "case": case, "figure": label,
                    "valid_cycles": statistics.mean(r["guard"]["accepted"] / p
                                                    for r, p in zip(runs, periods)),
                    "watchdog_stops": statistics.mean(r["guard"]["watchdog_stops"] for r in runs),
                    "frames_lost": statistics.mean(r["frames_lost"] for r in runs),
                    "succeeded": sum(1 for r in runs if r["ok"]), "runs": len(runs),
                    "value": statistics.mean(figures) if figures else None,
                    "unsettled": len(runs) - len(figures),
                })
    if a.json:
        print(json.dumps(rows, indent=1))
        return
    print("| experiment | law | radio | valid cycles | watchdog stops | succeeded | figure |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        v = "never" if r["value"] is None else "%.2f" % r["value"]
        if r["unsettled"] and r["value"] is not None:
            v += " (%d never)" % r["unsettled"]
        print("| %s | %s | %s | %.1f %% | %.1f | %d/%d | %s %s |" % (
            r["scenario"], r["law"], r["case"], 100 * r["valid_cycles"], r["watchdog_stops"],
            r["succeeded"], r["runs"], r["figure"], v))
    print()
    for scenario, laws, _, label, _ in EXPERIMENTS:
        rank = {}
        for law in laws:
            mine = [r for r in rows if r["law"] == law and r["scenario"] == scenario]
            base = next(r["value"] for r in mine if r["case"] == "none")
            worst = [r for r in mine if r["case"] in ("iid 20%", "bursty 14%")]
            never = sum(r["unsettled"] for r in worst)
            values = [r["value"] for r in worst if r["value"] is not None]
            growth = max(values) / base if base and values else float("inf")
            rank[law] = (never, growth)
            print("%s %s: at 20 %% or bursty loss %s; %d of %d runs never reached it" % (
                scenario, law, "the %s is %.2f x the lossless one" % (label, growth)
                if growth != float("inf") else "the %s is never reached" % label, never,
                sum(r["runs"] for r in worst)))
        best = min(rank, key=rank.get)
        print("%s: %s degrades most gracefully (fewest runs that never got there, then the least "
              "growth: %d, %.2f x)" % (scenario, best, rank[best][0], rank[best][1]))

if __name__ == "__main__":
    main()
