#!/usr/bin/python3
"""wmr report: every law on every paper experiment, distributed and lockstep, measured and plotted.

For each entry of the matrix of `wmr sim all` (scenario x law, the paper's gains; the task files
deploy/tasks/paper/SCENARIO_LAW.yaml run exactly those experiments) it runs
    wmr-run TASK --json --record OUT/runs/NAME.db --profile P --quiet [--backend B]
on the six DDS processes (lockstep: a free domain in 150..199, loopback), keeps the JSON
(OUT/runs/NAME.json) and the recording, draws the paper's figures of the recording
(OUT/figures/NAME/*.png|svg, tools/plot/wmr_plot.py) and writes OUT/report.md and a
self-contained OUT/report.html: the measured Table 7.1 (settle time, motion inversions, path
length, saturation seconds of v and omega, mean and max tracking error), the paper's claims
beside ours, checks of the paper's orderings on the measured numbers, and the figures. Each run is
also run in process (wmr-sim --task, same profile): lockstep must give the same numbers, and the
report says whether it did.
Every number in the report is read from a run's JSON or its recording; nothing is typed in
except the paper's own words and numbers, which are quoted as such.
Progress goes to stderr: [3/11] forward_parking polar ...
Exit code: 0 every run produced its JSON, recording and figures; 1 a run broke (the report says
which and why); 2 bad input.
"""
import argparse
import base64
import datetime
import html
import json
import math
import os
import sqlite3
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools", "plot"))
import wmr_plot  # noqa: E402

TASKS = os.path.join(ROOT, "deploy", "tasks", "paper")

# The `wmr sim all` matrix (libs/core/src/sim/scenario.cpp; `wmr sim scenarios` lists it): scenario,
# law, strobe interval of the path figure (s, the paper's where it gives one). The task file
# deploy/tasks/paper/SCENARIO_LAW.yaml runs that experiment on the distributed system: same start,
# steps, gains and duration (tools/report/check_paper_tasks.py checks it against wmr sim).
MATRIX = [
    ("eight_matched", "linear", 10.0),
    ("eight_matched", "nonlinear", 10.0),
    ("eight_matched", "dfl", 10.0),
    ("eight_offset", "linear", 10.0),
    ("eight_offset", "dfl", 10.0),
    ("forward_parking", "smooth_tv", 10.0),
    ("forward_parking", "nonsmooth_tv", 5.0),
    ("forward_parking", "polar", 1.0),
    ("forward_parking", "dfl_posture", 1.5),
    ("parallel_parking", "polar", 1.0),
    ("parallel_parking", "dfl_posture", 1.5),
]
METRICS = ["ok", "duration_s", "mean_ep_m", "max_ep_m", "settle_s", "inversions", "path_m",
           "sat_v_s", "sat_w_s", "final", "final_true", "final_error", "odometry_error_m",
           "frames_lost", "guard"]
QUICK = [("forward_parking", "polar"), ("eight_matched", "dfl")]

# The paper's claims, quoted (Sec. 5.5, Sec. 6, Table 7.1 rows "Achieved performance" and
# "Sensitivity to nonidealities").
PAPER = {
    ("eight_matched", "linear"): "average error 1 cm (Sec. 5.5, Fig. 5.5)",
    ("eight_matched", "nonlinear"): "average error 0.5 cm (Sec. 5.5, Fig. 5.6)",
    ("eight_matched", "dfl"): "average error 0.38 cm (Sec. 5.5, Fig. 5.7)",
    ("eight_offset", "linear"): "asymptotic tracking; figures only (Figs. 5.8, 5.9)",
    ("eight_offset", "dfl"): "asymptotic tracking; figures only (Figs. 5.10, 5.11)",
    ("forward_parking", "smooth_tv"):
        "Table 7.1: \"very slow erratic\", \"many backups\"; Sec. 6.1: convergence "
        "\"becomes extremely slow\" near the goal",
    ("forward_parking", "nonsmooth_tv"):
        "Table 7.1: \"slow erratic\", \"backups and sampled feedback\"",
    ("forward_parking", "polar"):
        "Table 7.1: \"fast natural\", \"good\"; Sec. 6.3: \"Both velocity commands are "
        "saturated for 2 to 3 seconds\"",
    ("forward_parking", "dfl_posture"):
        "Table 7.1: \"fast natural\", \"good integral action\"",
    ("parallel_parking", "polar"): "Sec. 6.3: \"there is no backup maneuver in this case\"",
    ("parallel_parking", "dfl_posture"):
        "Sec. 6.4/7: via point q_v, \"parallel parking with backward/forward motion\"",
}
PAPER_MEAN_CM = {("eight_matched", "linear"): 1.0, ("eight_matched", "nonlinear"): 0.5,
                 ("eight_matched", "dfl"): 0.38}


