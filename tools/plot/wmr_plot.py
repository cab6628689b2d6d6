#!/usr/bin/python3
"""wmr plot: the paper's figure set of a run, from its recording or its trace CSV.

Input, either
  RUN.db     a telemetry recording (docs/TELEMETRY.md: SQLite, metadata format wmr-recording/1;
             the parts RUN.1.db, RUN.2.db, ... of a split recording are read after it), as
             written by `tools/wmr run TASK --record RUN.db`; or
  TRACE.csv  a trace as written by `tools/wmr sim ... --out DIR` (one row per control period).
Output, in --out DIR, as PNG and SVG:
  states      x, y, theta vs t: ground truth, odometry, reference  (Figs. 5.2, 6.1, 6.5, ...)
  path        Cartesian path, reference, stroboscopic robot outlines every --strobe s
  velocities  v and omega commands vs t with the saturation limits (metadata v_max, omega_max)
  error_norm  ||e_p|| vs t, true and odometric                      (Figs. 5.5-5.7)
  errors      e_x, e_y vs t in the reference frame                  (Figs. 5.9, 5.11)
  odometry    odometry vs ground truth (position and heading error vs t)
From a recording: t = seq * period_s; truth from "<robot>/ground_truth", estimate from
"<robot>/pose", reference from "<robot>/reference" (track steps) or the step's goal
(posture steps, "<robot>/task" goal.x/.y/.theta), v and omega from "<robot>/control_state"
(v_cmd, omega_cmd: after sigma-scaling and the command filter, what was sent).
The errors e_x, e_y are computed here, from the ground truth against the reference, rotated into
the reference frame (e_x along theta_d, e_y to its left): the same definition for every law.
control_state's e1, e2 are each law's own internals (the robot frame of (5.5) for linear and
nonlinear, x and y errors for dfl, rho and gamma for polar, ...) and are not comparable between
laws. ||e_p|| is drawn both from the truth and from the odometry (the paper's figures, and the
run's mean_ep/max_ep metrics, use the odometric estimate).
Run with Debian's interpreter (/usr/bin/python3), which sees python3-matplotlib.
"""
import argparse
import csv
import json
import math
import os
import sqlite3
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    matplotlib.rcParams["svg.fonttype"] = "none"  # text stays text in the SVG (searchable)
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon
except ImportError:  # pragma: no cover
    sys.exit("wmr plot: matplotlib is missing: apt-get install python3-matplotlib "
             "and run with /usr/bin/python3")

REQUIRED = ["t", "step", "x", "y", "theta", "x_est", "y_est", "theta_est", "x_ref", "y_ref",
            "theta_ref", "v_cmd", "omega_cmd"]
ROBOT_L, ROBOT_W = 0.46, 0.32  # SuperMARIO chassis, m (Sec. 4.1)
FORMAT = "wmr-recording/1"
SQLITE_MAGIC = b"SQLite format 3\x00"
FIGURES = ("states", "path", "velocities", "error_norm", "errors", "odometry")
NAN = float("nan")


class InputError(Exception):
    """Bad input: the message names the file and what was expected."""


class Run:
    """One robot's run, one entry per control period."""

    def __init__(self):
        self.source = ""
        self.robot = ""
        self.t = []
        self.step = []
        self.kind = []  # per sample: track | posture | wait
        self.x, self.y, self.th = [], [], []  # ground truth
        self.xe, self.ye, self.the = [], [], []  # odometry
        self.xr, self.yr, self.thr = [], [], []  # reference (NaN where there is none)
        self.v, self.w = [], []  # commands sent
        self.v_max = None
        self.omega_max = None
        self.goals = []  # (x, y, theta, label) of the posture steps
        self.laws = []
        self.warnings = []

    @property
    def tracking(self):
        return any(k == "track" for k in self.kind)


# ---------------------------------------------------------------- trace CSV (wmr sim --out)

