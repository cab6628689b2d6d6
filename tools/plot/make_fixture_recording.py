#!/usr/bin/python3
"""A schema-exact telemetry recording (docs/TELEMETRY.md, format wmr-recording/1) built from a
trace CSV of `wmr sim ... --out DIR`, for testing the readers (wmr plot, wmr report) without DDS.

  make_fixture_recording.py TRACE.csv --out RUN.db --law polar [--robot mario] [--period-s 0.05]
      [--v-max 0.3] [--omega-max 0.5]
      [--split-rows N]                                           (parts RUN.1.db, ... of N periods)
      [--no-format] [--drop-table TOPIC] [--empty-table TOPIC]   (broken recordings, for tests)

Every topic table of the IDL is created with its recv_ns column and its fields in IDL order;
ground_truth, pose, clock and control_state get one row per period, reference one per track
period, task one per step plus the final idle, task_status running + succeeded per step,
robot_status one per second of periods (the emulator, link up; accepted = frames = measured periods).
A step is a track step when its reference moves (v_ref != 0), else a posture step whose goal is
the trace's x_ref, y_ref, theta_ref. wheel_cmd and encoders stay empty (not in a trace).
"""
import argparse
import csv
import json
import os
import sqlite3
import sys

TOPICS = {  # topic: (type, qos, [(field, SQL type)])
    "clock": ("wmr::msg::Clock", "command",
              [("seq", "INTEGER"), ("sim_time_ns", "INTEGER"), ("step", "INTEGER"),
               ("measured", "INTEGER")]),
    "control_state": ("wmr::msg::ControlState", "lockstep",
                      [("robot", "TEXT"), ("seq", "INTEGER"), ("stamp_ns", "INTEGER"),
                       ("task_id", "INTEGER"), ("law", "TEXT"), ("phase", "INTEGER"),
                       ("status", "INTEGER"), ("e1", "REAL"), ("e2", "REAL"), ("e3", "REAL"),
                       ("xi", "REAL"), ("v_nominal", "REAL"), ("omega_nominal", "REAL"),
                       ("v_cmd", "REAL"), ("omega_cmd", "REAL"), ("sigma", "REAL"),
                       ("v_scaled", "REAL"), ("omega_scaled", "REAL"), ("v_saturated", "INTEGER"),
                       ("omega_saturated", "INTEGER"), ("task_t", "REAL"), ("ref_x", "REAL"),
                       ("ref_y", "REAL"), ("ref_theta", "REAL"), ("ref_v", "REAL"),
                       ("ref_omega", "REAL"), ("overruns", "INTEGER")]),
    "encoders": ("wmr::msg::EncoderSample", "lockstep",
                 [("robot", "TEXT"), ("seq", "INTEGER"), ("stamp_ns", "INTEGER"),
                  ("dphi_right", "REAL"), ("dphi_left", "REAL"), ("ticks_right", "INTEGER"),
                  ("ticks_left", "INTEGER")]),
    "ground_truth": ("wmr::msg::GroundTruth", "lockstep",
                     [("robot", "TEXT"), ("seq", "INTEGER"), ("stamp_ns", "INTEGER"),
                      ("x", "REAL"), ("y", "REAL"), ("theta", "REAL"), ("v", "REAL"),
                      ("omega", "REAL")]),
    "pose": ("wmr::msg::Pose", "lockstep",
             [("robot", "TEXT"), ("seq", "INTEGER"), ("stamp_ns", "INTEGER"), ("x", "REAL"),
              ("y", "REAL"), ("theta", "REAL"), ("v", "REAL"), ("omega", "REAL")]),
    "reference": ("wmr::msg::ReferenceSample", "lockstep",
                  [("robot", "TEXT"), ("seq", "INTEGER"), ("stamp_ns", "INTEGER"),
                   ("task_id", "INTEGER"), ("step", "INTEGER"), ("t", "REAL"), ("x", "REAL"),
                   ("y", "REAL"), ("theta", "REAL"), ("v", "REAL"), ("omega", "REAL"),
                   ("x_dot", "REAL"), ("y_dot", "REAL"), ("x_ddot", "REAL"),
                   ("y_ddot", "REAL")]),
    "task": ("wmr::msg::Task", "command",
             [("robot", "TEXT"), ("task_id", "INTEGER"), ("step", "INTEGER"),
              ("steps_total", "INTEGER"), ("start_period", "INTEGER"), ("label", "TEXT"),
              ("kind", "TEXT"), ("law", "TEXT"), ("params", "TEXT"), ("goal.x", "REAL"),
              ("goal.y", "REAL"), ("goal.theta", "REAL"), ("trajectory.type", "TEXT"),
              ("trajectory.timing", "TEXT"), ("trajectory.params", "TEXT"),
              ("trajectory.waypoints", "TEXT"), ("trajectory.backward", "INTEGER"),
              ("has_xi0", "INTEGER"), ("xi0", "REAL"), ("timeout_s", "REAL"),
              ("timeout_fails", "INTEGER"), ("terminal_bounds", "INTEGER"),
              ("within_distance_m", "REAL")]),
    "task_status": ("wmr::msg::TaskStatus", "command",
                    [("robot", "TEXT"), ("source", "TEXT"), ("task_id", "INTEGER"),
                     ("step", "INTEGER"), ("stamp_ns", "INTEGER"), ("period", "INTEGER"),
                     ("state", "TEXT"), ("progress", "REAL"), ("message", "TEXT")]),
    "wheel_cmd": ("wmr::msg::WheelCommand", "lockstep",
                  [("robot", "TEXT"), ("seq", "INTEGER"), ("stamp_ns", "INTEGER"),
                   ("omega_right", "REAL"), ("omega_left", "REAL")]),
    "robot_status": ("wmr::msg::RobotStatus", "command",
                     [("robot", "TEXT"), ("seq", "INTEGER"), ("stamp_ns", "INTEGER"),
                      ("period", "INTEGER"), ("driver", "TEXT"), ("device", "TEXT"),
                      ("link_state", "INTEGER"), ("link_reason", "TEXT")]
                     + [(c, "INTEGER") for c in (
                         "accepted", "non_finite", "out_of_range", "out_of_sequence", "stale",
                         "watchdog_stops", "frames_rx", "frames_tx", "bytes_rx", "bytes_tx",
                         "crc_errors", "bad_frames", "resyncs", "seq_gaps", "duplicates",
                         "frames_lost", "superseded", "link_downs", "reconnects")]),
}
ROBOT_STATUS_COUNTERS = 19
START_NS = 1_800_000_000_000_000_000
TASK_ID = 4242


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("trace")
    ap.add_argument("--out", required=True)
    ap.add_argument("--law", required=True)
    ap.add_argument("--robot", default="mario")
    ap.add_argument("--period-s", type=float, default=0.05)
    ap.add_argument("--v-max", type=float, default=0.3)
    ap.add_argument("--omega-max", type=float, default=0.5)
    ap.add_argument("--split-rows", type=int, default=0,
                    help="split into parts RUN.db, RUN.1.db, ... of this many periods each")
    ap.add_argument("--no-format", action="store_true", help="leave out metadata 'format'")
    ap.add_argument("--drop-table", action="append", default=[], help="leave out this topic")
    ap.add_argument("--empty-table", action="append", default=[], help="no rows for this topic")
    a = ap.parse_args()
    for t in a.drop_table + a.empty_table:
        if t not in TOPICS:
            sys.exit(f"make_fixture_recording: unknown topic '{t}'; expected one of "
                     f"{', '.join(TOPICS)}")
    with open(a.trace, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"make_fixture_recording: {a.trace} has no rows")
    num = lambda r, k: float(r[k])  # noqa: E731
    ts = a.period_s
    robot = a.robot
    ns = lambda k: START_NS + round(k * ts * 1e9)  # noqa: E731

    # Steps: index -> (first period, last period, kind, goal)
    steps = {}
    for r in rows:
        k = round(num(r, "t") / ts)
        s = int(float(r["step"]))
        st = steps.setdefault(s, {"first": k, "last": k, "track": False,
                                  "goal": (num(r, "x_ref"), num(r, "y_ref"), num(r, "theta_ref"))})
        st["last"] = k
        if abs(num(r, "v_ref")) > 0 or abs(num(r, "omega_ref")) > 0:
            st["track"] = True
    data = {t: [] for t in TOPICS}
    status_every = max(1, round(1.0 / ts))  # periods per robot status (about once a second)
    measured = 0
    for r in rows:
        k = round(num(r, "t") / ts)
        s = int(float(r["step"]))
        stamp = round(k * ts * 1e9)
        data["clock"].append((ns(k), k, stamp, k, int(float(r["measured"]))))
        measured += int(float(r["measured"]))
        if k % status_every == 0:
            counters = [0] * ROBOT_STATUS_COUNTERS
            counters[0] = counters[6] = counters[7] = measured  # accepted, frames_rx, frames_tx
            data["robot_status"].append((ns(k), robot, len(data["robot_status"]), stamp, k,
                                         "emulator", "", 0, "", *counters))
        data["ground_truth"].append((ns(k), robot, k, stamp, num(r, "x"), num(r, "y"),
                                     num(r, "theta"), 0.0, 0.0))
        data["pose"].append((ns(k), robot, k, stamp, num(r, "x_est"), num(r, "y_est"),
                             num(r, "theta_est"), 0.0, 0.0))
        status = {"ok": 0, "invalid_input": 1, "not_reset": 2, "singular": 3}.get(r["status"], 0)
        data["control_state"].append(
            (ns(k), robot, k, stamp, TASK_ID, a.law, int(float(r["phase"])), status,
             num(r, "e1"), num(r, "e2"), num(r, "e3"), num(r, "xi"), num(r, "v_nom"),
             num(r, "omega_nom"), num(r, "v_cmd"), num(r, "omega_cmd"), num(r, "sigma"),
             num(r, "v_nom") / num(r, "sigma"), num(r, "omega_nom") / num(r, "sigma"),
             int(float(r["v_sat"])), int(float(r["omega_sat"])), num(r, "task_t"),
             num(r, "x_ref"), num(r, "y_ref"), num(r, "theta_ref"), num(r, "v_ref"),
             num(r, "omega_ref"), 0))
        if steps[s]["track"]:
            data["reference"].append(
                (ns(k), robot, k, stamp, TASK_ID, s, num(r, "task_t"), num(r, "x_ref"),
                 num(r, "y_ref"), num(r, "theta_ref"), num(r, "v_ref"), num(r, "omega_ref"),
                 0.0, 0.0, 0.0, 0.0))
    laws = []
    for s, st in sorted(steps.items()):
        kind = "track" if st["track"] else "posture"
        label = f"{kind} step {s + 1}"
        laws.append({"label": label, "kind": kind, "law": a.law, "params": {}})
        g = st["goal"] if kind == "posture" else (0.0, 0.0, 0.0)
        data["task"].append(
            (ns(st["first"]) - 1000, robot, TASK_ID, s, len(steps), st["first"], label, kind,
             a.law, "[]", g[0], g[1], g[2], "eight" if st["track"] else "", "constant", "[]",
             "[]", 0, 0, 0.0, 100.0, 0, 0, 0.0))
        for source in ("controller", "supervisor"):
            data["task_status"].append((ns(st["first"]), robot, source, TASK_ID, s,
                                        round(st["first"] * ts * 1e9), st["first"], "running",
                                        0.0, ""))
        for source in ("controller", "supervisor"):
            data["task_status"].append((ns(st["last"]), robot, source, TASK_ID, s,
                                        round(st["last"] * ts * 1e9), st["last"], "succeeded",
                                        1.0, "time"))
    last = max(st["last"] for st in steps.values())
    data["task"].append((ns(last) + 1000, robot, TASK_ID, len(steps), len(steps), last + 1,
                         "", "idle", "", "[]", 0.0, 0.0, 0.0, "", "", "[]", "[]", 0, 0, 0.0, 0.0,
                         0, 0, 0.0))

    # Parts (--split-rows N): periods [i N, (i + 1) N) in part i, each row where its recv_ns falls.
    nparts = 1
    if a.split_rows:
        nparts = (last + a.split_rows) // a.split_rows
    span = round(a.split_rows * ts * 1e9) if a.split_rows else 1
    stem, ext = os.path.splitext(a.out)
    for part in range(nparts):
        path = a.out if part == 0 else f"{stem}.{part}{ext}"
        mine = {t: [r for r in rows_t
                    if nparts == 1 or min(nparts - 1, max(0, (r[0] - START_NS) // span)) == part]
                for t, rows_t in data.items()}
        write_part(path, part, mine, a, robot, ts, laws)
        print(path)


def write_part(path, part, data, a, robot, ts, laws):
    if os.path.exists(path):
        os.remove(path)
    db = sqlite3.connect(path)
    db.execute("PRAGMA journal_mode=WAL")
    db.execute("CREATE TABLE metadata(key TEXT PRIMARY KEY, value TEXT)")
    db.execute("CREATE TABLE topics(table_name TEXT PRIMARY KEY, robot TEXT, topic TEXT, "
               "type TEXT, qos TEXT, fields TEXT, samples INTEGER, seq_gaps INTEGER, "
               "out_of_order INTEGER)")
    db.execute("CREATE TABLE gaps(table_name TEXT, after_seq INTEGER, next_seq INTEGER, "
               "missing INTEGER, recv_ns INTEGER)")
    meta = {
        "format": "wmr-recording/1", "part": str(part), "backend": "fixture", "domain": "0",
        "mode": "lockstep", "profile": "fixture", "seed": "1", "sets": "[]",
        "period_s": repr(ts), "v_max": repr(a.v_max), "omega_max": repr(a.omega_max),
        "robots": json.dumps([robot]), "deployment": "", "task_file": a.trace,
        "task_yaml": "", "laws": json.dumps(laws), "git_revision": "fixture",
        "start_time": "2027-01-15T08:00:00Z", "end_time": "2027-01-15T08:02:00Z",
    }
    if a.no_format:
        del meta["format"]
    db.executemany("INSERT INTO metadata VALUES (?, ?)", meta.items())
    for topic, (typ, qos, fields) in TOPICS.items():
        if topic in a.drop_table:
            continue
        table = f"{robot}/{topic}"
        cols = ", ".join(["recv_ns INTEGER"] + [f'"{n}" {t}' for n, t in fields])
        db.execute(f'CREATE TABLE "{table}"({cols})')
        rows_t = [] if topic in a.empty_table else data[topic]
        if rows_t:
            marks = ", ".join("?" * (len(fields) + 1))
            db.executemany(f'INSERT INTO "{table}" VALUES ({marks})', rows_t)
        db.execute("INSERT INTO topics VALUES (?, ?, ?, ?, ?, ?, ?, 0, 0)",
                   (table, robot, topic, typ, qos, json.dumps([n for n, _ in fields]),
                    len(rows_t)))
    db.commit()
    db.close()


if __name__ == "__main__":
    main()