def die(msg):
    sys.stderr.write(f"wmr report: {msg}\n")
    sys.exit(2)


def task_file(scenario, law):
    return os.path.join(TASKS, f"{scenario}_{law}.yaml")


def progress(i, n, text, end="\n"):
    width = 20
    done = int(width * i / n)
    bar = "#" * done + "-" * (width - done)
    sys.stderr.write(f"[{i}/{n}] [{bar}] {text}{end}")
    sys.stderr.flush()


def tail(path, n=15):
    try:
        with open(path, errors="replace") as f:
            return "".join(f.readlines()[-n:])
    except OSError:
        return ""


def recording_stats(rec):
    """(samples, seq_gaps, format) from the recording's own bookkeeping (every part)."""
    samples = gaps = 0
    fmt = "?"
    for part in wmr_plot.recording_parts(rec):
        db = sqlite3.connect(wmr_plot.uri(part), uri=True)
        try:
            s, g = db.execute("SELECT sum(samples), sum(seq_gaps) FROM topics").fetchone()
            fmt = db.execute("SELECT value FROM metadata WHERE key='format'").fetchone()[0]
        finally:
            db.close()
        samples += int(s or 0)
        gaps += int(g or 0)
    return samples, gaps, fmt


# The transient of an off-trajectory start (Sec. 5.5: the linear and the DFL transients are "quite
# similar, although a smaller overshoot is experienced with dynamic feedback linearisation").
TRANSIENT_TOL_M = 0.001  # a rise of e_p above its running minimum by more than this ends the descent
TRANSIENT_BAND_M = 0.01  # the settle band of ||e_p||: 1 cm


def transient(t, ep, tol=TRANSIENT_TOL_M, band=TRANSIENT_BAND_M):
    """The transient of the error norm ep[k] at times t[k] (one entry per control period):
      first minimum: the smallest ep over the descent from the start, the descent ending at the
        first period where ep rises more than tol above its running minimum (a rise within tol,
        e.g. odometry quantisation or a plateau, does not end it); if ep never rises so, the
        first minimum is the overall minimum and there is no rebound;
      overshoot: the largest ep after the first minimum minus the first minimum (m, >= 0; 0 if
        it never rises again);
      settle: the first t after which ep < band at every later period (None if the last period
        is not within band).
    Returns a dict: e0_m, min_m, min_t_s, overshoot_m, peak_m, peak_t_s, settle_s (times as
    given in t); None if there are no samples."""
    if not ep:
        return None
    kmin = 0
    for k in range(1, len(ep)):
        if ep[k] < ep[kmin]:
            kmin = k
        elif ep[k] > ep[kmin] + tol:
            break
    kpeak = max(range(kmin, len(ep)), key=lambda k: ep[k])
    settle = None
    for k in range(len(ep) - 1, -1, -1):
        if not ep[k] < band:
            break
        settle = t[k]
    return {"e0_m": ep[0], "min_m": ep[kmin], "min_t_s": t[kmin],
            "overshoot_m": ep[kpeak] - ep[kmin], "peak_m": ep[kpeak], "peak_t_s": t[kpeak],
            "settle_s": settle}


def transient_of_run(run, use_truth=False):
    """transient() of ||e_p|| = |(x, y) - (x_ref, y_ref)| over the run's tracking periods, times
    from the first of them: odometric (x_est, y_est), as the paper's and the report's errors,
    or the ground truth with use_truth. None if the run tracks nothing."""
    t, ep = [], []
    for k in range(len(run.t)):
        if run.kind[k] != "track" or run.xr[k] != run.xr[k] or run.yr[k] != run.yr[k]:
            continue  # not tracking, or no reference sample (NaN)
        x, y = (run.x[k], run.y[k]) if use_truth else (run.xe[k], run.ye[k])
        t.append(run.t[k])
        ep.append(math.hypot(x - run.xr[k], y - run.yr[k]))
    if not t:
        return None
    return transient([tk - t[0] for tk in t], ep)