def load_csv(path, v_max, omega_max):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise InputError(f"cannot read {path}: {e.strerror}")
    except (UnicodeDecodeError, csv.Error) as e:
        raise InputError(f"{path} is neither a recording (SQLite) nor a wmr trace CSV: {e}")
    if not rows:
        raise InputError(f"{path} has no samples (expected a trace CSV with a header and rows)")
    missing = [c for c in REQUIRED if c not in rows[0]]
    if missing:
        raise InputError(f"{path} is not a wmr trace: missing columns {', '.join(missing)} "
                         f"(expected a recording .db or the CSV of `wmr sim --out`)")
    cols = {}
    for key in rows[0]:
        try:
            cols[key] = [float(r[key]) for r in rows]
        except (TypeError, ValueError):
            cols[key] = [r[key] for r in rows]
    r = Run()
    r.source = path
    r.t = cols["t"]
    r.step = [int(s) for s in cols["step"]]
    tracking = any(abs(v) > 0 for v in cols.get("v_ref", []))
    r.kind = ["track" if tracking else "posture"] * len(r.t)
    r.x, r.y, r.th = cols["x"], cols["y"], cols["theta"]
    r.xe, r.ye, r.the = cols["x_est"], cols["y_est"], cols["theta_est"]
    r.xr, r.yr, r.thr = cols["x_ref"], cols["y_ref"], cols["theta_ref"]
    r.v, r.w = cols["v_cmd"], cols["omega_cmd"]
    r.v_max, r.omega_max = v_max, omega_max
    if not tracking:
        seen = []
        for i in range(len(r.t)):
            g = (r.xr[i], r.yr[i], r.thr[i])
            if g not in [s[:3] for s in seen]:
                seen.append((*g, f"step {r.step[i] + 1}"))
        r.goals = seen
    return r


# ---------------------------------------------------------------- recording (SQLite)

def recording_parts(path):
    """NAME.db, then NAME.1.db, NAME.2.db, ... while they exist."""
    parts = [path]
    stem, ext = os.path.splitext(path)  # as libs/telemetry's part_path: stem.N.ext
    i = 1
    while os.path.isfile(f"{stem}.{i}{ext}"):
        parts.append(f"{stem}.{i}{ext}")
        i += 1
    return parts


def check_sqlite_file(path):
    """The SQLite header, and (without a WAL beside it) a file as long as its header says."""
    try:
        with open(path, "rb") as f:
            head = f.read(100)
        size = os.path.getsize(path)
    except OSError as e:
        raise InputError(f"cannot read {path}: {e.strerror}")
    if not head.startswith(SQLITE_MAGIC):
        raise InputError(f"{path} is not a recording: not an SQLite 3 file (expected the header "
                         f"'SQLite format 3'; a {FORMAT} recording, docs/TELEMETRY.md)")
    if len(head) < 100:
        raise InputError(f"{path} is truncated: {size} bytes, shorter than the 100-byte "
                         f"SQLite header")
    page = int.from_bytes(head[16:18], "big")
    page = 65536 if page == 1 else page
    pages = int.from_bytes(head[28:32], "big")
    valid_count = head[24:28] == head[92:96]  # the in-header size is valid (SQLite file format)
    if (valid_count and pages > 0 and not os.path.exists(path + "-wal")
            and size < page * pages):
        raise InputError(f"{path} is truncated: {size} bytes, but its header says {pages} pages "
                         f"of {page} bytes ({page * pages} bytes)")


def uri(path):
    """Read-only; immutable when no WAL is beside it (a finished recording: then SQLite leaves no
    -wal and -shm files behind), else it reads the WAL of a recorder still running or killed."""
    return f"file:{path}?mode=ro" + ("" if os.path.exists(path + "-wal") else "&immutable=1")


def connect(path):
    try:
        db = sqlite3.connect(uri(path), uri=True)
        check = [r[0] for r in db.execute("PRAGMA quick_check").fetchall()]
    except sqlite3.DatabaseError as e:
        raise InputError(f"{path}: cannot read the recording (truncated or corrupt?): {e}")
    if check != ["ok"]:
        raise InputError(f"{path}: damaged or truncated recording (SQLite quick_check: "
                         f"{'; '.join(check[:3])})")
    return db


def query(db, path, sql, args=()):
    try:
        return db.execute(sql, args).fetchall()
    except sqlite3.DatabaseError as e:
        raise InputError(f"{path}: cannot read the recording (truncated or corrupt?): {e}")


