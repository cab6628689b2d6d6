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

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "libs", "bus", "msggen"))
import msggen  # noqa: E402  (the IDL reader of the build: the columns come from idl/, not from here)

# topic suffix: (IDL file, the recorder's QoS profile), as in kTopicTable (libs/bus topics.hpp)
TOPIC_FILES = {
    "clock": ("clock", "command"), "control_state": ("control_state", "lockstep"),
    "encoders": ("encoder_sample", "lockstep"), "ground_truth": ("ground_truth", "lockstep"),
    "pose": ("pose", "lockstep"), "reference": ("reference_sample", "lockstep"),
    "task": ("task", "command"), "task_status": ("task_status", "command"),
    "wheel_cmd": ("wheel_command", "lockstep"), "robot_status": ("robot_status", "command"),
    "emergency_stop": ("emergency_stop", "command"),
}


def idl_columns(struct, prefix=""):
    """The recording's columns of an IDL struct (libs/telemetry's codec), with the value of a field
    left at its IDL default: nested structs flattened as `a.b`; sequences ("[]"), strings and
    enums (the first enumerator) TEXT; booleans and integers INTEGER; floats REAL."""
    out = []
    for m in struct.members:
        name, t = prefix + m.name, m.type
        if t.kind == "struct":
            out += idl_columns(msggen.TYPES[t.name], name + ".")
        elif t.kind == "seq":
            out.append((name, "TEXT", "[]"))
        elif t.kind == "enum":
            out.append((name, "TEXT", msggen.TYPES[t.name].values[0][2]))
        elif t.kind == "string":
            out.append((name, "TEXT", ""))
        elif t.name in ("float", "double"):
            out.append((name, "REAL", float(m.default) if m.default is not None else 0.0))
        else:
            out.append((name, "INTEGER", int(m.default) if m.default is not None else 0))
    return out


def load_topics():
    order = []
    for f in sorted(os.listdir(os.path.join(ROOT, "idl"))):
        if f.endswith(".idl"):
            msggen.parse(os.path.join(ROOT, "idl", f), msggen.TYPES, order)
    topics = {}
    for topic, (stem, qos) in TOPIC_FILES.items():
        struct = msggen.TYPES[msggen.camel(stem)]
        topics[topic] = ("::".join(struct.module + [struct.name]), qos, idl_columns(struct))
    return topics


TOPICS = load_topics()  # topic: (type, qos, [(column, SQL type, default)])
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
        data["clock"].append((ns(k), {"seq": k, "sim_time_ns": stamp, "step": k,
                                      "measured": int(float(r["measured"]))}))
        measured += int(float(r["measured"]))
        if k % status_every == 0:
            data["robot_status"].append((ns(k), {
                "robot": robot, "seq": len(data["robot_status"]), "stamp_ns": stamp, "period": k,
                "driver": "emulator", "accepted": measured, "frames_rx": measured,
                "frames_tx": measured}))
        data["ground_truth"].append((ns(k), {"robot": robot, "seq": k, "stamp_ns": stamp,
                                             "x": num(r, "x"), "y": num(r, "y"),
                                             "theta": num(r, "theta")}))
        data["pose"].append((ns(k), {"robot": robot, "seq": k, "stamp_ns": stamp,
                                     "x": num(r, "x_est"), "y": num(r, "y_est"),
                                     "theta": num(r, "theta_est")}))
        status = {"ok": 0, "invalid_input": 1, "not_reset": 2, "singular": 3}.get(r["status"], 0)
        sigma = num(r, "sigma")
        data["control_state"].append((ns(k), {
            "robot": robot, "seq": k, "stamp_ns": stamp, "task_id": TASK_ID, "law": a.law,
            "phase": int(float(r["phase"])), "status": status, "e1": num(r, "e1"),
            "e2": num(r, "e2"), "e3": num(r, "e3"), "xi": num(r, "xi"),
            "v_nominal": num(r, "v_nom"), "omega_nominal": num(r, "omega_nom"),
            "v_cmd": num(r, "v_cmd"), "omega_cmd": num(r, "omega_cmd"), "sigma": sigma,
            "v_scaled": num(r, "v_nom") / sigma, "omega_scaled": num(r, "omega_nom") / sigma,
            "v_saturated": int(float(r["v_sat"])), "omega_saturated": int(float(r["omega_sat"])),
            "task_t": num(r, "task_t"), "ref_x": num(r, "x_ref"), "ref_y": num(r, "y_ref"),
            "ref_theta": num(r, "theta_ref"), "ref_v": num(r, "v_ref"),
            "ref_omega": num(r, "omega_ref")}))
        if steps[s]["track"]:
            data["reference"].append((ns(k), {
                "robot": robot, "seq": k, "stamp_ns": stamp, "task_id": TASK_ID, "step": s,
                "t": num(r, "task_t"), "x": num(r, "x_ref"), "y": num(r, "y_ref"),
                "theta": num(r, "theta_ref"), "v": num(r, "v_ref"), "omega": num(r, "omega_ref")}))
    laws = []
    for s, st in sorted(steps.items()):
        kind = "track" if st["track"] else "posture"
        label = f"{kind} step {s + 1}"
        laws.append({"label": label, "kind": kind, "law": a.law, "params": {}})
        g = st["goal"] if kind == "posture" else (0.0, 0.0, 0.0)
        data["task"].append((ns(st["first"]) - 1000, {
            "robot": robot, "task_id": TASK_ID, "step": s, "steps_total": len(steps),
            "start_period": st["first"], "label": label, "kind": kind, "law": a.law,
            "goal.x": g[0], "goal.y": g[1], "goal.theta": g[2],
            "trajectory.type": "eight" if st["track"] else "", "trajectory.timing": "constant",
            "timeout_s": 100.0}))
        for source in ("controller", "supervisor"):
            data["task_status"].append((ns(st["first"]), {
                "robot": robot, "source": source, "task_id": TASK_ID, "step": s,
                "stamp_ns": round(st["first"] * ts * 1e9), "period": st["first"],
                "state": "running"}))
        for source in ("controller", "supervisor"):
            data["task_status"].append((ns(st["last"]), {
                "robot": robot, "source": source, "task_id": TASK_ID, "step": s,
                "stamp_ns": round(st["last"] * ts * 1e9), "period": st["last"],
                "state": "succeeded", "progress": 1.0, "message": "time"}))
    last = max(st["last"] for st in steps.values())
    data["task"].append((ns(last) + 1000, {
        "robot": robot, "task_id": TASK_ID, "step": len(steps), "steps_total": len(steps),
        "start_period": last + 1, "kind": "idle"}))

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
        cols = ", ".join(["recv_ns INTEGER"] + [f'"{n}" {t}' for n, t, _ in fields])
        db.execute(f'CREATE TABLE "{table}"({cols})')
        # Each row: recv_ns, then its fields in IDL order; a field the trace does not give is
        # the IDL default (0, "", the first enumerator, an empty sequence "[]").
        rows_t = [(recv, *(v.get(n, default) for n, _, default in fields))
                  for recv, v in ([] if topic in a.empty_table else data[topic])]
        if rows_t:
            marks = ", ".join("?" * (len(fields) + 1))
            db.executemany(f'INSERT INTO "{table}" VALUES ({marks})', rows_t)
        db.execute("INSERT INTO topics VALUES (?, ?, ?, ?, ?, ?, ?, 0, 0)",
                   (table, robot, topic, typ, qos, json.dumps([n for n, _, _ in fields]),
                    len(rows_t)))
    db.commit()
    db.close()


if __name__ == "__main__":
    main()
