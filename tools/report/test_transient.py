#!/usr/bin/python3
"""Tests of wmr report's transient() (ctest report_transient): first minimum, overshoot after it
and the time from which ||e_p|| stays within 1 cm, on synthetic error series; and
transient_of_run() on a synthetic run (odometry vs ground truth, non-tracking periods skipped).
Usage: test_transient.py"""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import wmr_report  # noqa: E402
from wmr_report import transient, transient_of_run, wmr_plot  # noqa: E402


def series(f, n=200, dt=0.05):
    t = [k * dt for k in range(n)]
    return t, [f(tk) for tk in t]


class Transient(unittest.TestCase):
    def test_decrease_minimum_rebound_settle(self):
        # 0.36 m falling linearly to 0.02 m at t = 2 s, rising to 0.10 m at t = 3 s, then back
        # down to 0 at t = 5.5 s (below 1 cm after t = 5.25 s).
        def f(t):
            if t <= 2:
                return 0.36 - 0.17 * t
            if t <= 3:
                return 0.02 + 0.08 * (t - 2)
            return max(0.0, 0.10 - 0.04 * (t - 3))
        t, e = series(f)
        tr = transient(t, e)
        self.assertAlmostEqual(tr["e0_m"], 0.36)
        self.assertAlmostEqual(tr["min_m"], 0.02)
        self.assertAlmostEqual(tr["min_t_s"], 2.0)
        self.assertAlmostEqual(tr["peak_m"], 0.10)
        self.assertAlmostEqual(tr["peak_t_s"], 3.0)
        self.assertAlmostEqual(tr["overshoot_m"], 0.08)
        self.assertAlmostEqual(tr["settle_s"], 5.3)  # first sample < 1 cm: 0.008 at 5.3 s

    def test_noise_within_tolerance_does_not_end_the_descent(self):
        # A descent to 5 cm, a 1 s plateau with 0.4 mm jitter (odometry quantisation), the rest
        # of the descent to a 0.5 mm floor at t = 4.02 s: the first minimum is the bottom, not the plateau.
        def f(t):
            if t < 1:
                return 0.30 - 0.25 * t
            if t < 2:
                return 0.05 + 0.0004 * math.sin(37 * t)
            return max(0.0005, 0.05 - 0.0245 * (t - 2))
        t, e = series(f)
        tr = transient(t, e)
        self.assertAlmostEqual(tr["min_m"], 0.0005)
        self.assertAlmostEqual(tr["min_t_s"], 4.05)  # the first period at the floor
        self.assertEqual(tr["overshoot_m"], 0.0)
        # A rise above the tolerance does end it.
        tr = transient(t, e, tol=0.0001)
        self.assertLess(tr["min_t_s"], 2.0)
        self.assertGreater(tr["overshoot_m"], 0.0)

    def test_no_rebound(self):
        t, e = series(lambda t: 0.3 * math.exp(-t))
        tr = transient(t, e)
        self.assertEqual(tr["overshoot_m"], 0.0)
        self.assertAlmostEqual(tr["min_t_s"], t[-1])
        self.assertAlmostEqual(tr["settle_s"], math.ceil(math.log(30) / 0.05) * 0.05)

    def test_never_settles_and_empty(self):
        t, e = series(lambda t: 0.05 + 0.01 * math.sin(t))
        self.assertIsNone(transient(t, e)["settle_s"])
        # Within 1 cm, then out again at the end: not settled.
        self.assertIsNone(transient([0, 1, 2, 3], [0.3, 0.005, 0.004, 0.02])["settle_s"])
        self.assertIsNone(transient([], []))

    def test_of_run(self):
        r = wmr_plot.Run()
        r.t = [0.0, 0.05, 0.10, 0.15, 0.20, 0.25]
        r.kind = ["wait", "track", "track", "track", "track", "track"]
        r.xr = [math.nan, 0.0, 0.0, math.nan, 0.0, 0.0]
        r.yr = [math.nan] + [0.0] * 5
        r.xe = [9.0, 0.3, 0.1, 9.0, 0.2, 0.005]  # odometry: 30, 10 cm, (no reference), 20, 0.5
        r.ye = [0.0] * 6
        r.x = [9.0, 0.3, 0.2, 9.0, 0.1, 0.0]  # ground truth: 30, 20, (no reference), 10, 0
        r.y = [0.0] * 6
        tr = transient_of_run(r)
        self.assertAlmostEqual(tr["e0_m"], 0.3)
        self.assertAlmostEqual(tr["min_m"], 0.1)
        self.assertAlmostEqual(tr["min_t_s"], 0.05)  # from the first tracking period
        self.assertAlmostEqual(tr["overshoot_m"], 0.1)
        self.assertAlmostEqual(tr["settle_s"], 0.20)
        tt = transient_of_run(r, use_truth=True)
        self.assertEqual(tt["overshoot_m"], 0.0)
        self.assertAlmostEqual(tt["min_m"], 0.0)
        r.kind = ["posture"] * 6
        self.assertIsNone(transient_of_run(r))

    def test_claim(self):
        lo = {"e0_m": 0.36, "min_m": 0.01, "min_t_s": 2, "overshoot_m": 0.01, "peak_m": 0.02,
              "peak_t_s": 3, "settle_s": 5}
        hi = dict(lo, overshoot_m=0.1, peak_m=0.11, settle_s=None)
        for dfl, lin, ok in ((lo, hi, True), (hi, lo, False)):
            res = [{"scenario": "eight_offset", "law": "dfl", "json": None, "transient": dfl},
                   {"scenario": "eight_offset", "law": "linear", "json": None, "transient": lin}]
            c = [x for x in wmr_report.checks(res) if "smaller overshoot" in x[0]]
            self.assertEqual(len(c), 1)
            self.assertEqual(c[0][2], ok)
            self.assertIn("never", c[0][1])


if __name__ == "__main__":
    unittest.main()