def read_metadata(db, path):
    tables = {r[0] for r in query(db, path, "SELECT name FROM sqlite_master WHERE type='table'")}
    if "metadata" not in tables:
        raise InputError(f"{path} is not a recording: an SQLite file without a 'metadata' table "
                         f"(expected metadata format = {FORMAT}, docs/TELEMETRY.md)")
    meta = dict(query(db, path, "SELECT key, value FROM metadata"))
    if "format" not in meta:
        raise InputError(f"{path} is not a recording: its metadata has no 'format' key "
                         f"(expected format = {FORMAT})")
    if meta["format"] != FORMAT:
        raise InputError(f"{path}: metadata format = '{meta['format']}': expected '{FORMAT}'")
    return meta, tables


def meta_number(meta, key, path):
    try:
        v = float(meta[key])
    except KeyError:
        raise InputError(f"{path}: metadata has no '{key}' (expected a number)")
    except (TypeError, ValueError):
        raise InputError(f"{path}: metadata {key} = '{meta[key]}': expected a number")
    if not math.isfinite(v) or v <= 0:
        raise InputError(f"{path}: metadata {key} = '{meta[key]}': expected a positive number")
    return v


def columns_of(db, path, table):
    return [r[1] for r in query(db, path, f'PRAGMA table_info("{table}")')]


def select(parts, robot, topic, cols, required=True):
    """The rows of "<robot>/<topic>" over every part, in order: [{col: value}]."""
    table = f"{robot}/{topic}"
    out = []
    found = False
    for path, db, tables in parts:
        if table not in tables:
            continue
        found = True
        have = columns_of(db, path, table)
        missing = [c for c in cols if c not in have]
        if missing:
            raise InputError(f'{path}: table "{table}" has no column(s) {", ".join(missing)} '
                             f"(expected the fields of {topic}, docs/TELEMETRY.md)")
        sel = ", ".join(f'"{c}"' for c in cols)
        for row in query(db, path, f'SELECT {sel} FROM "{table}" ORDER BY rowid'):
            out.append(dict(zip(cols, row)))
    first = parts[0][0]
    if not found and required:
        names = sorted(t for _, _, ts in parts for t in ts if "/" in t)
        raise InputError(f'{first}: no table "{table}" (topic {topic} of robot {robot}); '
                         f"the recording has: {', '.join(names) or 'no topic tables'}")
    if found and not out and required:
        raise InputError(f'{first}: table "{table}" has no samples (expected one row per '
                         f"control period)")
    return out


