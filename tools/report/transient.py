#!/usr/bin/python3
"""The transient of ||e_p|| of runs (wmr report's transient_of_run, the numbers of its claim
"smaller overshoot with DFL than linear"): first minimum, overshoot after it, time from which
||e_p|| stays below 1 cm.  Each FILE is a recording (.db of `wmr-run --record`) or a trace CSV
(`wmr-sim --out`).  ||e_p|| is odometry - reference (as the paper's), or the ground truth with
--truth.  Usage: transient.py [--truth] FILE...   Exit code: 0; 2 a file is no run."""
import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import wmr_report  # noqa: E402
from wmr_report import wmr_plot  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("files", nargs="+", metavar="FILE", help="recording .db or trace .csv")
    ap.add_argument("--truth", action="store_true",
                    help="the ground-truth pose instead of the odometric estimate")
    a = ap.parse_args(argv)
    print("| run | ‖e_p(0)‖ (cm) | first minimum (cm, at s) | overshoot (cm) | peak (cm, at s) "
          "| < 1 cm from (s) |")
    print("|---|---|---|---|---|---|")
    for f in a.files:
        try:
            tr = wmr_report.transient_of_run(wmr_plot.load(f), use_truth=a.truth)
        except wmr_plot.InputError as e:
            sys.stderr.write(f"transient: {e}\n")
            return 2
        if tr is None:
            sys.stderr.write(f"transient: {f}: no tracking period\n")
            return 2
        settle = "never" if tr["settle_s"] is None else f"{tr['settle_s']:.2f}"
        print(f"| {f} | {100 * tr['e0_m']:.2f} | {100 * tr['min_m']:.2f} at {tr['min_t_s']:.2f} "
              f"| {100 * tr['overshoot_m']:.2f} | {100 * tr['peak_m']:.2f} at "
              f"{tr['peak_t_s']:.2f} | {settle} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
