#!/usr/bin/python3
"""Tests of wmr plot on recordings (ctest plot_recording): a schema-exact fixture recording built
from `wmr-sim --out` traces (tools/plot/make_fixture_recording.py) reads back as the trace it came
from, gives every figure with real content, and each kind of bad input is refused with a message
naming the file and what was expected.  Usage: WMR_SIM=path/to/wmr-sim test_wmr_plot.py"""
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import wmr_plot  # noqa: E402

PY = "/usr/bin/python3"
PLOT = os.path.join(HERE, "wmr_plot.py")
FIXTURE = os.path.join(HERE, "make_fixture_recording.py")
# Text each figure's SVG must hold (series labels, axis labels with units).
SVG_TEXT = {
    "states": ["ground truth", "odometry", "x (m)", "y (m)", "θ (rad)", "t (s)"],
    "path": ["robot (ground truth)", "odometry", "robot every", "x (m)", "y (m)"],
    "velocities": ["v (sent)", "ω (sent)", "v_max = 0.3 m/s", "ω_max = 0.5 rad/s", "v (m/s)",
                   "ω (rad/s)"],
    "error_norm": ["‖e_p‖ (m)", "ground truth −", "odometry −"],
    "errors": ["e_x (along θ_d)", "e_y (left of θ_d)", "error (m)"],
    "odometry": ["‖p_true − p_odometry‖", "θ_true − θ_odometry", "position (m)"],
}