def load_recording(path, robot=None):
    if not os.path.isfile(path):
        raise InputError(f"{path}: no such file (expected a recording .db or a trace .csv)")
    parts = []
    meta = None
    for p in recording_parts(path):
        check_sqlite_file(p)
        db = connect(p)
        m, tables = read_metadata(db, p)
        if meta is None:
            meta = m
        parts.append((p, db, tables))
    period = meta_number(meta, "period_s", path)
    r = Run()
    r.source = path
    r.v_max = meta_number(meta, "v_max", path)
    r.omega_max = meta_number(meta, "omega_max", path)
    try:
        robots = json.loads(meta.get("robots", "[]"))
        if not isinstance(robots, list):
            raise ValueError
    except ValueError:
        raise InputError(f"{path}: metadata robots = '{meta.get('robots')}': expected a JSON "
                         f"list of robot names")
    if robot is None:
        if len(robots) != 1:
            raise InputError(f"{path} records robots {robots}: give --robot NAME")
        robot = robots[0]
    elif robot not in robots:
        raise InputError(f"{path}: --robot {robot}: the recording has robot(s) "
                         f"{', '.join(robots) or 'none'} (metadata 'robots')")
    r.robot = robot
    try:
        r.laws = json.loads(meta.get("laws", "[]"))
    except ValueError:
        r.laws = []

    # The task: the newest task message's id; each step's start period, kind, goal.
    tasks = select(parts, robot, "task", ["task_id", "step", "start_period", "kind", "law",
                                          "label", "goal.x", "goal.y", "goal.theta"])
    active = [t for t in tasks if t["kind"] != "idle"]
    if not active:
        raise InputError(f'{path}: table "{robot}/task" has only idle tasks (expected the '
                         f"steps of a task file)")
    task_id = active[-1]["task_id"]
    steps = {}
    for t in active:
        if t["task_id"] == task_id:
            steps.setdefault(int(t["step"]), t)
    for s, t in steps.items():
        if t["kind"] not in ("track", "posture", "wait"):
            raise InputError(f'{path}: "{robot}/task" step {s} kind = \'{t["kind"]}\': expected '
                             f"track, posture, wait or idle")
    starts = sorted((int(t["start_period"]), s) for s, t in steps.items())
    ends = {}
    status = select(parts, robot, "task_status", ["task_id", "step", "period", "state", "source"],
                    required=False)
    for st in status:
        if st["task_id"] == task_id and st["state"] in ("succeeded", "failed"):
            ends.setdefault(int(st["step"]), int(st["period"]))
    for s, t in steps.items():
        if t["kind"] == "posture":
            r.goals.append((float(t["goal.x"]), float(t["goal.y"]), float(t["goal.theta"]),
                            t["label"] or f"step {s + 1}"))

    truth = {int(q["seq"]): q for q in
             select(parts, robot, "ground_truth", ["seq", "x", "y", "theta"])}
    pose = {int(q["seq"]): q for q in select(parts, robot, "pose", ["seq", "x", "y", "theta"])}
    cs = {int(q["seq"]): q for q in
          select(parts, robot, "control_state", ["seq", "task_id", "v_cmd", "omega_cmd"])}
    need_ref = any(t["kind"] == "track" for t in steps.values())
    ref = {}
    for q in select(parts, robot, "reference", ["seq", "task_id", "step", "x", "y", "theta"],
                    required=need_ref):
        if q["task_id"] == task_id:
            ref[(int(q["step"]), int(q["seq"]))] = q

    def step_at(k):
        cur = None
        for start, s in starts:
            if start <= k:
                cur = s
        return cur

    last_end = max(ends.values()) if ends and len(ends) == len(steps) else None
    pose_keys = sorted(pose)
    pi = 0
    est = None
    cmd = (0.0, 0.0)
    missing_ref = missing_cs = 0
    for k in sorted(truth):
        s = step_at(k)
        if s is None or (last_end is not None and k > last_end):
            continue  # before the first step / after the last one ended
        while pi < len(pose_keys) and pose_keys[pi] <= k:
            est = pose[pose_keys[pi]]
            pi += 1
        if est is None:
            est = pose[pose_keys[0]]
        g = truth[k]
        kind = steps[s]["kind"]
        if kind == "track":
            q = ref.get((s, k))
            if q is None:
                missing_ref += 1
                rr = (NAN, NAN, NAN)
            else:
                rr = (q["x"], q["y"], q["theta"])
        elif kind == "posture":
            t = steps[s]
            rr = (float(t["goal.x"]), float(t["goal.y"]), float(t["goal.theta"]))
        else:
            rr = (NAN, NAN, NAN)
        if k in cs:
            cmd = (cs[k]["v_cmd"], cs[k]["omega_cmd"])
        else:
            missing_cs += 1
        r.t.append(k * period)
        r.step.append(s)
        r.kind.append(kind)
        r.x.append(g["x"]); r.y.append(g["y"]); r.th.append(g["theta"])
        r.xe.append(est["x"]); r.ye.append(est["y"]); r.the.append(est["theta"])
        r.xr.append(rr[0]); r.yr.append(rr[1]); r.thr.append(rr[2])
        r.v.append(cmd[0]); r.w.append(cmd[1])
    if not r.t:
        raise InputError(f'{path}: no "{robot}/ground_truth" sample falls within the task\'s '
                         f"steps (periods {starts[0][0]}..{last_end})")
    if missing_ref:
        r.warnings.append(f"{missing_ref} track periods without a reference sample (gaps)")
    if missing_cs:
        r.warnings.append(f"{missing_cs} periods without control_state (previous command drawn)")
    for _, db, _ in parts:
        db.close()
    return r