def transient_text(tr):
    settle = "never" if tr["settle_s"] is None else f"{tr['settle_s']:.2f} s"
    return (f"from {100 * tr['e0_m']:.2f} cm to a first minimum of {100 * tr['min_m']:.2f} cm "
            f"at {tr['min_t_s']:.2f} s, overshoot {100 * tr['overshoot_m']:.2f} cm (peak "
            f"{100 * tr['peak_m']:.2f} cm at {tr['peak_t_s']:.2f} s), < 1 cm from {settle}")


def remove_recording(rec):
    """REC and its parts (REC.1.db, ...), WAL and shared-memory files, and kept attempts."""
    stem = rec[:-3]
    folder = os.path.dirname(rec)
    for f in os.listdir(folder):
        if f.startswith(os.path.basename(stem) + ".attempt"):
            os.remove(os.path.join(folder, f))
    for part in wmr_plot.recording_parts(rec) if os.path.exists(rec) else []:
        for f in (part, part + "-wal", part + "-shm"):
            if os.path.exists(f):
                os.remove(f)


def keep_attempt(rec, log, attempt):
    """Moves a broken attempt's recording (every part, its WAL) and log to NAME.attemptN.*."""
    kept = []
    stem = rec[:-3]
    if os.path.exists(rec):
        for k, part in enumerate(wmr_plot.recording_parts(rec)):
            dest = f"{stem}.attempt{attempt}" + (f".{k}" if k else "") + ".db"
            for suffix in ("", "-wal", "-shm"):
                if os.path.exists(part + suffix):
                    os.replace(part + suffix, dest + suffix)
            kept.append(dest)
    dest = f"{stem}.attempt{attempt}.log"
    os.replace(log, dest)
    kept.append(dest)
    return kept