class PlotRecording(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.d = tempfile.mkdtemp(prefix="wmr-plot-test-")
        sim = os.environ["WMR_SIM"]
        for scenario, law in (("parallel_parking", "dfl_posture"), ("eight_offset", "dfl")):
            subprocess.run([sim, scenario, "--law", law, "--profile", "supermario", "--out",
                            cls.d], check=True, stdout=subprocess.DEVNULL)
            cls.fixture(f"{scenario}_{law}", law)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.d)

    @classmethod
    def fixture(cls, name, law, *extra):
        out = os.path.join(cls.d, f"{name}{'_'.join(('',) + extra).replace('-', '')}.db")
        subprocess.run([PY, FIXTURE, os.path.join(cls.d, f"{name}.csv"), "--law", law, "--out",
                        out, *extra], check=True, stdout=subprocess.DEVNULL)
        return out

    def trace(self, name):
        with open(os.path.join(self.d, f"{name}.csv"), newline="") as f:
            return list(csv.DictReader(f))

    def test_recording_reads_back_as_its_trace(self):
        for name, kind in (("parallel_parking_dfl_posture", "posture"), ("eight_offset_dfl",
                                                                          "track")):
            rows = self.trace(name)
            r = wmr_plot.load(os.path.join(self.d, f"{name}.db"))
            self.assertEqual(len(r.t), len(rows), name)
            self.assertEqual(r.robot, "mario")
            self.assertEqual((r.v_max, r.omega_max), (0.3, 0.5))
            self.assertEqual(set(r.kind), {kind})
            for i in (0, 1, len(rows) // 2, len(rows) - 1):
                row = rows[i]
                self.assertAlmostEqual(r.t[i], float(row["t"]), places=9)
                self.assertEqual(r.step[i], int(row["step"]))
                for got, col in ((r.x, "x"), (r.y, "y"), (r.th, "theta"), (r.xe, "x_est"),
                                 (r.ye, "y_est"), (r.the, "theta_est"), (r.xr, "x_ref"),
                                 (r.yr, "y_ref"), (r.thr, "theta_ref"), (r.v, "v_cmd"),
                                 (r.w, "omega_cmd")):
                    self.assertEqual(got[i], float(row[col]), f"{name} row {i} {col}")
        # The via point and the goal of the two-step parking, from the task table.
        r = wmr_plot.load(os.path.join(self.d, "parallel_parking_dfl_posture.db"))
        self.assertEqual([g[:3] for g in r.goals], [(-1.0, -0.6, 0.0), (0.0, 0.0, 0.0)])
        self.assertEqual(sorted(set(r.step)), [0, 1])

    def test_split_recording_reads_as_one(self):
        for name, law in (("parallel_parking_dfl_posture", "dfl_posture"),
                          ("eight_offset_dfl", "dfl")):
            split = self.fixture(name, law, "--split-rows", "500")
            self.assertTrue(os.path.isfile(split[:-3] + ".2.db"), "expected three parts or more")
            whole = wmr_plot.load(os.path.join(self.d, f"{name}.db"))
            parts = wmr_plot.load(split)
            for attr in ("t", "step", "kind", "x", "xe", "xr", "yr", "v", "w", "goals"):
                self.assertEqual(getattr(parts, attr), getattr(whole, attr), f"{name}: {attr}")
            # Without its first part a recording is a different one: the task is not there.
            os.rename(split, split + ".away")
            try:
                self.refused(split, [split, "No such file"])
            finally:
                os.rename(split + ".away", split)

    def test_errors_are_in_the_reference_frame(self):
        r = wmr_plot.Run()
        r.t, r.x, r.y = [0.0], [1.0], [2.0]
        r.xr, r.yr, r.thr = [1.0], [3.0], [math.pi / 2]  # 1 m ahead along θ_d = 90°
        ex, ey = wmr_plot.errors(r)
        self.assertAlmostEqual(ex[0], 1.0)
        self.assertAlmostEqual(ey[0], 0.0)

    def test_every_figure_with_content(self):
        for name in ("parallel_parking_dfl_posture", "eight_offset_dfl"):
            out = os.path.join(self.d, "fig_" + name)
            p = subprocess.run([PY, PLOT, os.path.join(self.d, f"{name}.db"), "--out", out,
                                "--strobe", "1.5"], stdout=subprocess.PIPE, text=True)
            self.assertEqual(p.returncode, 0)
            self.assertEqual(sorted(os.listdir(out)),
                             sorted(f"{f}.{e}" for f in wmr_plot.FIGURES for e in ("png", "svg")))
            self.assertEqual(len(p.stdout.split()), 12)
            for fig, texts in SVG_TEXT.items():
                self.assertGreater(os.path.getsize(os.path.join(out, fig + ".png")), 15000, fig)
                with open(os.path.join(out, fig + ".svg"), encoding="utf-8") as f:
                    svg = f.read()
                for t in texts:
                    self.assertIn(t, svg, f"{name}: {fig}.svg lacks '{t}'")
            with open(os.path.join(out, "path.svg"), encoding="utf-8") as f:
                svg = f.read()
            self.assertIn("goal / via point" if "parking" in name else "reference", svg)

    def refused(self, path, fragments, *args):
        p = subprocess.run([PY, PLOT, path, "--out", os.path.join(self.d, "bad"), *args],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.assertNotEqual(p.returncode, 0, path)
        for f in fragments:
            self.assertIn(f, p.stderr, f"{path}: {p.stderr}")
        return p.stderr

    def test_bad_inputs(self):
        good = os.path.join(self.d, "parallel_parking_dfl_posture.db")
        text = os.path.join(self.d, "text.db")
        with open(text, "w") as f:
            f.write("robot,seq\nmario,1\n")
        self.refused(text, [text, "not an SQLite 3 file", "wmr-recording/1"])
        nofmt = self.fixture("parallel_parking_dfl_posture", "dfl_posture", "--no-format")
        self.refused(nofmt, [nofmt, "no 'format'", "wmr-recording/1"])
        trunc = os.path.join(self.d, "truncated.db")
        with open(good, "rb") as f, open(trunc, "wb") as g:
            g.write(f.read()[:30000])
        self.refused(trunc, [trunc, "truncated", "30000 bytes"])
        # With a WAL beside it the file may legitimately be shorter than its header says: then
        # SQLite's own check finds the damage.
        walt = os.path.join(self.d, "truncated_wal.db")
        with open(good, "rb") as f, open(walt, "wb") as g:
            g.write(f.read()[:30000])
        open(walt + "-wal", "wb").close()
        self.refused(walt, [walt, "truncated"])
        short = os.path.join(self.d, "short.db")
        with open(short, "wb") as g:
            g.write(b"SQLite format 3\x00\x10\x00")
        self.refused(short, [short, "truncated"])
        self.refused(good, [good, "--robot luigi", "mario"], "--robot", "luigi")
        nogt = self.fixture("parallel_parking_dfl_posture", "dfl_posture", "--drop-table",
                            "ground_truth")
        self.refused(nogt, [nogt, 'no table "mario/ground_truth"', "mario/pose"])
        nocs = self.fixture("eight_offset_dfl", "dfl", "--drop-table", "control_state")
        self.refused(nocs, [nocs, 'no table "mario/control_state"'])
        empty = self.fixture("eight_offset_dfl", "dfl", "--empty-table", "pose")
        self.refused(empty, [empty, '"mario/pose" has no samples'])
        noref = self.fixture("eight_offset_dfl", "dfl", "--empty-table", "reference")
        self.refused(noref, [noref, '"mario/reference" has no samples'])
        self.refused(os.path.join(self.d, "missing.db"), ["missing.db", "No such file"])
        self.refused("/etc/hostname", ["/etc/hostname", "trace"])
        self.refused(self.d, [self.d, "is a folder", ".csv"])
        self.refused(good, ["--strobe", "positive"], "--strobe", "0")

    def test_posture_run_needs_no_reference_samples(self):
        db = self.fixture("parallel_parking_dfl_posture", "dfl_posture", "--empty-table",
                          "reference")
        r = wmr_plot.load(db)
        self.assertEqual(len(r.t), len(self.trace("parallel_parking_dfl_posture")))


if __name__ == "__main__":
    unittest.main(verbosity=2)