def load(path, robot=None, v_max=0.3, omega_max=0.5):
    """A Run from a recording (.db, or any SQLite file) or a trace CSV."""
    if os.path.isdir(path):
        traces = sorted(f for f in os.listdir(path) if f.endswith(".csv"))
        hint = (f"; the trace wmr-run wrote there: {os.path.join(path, traces[0])}" if traces
                else "")
        raise InputError(f"{path} is a folder, not a recording file (expected a {FORMAT} "
                         f".db file or a trace .csv; a folder of CSVs is the older recorder's"
                         f"{hint})")
    try:
        with open(path, "rb") as f:
            head = f.read(16)
    except OSError as e:
        raise InputError(f"cannot read {path}: {e.strerror}")
    if head.startswith(SQLITE_MAGIC) or path.endswith(".db"):
        return load_recording(path, robot)
    if robot is not None:
        raise InputError(f"--robot {robot}: {path} is a trace CSV (one robot); --robot applies "
                         f"to recordings")
    return load_csv(path, v_max, omega_max)


# ---------------------------------------------------------------- figures

def outline(x, y, th):
    c, s = math.cos(th), math.sin(th)
    pts = [(-0.12, -ROBOT_W / 2), (ROBOT_L - 0.12, -ROBOT_W / 2), (ROBOT_L - 0.12, ROBOT_W / 2),
           (-0.12, ROBOT_W / 2)]
    return [(x + c * px - s * py, y + s * px + c * py) for px, py in pts]


def save(fig, out, name, written):
    fig.tight_layout()
    for ext in ("png", "svg"):
        p = os.path.join(out, f"{name}.{ext}")
        fig.savefig(p, dpi=110)
        written.append(p)
    plt.close(fig)


def errors(r, use_truth=True):
    """(e_x, e_y) of (x, y) against the reference, in the reference frame."""
    ex, ey = [], []
    for i in range(len(r.t)):
        px, py = (r.x[i], r.y[i]) if use_truth else (r.xe[i], r.ye[i])
        dx, dy = r.xr[i] - px, r.yr[i] - py
        c, s = math.cos(r.thr[i]), math.sin(r.thr[i])
        ex.append(c * dx + s * dy)
        ey.append(-s * dx + c * dy)
    return ex, ey