def run_one(entry, i, n, a, out):
    scenario, law, strobe = entry
    name = f"{scenario}_{law}"
    task = task_file(scenario, law)
    runs = os.path.join(out, "runs")
    rec = os.path.join(runs, f"{name}.db")
    log = os.path.join(runs, f"{name}.log")
    res = {"scenario": scenario, "law": law, "name": name, "task": task, "rec": rec,
           "json": None, "figures": [], "problems": [], "notes": []}
    cmd = [a.wmr_run, task, "--json", "--record", rec, "--profile",
           a.profile, "--quiet"]
    if a.backend:
        cmd += ["--backend", a.backend]
    res["cmd"] = " ".join(["wmr-run", os.path.relpath(task, ROOT)] + cmd[2:])
    remove_recording(rec)  # an earlier report's, in this folder: this run records afresh
    progress(i - 1, n, f"{scenario} {law} ...")
    t0 = time.monotonic()
    for attempt in range(1 + a.retries):
        with open(log, "w") as lf:
            p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=lf, text=True)
        if p.returncode in (0, 1) or attempt == a.retries:
            break
        # The run broke (a component died, the recording lacks a sample, ...): say so, keep its
        # recording and log beside (wmr-run never overwrites a recording), run again.
        kept = keep_attempt(rec, log, attempt + 1)
        res["notes"].append(f"attempt {attempt + 1} broke (wmr-run exit {p.returncode}): "
                            f"{tail(kept[-1], 3).strip()}; kept as "
                            f"{', '.join(os.path.basename(k) for k in kept)}; run again")
        progress(i - 1, n, f"{scenario} {law}: attempt {attempt + 1} broke "
                           f"(exit {p.returncode}), again ...")
    res["wall_s"] = time.monotonic() - t0
    res["rc"] = p.returncode
    if p.returncode not in (0, 1):
        res["problems"].append(f"wmr-run exited with {p.returncode}: {tail(log, 8).strip()}")
    else:
        try:
            res["json"] = json.loads(p.stdout)
            with open(os.path.join(runs, f"{name}.json"), "w") as f:
                f.write(p.stdout)
        except ValueError as e:
            res["problems"].append(f"wmr-run printed no JSON ({e}); log: {log}")
    if res["json"] is not None:
        figs = os.path.join(out, "figures", name)
        try:
            run = wmr_plot.load_recording(rec)
            res["warnings"] = run.warnings
            res["figures"] = wmr_plot.plot(run, figs, strobe, f"{scenario} / {law}")
            if run.tracking:
                res["transient"] = transient_of_run(run)
            res["samples"], res["gaps"], res["format"] = recording_stats(rec)
        except (wmr_plot.InputError, OSError, ValueError, sqlite3.DatabaseError) as e:
            res["problems"].append(f"figures: {e}")
    if res["json"] is not None:
        sim = subprocess.run([a.wmr_sim, "--task", task, "--json", "--profile", a.profile],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            sj = json.loads(sim.stdout)
            res["differs_from_sim"] = [k for k in METRICS if sj.get(k) != res["json"].get(k)]
        except ValueError:
            res["problems"].append(f"wmr-sim --task printed no JSON: {sim.stderr.strip()}")
    status = "ok" if not res["problems"] else "BROKEN"
    j = res["json"] or {}
    if j and not j.get("ok", False):
        status += " (a step failed)"
    progress(i, n, f"{scenario} {law}: {status}, {res['wall_s']:.1f} s wall")
    return res


# ---------------------------------------------------------------- formatting

def num(v, f="{:.2f}", none="–"):
    return none if v is None else f.format(v)


def cm(v):
    return num(None if v is None else 100 * v, "{:.2f} cm")


def settle(r):
    j = r["json"]
    if j["settle_s"] is not None:
        return f"{j['settle_s']:.2f}"
    if j["mean_ep_m"] is not None:
        return "–"  # tracking: no settling
    return f"never within {j['duration_s']:.0f} s"


def final_error(j):
    e = j["final_error"]
    return f"x {100 * e['x']:+.2f} cm, y {100 * e['y']:+.2f} cm, θ {e['theta']:+.3f}"


def same_as_sim(r):
    d = r.get("differs_from_sim")
    if d is None:
        return "–"
    return "✔ every number" if not d else "✘ " + ", ".join(d)


def guard(j):
    """The robot's command guard: refusals by kind and watchdog stops (no refusal is silent)."""
    g = j.get("guard")
    if g is None:
        return "unknown"
    kinds = ", ".join(f"{k.replace('_', ' ')} {g[k]}" for k in
                      ("stale", "out_of_sequence", "out_of_range", "non_finite") if g[k])
    return f"{g['refused']}" + (f" ({kinds})" if kinds else "") + f" / {g['watchdog_stops']}"


def table_rows(results):
    head = ["experiment", "law", "settle (s)", "inversions", "path (m)", "v sat (s)",
            "ω sat (s)", "mean ‖e_p‖", "max ‖e_p‖", "final error (odometry)",
            "refused / watchdog stops", "run", "= wmr sim", "paper"]
    rows = []
    for r in results:
        j = r["json"]
        paper = PAPER.get((r["scenario"], r["law"]), "")
        if j is None:
            rows.append([r["scenario"], r["law"]] + ["–"] * 9
                        + ["BROKEN: see below", "–", paper])
            continue
        ok = "ok" if j["ok"] else "step failed: " + "; ".join(
            s["ended_by"] for s in j["steps"] if not s["ok"])
        rows.append([r["scenario"], r["law"], settle(r), str(j["inversions"]),
                     f"{j['path_m']:.2f}", f"{j['sat_v_s']:.2f}", f"{j['sat_w_s']:.2f}",
                     cm(j["mean_ep_m"]), cm(j["max_ep_m"]), final_error(j), guard(j), ok,
                     same_as_sim(r), paper])
    return head, rows


def by(results, scenario, law):
    for r in results:
        if r["scenario"] == scenario and r["law"] == law and r["json"] is not None:
            return r["json"]
    return None


def transient_by(results, scenario, law):
    for r in results:
        if r["scenario"] == scenario and r["law"] == law and r.get("transient"):
            return r["transient"]
    return None


def checks(results):
    """The paper's orderings and statements, checked on the measured numbers: (claim, ours, ok)."""
    out = []
    tl, td = (transient_by(results, "eight_offset", x) for x in ("linear", "dfl"))
    if tl and td:
        # From each run's recording: odometric ||e_p|| over the track step (transient_of_run).
        out.append(("eight_offset: smaller overshoot with DFL than linear (Sec. 5.5: \"quite "
                    "similar, although a smaller overshoot is experienced with dynamic feedback "
                    "linearisation\"; overshoot = max ‖e_p‖ after its first minimum − that "
                    "minimum)",
                    f"dfl {transient_text(td)}; linear {transient_text(tl)}",
                    td["overshoot_m"] < tl["overshoot_m"]))
    lin, non, dfl = (by(results, "eight_matched", x) for x in ("linear", "nonlinear", "dfl"))
    if lin and non and dfl:
        m = [x["mean_ep_m"] * 100 for x in (lin, non, dfl)]
        out.append(("tracking, matched eight: mean error dfl < nonlinear < linear "
                    "(paper 0.38 < 0.5 < 1 cm)",
                    f"dfl {m[2]:.3f} cm, nonlinear {m[1]:.3f} cm, linear {m[0]:.3f} cm",
                    m[2] < m[1] < m[0]))
        out.append(("tracking, matched eight: dfl < nonlinear <= linear (the weaker form)",
                    f"{m[2]:.3f} < {m[1]:.3f} <= {m[0]:.3f}", m[2] < m[1] <= m[0]))
    for key, cm_paper in PAPER_MEAN_CM.items():
        j = by(results, *key)
        if j:
            ours = j["mean_ep_m"] * 100
            out.append((f"{key[0]} {key[1]}: mean error of the order of the paper's "
                        f"{cm_paper} cm (within a factor 3)",
                        f"{ours:.3f} cm (ratio {ours / cm_paper:.2f})",
                        cm_paper / 3 <= ours <= 3 * cm_paper))
    fw = {law: by(results, "forward_parking", law)
          for law in ("smooth_tv", "nonsmooth_tv", "polar", "dfl_posture")}
    if all(fw.values()):
        inf = float("inf")
        s = {k: (v["settle_s"] if v["settle_s"] is not None else inf) for k, v in fw.items()}
        fmt = lambda x: "never" if x == inf else f"{x:.2f} s"  # noqa: E731
        out.append(("forward parking speed: polar, dfl_posture (fast) < nonsmooth_tv (slow) "
                    "< smooth_tv (very slow)",
                    ", ".join(f"{k} {fmt(v)}" for k, v in s.items()),
                    max(s["polar"], s["dfl_posture"]) < s["nonsmooth_tv"] < s["smooth_tv"]))
        inv = {k: v["inversions"] for k, v in fw.items()}
        out.append(("forward parking: time-varying laws make many backups, polar and "
                    "dfl_posture at most one",
                    ", ".join(f"{k} {v}" for k, v in inv.items()),
                    min(inv["smooth_tv"], inv["nonsmooth_tv"]) > 3
                    and max(inv["polar"], inv["dfl_posture"]) <= 1))
    p = fw.get("polar") if fw else None
    if p:
        out.append(("forward parking, polar: \"Both velocity commands are saturated for 2 to 3 "
                    "seconds\"", f"v {p['sat_v_s']:.2f} s, ω {p['sat_w_s']:.2f} s",
                    2.0 <= p["sat_v_s"] <= 3.0 and 2.0 <= p["sat_w_s"] <= 3.0))
    pp = by(results, "parallel_parking", "polar")
    if pp:
        out.append(("parallel parking, polar: no backup maneuver",
                    f"{pp['inversions']} inversion(s)",
                    pp["inversions"] == 0))
    pd = by(results, "parallel_parking", "dfl_posture")
    if pd:
        out.append(("parallel parking, dfl_posture via q_v: one backup (backward, then forward)",
                    f"{pd['inversions']} inversion(s)", pd["inversions"] == 1))
    return out


def common_notes(results):
    """Notes every run has (said once)."""
    if len(results) < 2:
        return []
    return [n_ for n_ in results[0]["notes"] if all(n_ in r["notes"] for r in results[1:])]


def header_info(a, results, wall):
    rev = subprocess.run(["git", "-C", ROOT, "describe", "--always", "--dirty"],
                         stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True).stdout
    profiles = sorted({r["json"]["profile"] for r in results if r["json"]})
    return [
        ("generated", datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")),
        ("git revision", rev.strip() or "?"),
        ("profile", ", ".join(profiles) or a.profile),
        ("backend", a.backend or "wmr-run's default (fastdds)"),
        ("mode", "lockstep, distributed (six processes per run, loopback)"),
        ("runs", f"{len(results)}" + (" (--quick subset)" if a.quick else " (the wmr sim all "
                                                                         "matrix)")),
        ("wall time", f"{wall:.1f} s"),
    ] + ([("note", "the ideal profile is exact kinematics, not the paper's robot: compare its "
                   "numbers with the paper's on the supermario profile")]
         if "ideal" in profiles else [])


FIG_TITLES = {"states": "x, y, θ vs t", "path": "Cartesian motion, stroboscopic",
              "velocities": "v, ω with saturation limits", "error_norm": "‖e_p‖ vs t",
              "errors": "e_x, e_y vs t", "odometry": "odometry vs ground truth"}


def write_md(path, a, results, wall):
    head, rows = table_rows(results)
    L = ["# wmr report: the paper's experiments on the distributed system", ""]
    L += [f"- **{k}**: {v}" for k, v in header_info(a, results, wall)]
    L += ["", "Regenerate: `tools/wmr report --out DIR" + (" --quick" if a.quick else "")
          + f" --profile {a.profile}" + (f" --backend {a.backend}" if a.backend else "") + "`.",
          "Every number below is read from the run's `wmr-run --json` output "
          "(`runs/NAME.json`); the figures are drawn from its recording (`runs/NAME.db`). "
          "Errors are from the odometric estimate, as the paper's; the final error is the "
          "odometric pose at the end.", "",
          "## Table 7.1, measured", "",
          "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    L += ["| " + " | ".join(c.replace("|", "\\|") for c in row) + " |" for row in rows]
    cs = checks(results)
    if cs:
        L += ["", "## The paper's claims checked on the measured numbers", "",
              "| claim | measured | holds |", "|---|---|---|"]
        L += [f"| {c} | {m} | {'✔' if ok else '✘'} |" for c, m, ok in cs]
    L += ["", "## Runs", ""]
    common = common_notes(results)
    L += [f"Every run: {n_}" for n_ in common] + ([""] if common else [])
    for r in results:
        extra = ""
        if "samples" in r:
            extra = f"; recording {r['samples']} samples, {r['gaps']} seq gaps ({r['format']})"
        L.append(f"- `{r['name']}`: `{r['cmd']}`, rc {r['rc']}, {r['wall_s']:.1f} s wall{extra}")
        for n_ in [x for x in r["notes"] if x not in common] + r.get("warnings", []):
            L.append(f"  - note: {n_}")
        for p in r["problems"]:
            L.append(f"  - **problem**: {p}")
    L += ["", "## Figures", ""]
    for r in results:
        if not r["figures"]:
            continue
        L += [f"### {r['scenario']} / {r['law']}", ""]
        for name in wmr_plot.FIGURES:
            rel = f"figures/{r['name']}/{name}"
            L.append(f"[![{FIG_TITLES[name]}]({rel}.png)]({rel}.svg)")
        L.append("")
    with open(path, "w") as f:
        f.write("\n".join(L) + "\n")


def write_html(path, a, results, wall, out):
    e = html.escape
    head, rows = table_rows(results)
    H = ["<!DOCTYPE html><html><head><meta charset='utf-8'>",
         "<title>wmr report</title><style>",
         "body{font-family:sans-serif;max-width:1300px;margin:auto;padding:1em}",
         "table{border-collapse:collapse;font-size:90%}",
         "td,th{border:1px solid #ccc;padding:3px 6px}",
         "th{background:#eee}.ok{color:green}.bad{color:#b00}",
         ".figs img{width:32%;margin:2px;border:1px solid #ddd}</style></head><body>",
         "<h1>wmr report: the paper's experiments on the distributed system</h1><ul>"]
    H += [f"<li><b>{e(k)}</b>: {e(v)}</li>" for k, v in header_info(a, results, wall)]
    H += ["</ul><p>Every number is read from the run's <code>wmr-run --json</code> output "
          "(<code>runs/NAME.json</code>); figures are drawn from its recording. Errors are from "
          "the odometric estimate, as the paper's.</p><h2>Table 7.1, measured</h2><table><tr>"]
    H += [f"<th>{e(h)}</th>" for h in head] + ["</tr>"]
    for row in rows:
        H.append("<tr>" + "".join(f"<td>{e(c)}</td>" for c in row) + "</tr>")
    H.append("</table>")
    cs = checks(results)
    if cs:
        H.append("<h2>The paper's claims checked on the measured numbers</h2><table>"
                 "<tr><th>claim</th><th>measured</th><th>holds</th></tr>")
        for c, m, ok in cs:
            H.append(f"<tr><td>{e(c)}</td><td>{e(m)}</td><td class='{'ok' if ok else 'bad'}'>"
                     f"{'✔' if ok else '✘'}</td></tr>")
        H.append("</table>")
    H.append("<h2>Runs</h2>")
    common = common_notes(results)
    H += [f"<p>Every run: {e(n_)}</p>" for n_ in common]
    H.append("<ul>")
    for r in results:
        extra = ""
        if "samples" in r:
            extra = f"; recording {r['samples']} samples, {r['gaps']} seq gaps ({r['format']})"
        H.append(f"<li><code>{e(r['cmd'])}</code>: rc {r['rc']}, {r['wall_s']:.1f} s wall"
                 f"{e(extra)}<ul>")
        H += [f"<li>note: {e(n_)}</li>" for n_ in
              [x for x in r["notes"] if x not in common] + r.get("warnings", [])]
        H += [f"<li class='bad'>problem: {e(p)}</li>" for p in r["problems"]]
        H.append("</ul></li>")
    H.append("</ul><h2>Figures</h2><p>Click a figure for its SVG.</p>")
    for r in results:
        if not r["figures"]:
            continue
        H.append(f"<h3>{e(r['scenario'])} / {e(r['law'])}</h3><div class='figs'>")
        for name in wmr_plot.FIGURES:
            png = os.path.join(out, "figures", r["name"], name + ".png")
            with open(png, "rb") as f:
                data = base64.b64encode(f.read()).decode()
            H.append(f"<a href='figures/{e(r['name'])}/{name}.svg'><img alt='{e(FIG_TITLES[name])}'"
                     f" title='{e(FIG_TITLES[name])}' src='data:image/png;base64,{data}'></a>")
        H.append("</div>")
    H.append("</body></html>")
    with open(path, "w") as f:
        f.write("\n".join(H) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--out", required=True, help="folder of the report (created)")
    ap.add_argument("--profile", default=None,
                    help="robot profile: supermario (default) | ideal (default with --quick)")
    ap.add_argument("--backend", default=None, choices=["fastdds", "cyclonedds"],
                    help="DDS backend of every process (default: wmr-run's)")
    ap.add_argument("--quick", action="store_true",
                    help=f"a subset ({', '.join(s + ' ' + l for s, l in QUICK)}), ideal profile")
    ap.add_argument("--only", action="append", default=[], metavar="SCENARIO[:LAW]",
                    help="run only these matrix entries (repeatable)")
    ap.add_argument("--retries", type=int, default=1,
                    help="run a broken run (wmr-run exit >= 2) again this many times; each "
                         "retry is noted in the report (default 1)")
    preset = os.environ.get("WMR_PRESET", "default")
    ap.add_argument("--wmr-run", default=os.path.join(ROOT, "build", preset, "bin", "wmr-run"),
                    help="the wmr-run executable")
    a = ap.parse_args()
    a.wmr_sim = os.path.join(os.path.dirname(a.wmr_run), "wmr-sim")
    a.profile = a.profile or ("ideal" if a.quick else "supermario")
    if a.profile not in ("ideal", "supermario"):
        die(f"--profile {a.profile}: expected ideal or supermario")
    for exe in (a.wmr_run, a.wmr_sim):
        if not os.access(exe, os.X_OK):
            die(f"{exe}: no such executable (build it: tools/wmr build)")
    entries = [m for m in MATRIX if not a.quick or (m[0], m[1]) in QUICK]
    for o in a.only:
        sc, _, law = o.partition(":")
        if not any(m[0] == sc and (not law or m[1] == law) for m in MATRIX):
            die(f"--only {o}: expected SCENARIO[:LAW] of the matrix: " +
                     ", ".join(f"{m[0]}:{m[1]}" for m in MATRIX))
    if a.only:
        entries = [m for m in entries if any(
            m[0] == o.partition(":")[0] and (not o.partition(":")[2] or m[1] == o.partition(":")[2])
            for o in a.only)]
    for m in entries:
        if not os.path.isfile(task_file(m[0], m[1])):
            die(f"{task_file(m[0], m[1])}: task file missing")
    out = os.path.abspath(a.out)
    os.makedirs(os.path.join(out, "runs"), exist_ok=True)
    t0 = time.monotonic()
    results = [run_one(m, i + 1, len(entries), a, out) for i, m in enumerate(entries)]
    wall = time.monotonic() - t0
    write_md(os.path.join(out, "report.md"), a, results, wall)
    write_html(os.path.join(out, "report.html"), a, results, wall, out)
    broken = [r["name"] for r in results if r["problems"]]
    print(os.path.join(out, "report.md"))
    print(os.path.join(out, "report.html"))
    sys.stderr.write(f"wmr report: {len(results)} runs in {wall:.1f} s"
                     + (f"; BROKEN: {', '.join(broken)}" if broken else "") + "\n")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