def plot(r, out, strobe=2.0, title=None):
    """Writes the figure set of r into out; returns the files written."""
    os.makedirs(out, exist_ok=True)
    title = title or os.path.splitext(os.path.basename(r.source))[0]
    t = r.t
    written = []
    kinds = {k for k in r.kind if k != "wait"}
    ref_label = {frozenset({"track"}): "reference",
                 frozenset({"posture"}): "goal"}.get(frozenset(kinds), "reference / goal")

    fig, axes = plt.subplots(3, 1, figsize=(7, 6.5), sharex=True)
    for ax, (tr, od, rf, lab) in zip(axes, ((r.x, r.xe, r.xr, "x (m)"), (r.y, r.ye, r.yr, "y (m)"),
                                            (r.th, r.the, r.thr, "θ (rad)"))):
        ax.plot(t, tr, "-", label="ground truth")
        ax.plot(t, od, "--", label="odometry")
        ax.plot(t, rf, ":", color="gray", label=ref_label)
        ax.set_ylabel(lab); ax.grid(True)
    axes[0].legend(fontsize=8, loc="best")
    axes[0].set_title(f"{title}: x, y, θ")
    axes[-1].set_xlabel("t (s)")
    save(fig, out, "states", written)

    fig, ax = plt.subplots(figsize=(6, 6))
    if r.tracking:  # the trajectory only: a posture step's "reference" is its goal (the crosses)
        track = [k == "track" for k in r.kind]
        ax.plot([x if tr else NAN for x, tr in zip(r.xr, track)],
                [y if tr else NAN for y, tr in zip(r.yr, track)], ":", color="gray",
                label="reference")
    for k, (gx, gy, _gth, _lab) in enumerate(r.goals):
        ax.plot([gx], [gy], "kx", ms=9, label="goal / via point" if k == 0 else None)
    ax.plot(r.x, r.y, "-", color="C0", label="robot (ground truth)")
    ax.plot(r.xe, r.ye, "--", color="C2", lw=0.8, label="odometry")
    next_t = t[0]
    first = True
    for i, ti in enumerate(t):
        if ti + 1e-9 >= next_t:
            ax.add_patch(Polygon(outline(r.x[i], r.y[i], r.th[i]), closed=True, fill=False,
                                 lw=0.7, color="C1",
                                 label=f"robot every {strobe:g} s" if first else None))
            first = False
            next_t += strobe
    ax.set_aspect("equal", adjustable="datalim"); ax.grid(True); ax.legend(fontsize=8)
    ax.set_xlabel("x (m)"); ax.set_ylabel("y (m)")
    ax.set_title(f"{title}: Cartesian motion (outline every {strobe:g} s)", fontsize=10)
    save(fig, out, "path", written)

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    a1.plot(t, r.v, label="v (sent)"); a1.set_ylabel("v (m/s)")
    a2.plot(t, r.w, label="ω (sent)", color="C2"); a2.set_ylabel("ω (rad/s)")
    for axx, lim, name, unit in ((a1, r.v_max, "v_max", "m/s"), (a2, r.omega_max, "ω_max",
                                                                  "rad/s")):
        if lim is not None:
            axx.axhline(lim, color="r", ls=":", lw=0.8, label=f"±{name} = {lim:g} {unit}")
            axx.axhline(-lim, color="r", ls=":", lw=0.8)
        axx.grid(True); axx.legend(fontsize=8, loc="upper right")
    a2.set_xlabel("t (s)"); a1.set_title(f"{title}: driving and steering velocity")
    save(fig, out, "velocities", written)

    ex, ey = errors(r, True)
    exo, eyo = errors(r, False)
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(t, [math.hypot(u, w) for u, w in zip(ex, ey)], label="ground truth − " + ref_label)
    ax.plot(t, [math.hypot(u, w) for u, w in zip(exo, eyo)], "--",
            label="odometry − " + ref_label)
    ax.set_xlabel("t (s)"); ax.set_ylabel("‖e_p‖ (m)"); ax.grid(True); ax.legend(fontsize=8)
    ax.set_title(f"{title}: norm of the Cartesian error")
    save(fig, out, "error_norm", written)

    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(t, ex, label="e_x (along θ_d)"); ax.plot(t, ey, "-.", label="e_y (left of θ_d)")
    ax.set_xlabel("t (s)"); ax.set_ylabel("error (m)"); ax.grid(True); ax.legend(fontsize=8)
    ax.set_title(f"{title}: Cartesian errors ({ref_label} − ground truth, {ref_label} frame)",
                 fontsize=10)
    save(fig, out, "errors", written)

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 4.5), sharex=True)
    a1.plot(t, [math.hypot(x - xe, y - ye) for x, y, xe, ye in zip(r.x, r.y, r.xe, r.ye)],
            label="‖p_true − p_odometry‖")
    a1.set_ylabel("position (m)"); a1.grid(True); a1.legend(fontsize=8)
    a2.plot(t, [math.remainder(a - b, 2 * math.pi) for a, b in zip(r.th, r.the)], color="C3",
            label="θ_true − θ_odometry")
    a2.set_ylabel("heading (rad)"); a2.set_xlabel("t (s)"); a2.grid(True); a2.legend(fontsize=8)
    a1.set_title(f"{title}: odometry vs ground truth")
    save(fig, out, "odometry", written)
    return written


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("input", help="a recording RUN.db (wmr run --record) or a trace CSV "
                                  "(wmr sim --out)")
    ap.add_argument("--out", required=True, help="folder for the figures")
    ap.add_argument("--strobe", type=float, default=2.0,
                    help="seconds between robot outlines (the paper uses 1-10 s)")
    ap.add_argument("--robot", default=None,
                    help="robot of a recording (default: its only robot)")
    ap.add_argument("--v-max", type=float, default=0.3,
                    help="v bound drawn for a trace CSV, m/s (a recording has its own)")
    ap.add_argument("--omega-max", type=float, default=0.5,
                    help="omega bound drawn for a trace CSV, rad/s (a recording has its own)")
    ap.add_argument("--title", default=None)
    a = ap.parse_args(argv)
    if not (a.strobe > 0) or not math.isfinite(a.strobe):
        sys.exit(f"wmr plot: --strobe {a.strobe}: expected a positive number of seconds")
    try:
        r = load(a.input, a.robot, a.v_max, a.omega_max)
    except InputError as e:
        sys.exit(f"wmr plot: {e}")
    for w in r.warnings:
        print(f"wmr plot: warning: {a.input}: {w}", file=sys.stderr)
    for p in plot(r, a.out, a.strobe, a.title):
        print(p)


if __name__ == "__main__":
    main()
