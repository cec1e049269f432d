#!/usr/bin/python3
"""Reads a `cmpcc fly --bag` bag back with ROS's own Python reader (Debian's python3-rosbag) and
checks it against the run folder of the same flight (tests/cli/fly_bag.cpp runs it).

  check_flight_bag.py BAG RUN_FOLDER CONTROLLER ROSBAG_TOOL

Checks: every topic's type and message count (the ticks of log_CONTROLLER.csv, the plans of
report_data.json, one corridor and one reference path), every connection's MD5 recomputed by
genpy from the stored definition (and, for the types Debian's Python packages have, the same MD5
and text as theirs; PositionCommand's is the authors' 4712f0609ca29a79af79a35ca3e3967a), each
tick's odometry, transform and command against the log row, the stamps (1 s + flight time), that
rosbag's own writer given the same messages writes the same bytes (BAG.rosbag-writer), and that
`ROSBAG_TOOL info BAG` exits 0. Exits 1 with the failures listed.
"""
import csv
import importlib
import json
import subprocess
import sys

import genpy.dynamic
import rosbag

EPOCH = 1.0
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
    return condition


def main():
    bag_path, run_folder, controller, rosbag_tool = sys.argv[1:5]
    with open(f"{run_folder}/log_{controller}.csv") as f:
        rows = list(csv.DictReader(f))
    with open(f"{run_folder}/report_data.json") as f:
        report = json.load(f)
    plans = report["controllers"][controller].get("plans", {"time": []})["time"]

    expected = {
        "/odom": ("nav_msgs/Odometry", len(rows)),
        "/tf": ("tf2_msgs/TFMessage", len(rows)),
        "/position_cmd": ("quadrotor_msgs/PositionCommand", len(rows)),
        "/predict_path": ("nav_msgs/Path", len(plans)),
        "/refer_path": ("nav_msgs/Path", 1),
        "/corridor_markers": ("visualization_msgs/MarkerArray", 1),
    }
    bag = rosbag.Bag(bag_path)
    info = bag.get_type_and_topic_info()
    topics = {name: t for name, t in info.topics.items() if t.message_count > 0}
    check(set(topics) == {t for t, (_, n) in expected.items() if n > 0},
          f"topics {sorted(topics)}")
    for topic, (type_name, count) in expected.items():
        if count == 0:
            continue
        got = info.topics.get(topic)
        if check(got is not None, f"{topic}: missing"):
            check(got.msg_type == type_name, f"{topic}: type {got.msg_type}, expected {type_name}")
            check(got.message_count == count,
                  f"{topic}: {got.message_count} messages, expected {count}")

    # MD5s: the stored one against genpy's from the stored text, and against Debian's classes.
    for connection in bag._connections.values():
        generated = genpy.dynamic.generate_dynamic(connection.datatype, connection.msg_def)
        md5 = generated[connection.datatype]._md5sum
        check(md5 == connection.md5sum,
              f"{connection.topic}: stored MD5 {connection.md5sum}, genpy computes {md5}")
        package, name = connection.datatype.split("/")
        try:
            debian = getattr(importlib.import_module(package + ".msg"), name)
        except ImportError:
            print(f"{connection.datatype}: no Python package here, MD5 checked by genpy only")
            continue
        check(debian._md5sum == connection.md5sum,
              f"{connection.datatype}: MD5 {connection.md5sum}, Debian's is {debian._md5sum}")
        check(debian._full_text == connection.msg_def,
              f"{connection.datatype}: the definition differs from Debian's text")
    command = [c for c in bag._connections.values() if c.topic == "/position_cmd"]
    check(command and command[0].md5sum == "4712f0609ca29a79af79a35ca3e3967a",
          "/position_cmd: not the authors' PositionCommand MD5")

    # The messages against the log, in bag order (which is time order).
    counters = {topic: 0 for topic in expected}
    last = None
    for topic, message, stamp in bag.read_messages():
        check(last is None or stamp >= last, f"{topic}: stamp {stamp} before {last}")
        last = stamp
        index = counters[topic]
        counters[topic] += 1
        if topic in ("/odom", "/tf", "/position_cmd"):
            row = rows[index]
            time = float(row["time"])
            header = message.transforms[0].header if topic == "/tf" else message.header
            check(abs(stamp.to_sec() - (EPOCH + time)) < 1e-9 and header.stamp == stamp,
                  f"{topic} {index}: stamp {stamp} for flight time {time}")
            check(header.frame_id == "world" and header.seq == index,
                  f"{topic} {index}: header {header.frame_id} {header.seq}")
            position = [float(row[k]) for k in ("x", "y", "z")]
            attitude = [float(row[k]) for k in ("qx", "qy", "qz", "qw")]
            if topic == "/odom":
                p, q = message.pose.pose.position, message.pose.pose.orientation
                v = message.twist.twist.linear
                check(message.child_frame_id == "base_link", f"/odom {index}: child frame")
                check([v.x, v.y, v.z] == [float(row[k]) for k in ("vx", "vy", "vz")],
                      f"/odom {index}: velocity")
            elif topic == "/tf":
                transform = message.transforms[0]
                p, q = transform.transform.translation, transform.transform.rotation
                check(len(message.transforms) == 1 and transform.child_frame_id == "base_link",
                      f"/tf {index}: not one world -> base_link transform")
            if topic in ("/odom", "/tf"):
                check([p.x, p.y, p.z] == position, f"{topic} {index}: position")
                check([q.x, q.y, q.z, q.w] == attitude, f"{topic} {index}: attitude")
            else:
                for field, prefix in (("position", "cmd_"), ("velocity", "cmd_v"),
                                      ("acceleration", "cmd_a")):
                    value = getattr(message, field)
                    check([value.x, value.y, value.z] ==
                          [float(row[prefix + k]) for k in "xyz"], f"/position_cmd {index}: {field}")
                check(message.trajectory_id == 1 and message.trajectory_flag == 1,
                      f"/position_cmd {index}: trajectory id and flag")
        elif topic == "/predict_path":
            check(abs(stamp.to_sec() - (EPOCH + plans[index])) < 1e-9,
                  f"/predict_path {index}: stamp {stamp} for plan time {plans[index]}")
            horizon = report["controllers"][controller]["plans"]["horizon"][index]
            flat = [c for pose in message.poses
                    for c in (pose.pose.position.x, pose.pose.position.y, pose.pose.position.z)]
            check(len(message.poses) > 0 and flat == horizon,
                  f"/predict_path {index}: not the report's horizon")
        elif topic == "/corridor_markers":
            check(len(message.markers) > 0 and
                  all(m.type == 5 and len(m.points) >= 12 and len(m.points) % 2 == 0
                      for m in message.markers),
                  "/corridor_markers: not one LINE_LIST with a polyhedron's edges per marker")
        elif topic == "/refer_path":
            check(len(message.poses) > 1, "/refer_path: no poses")
    print(f"{bag_path}: {bag.get_message_count()} messages in {len(bag._chunks)} chunk(s)")
    bag.close()

    # rosbag's own writer, given the same messages in the same order, writes the same bytes.
    rewritten = bag_path + ".rosbag-writer"
    with rosbag.Bag(bag_path) as source, rosbag.Bag(rewritten, "w") as target:
        headers = {c.topic: c.header for c in source._connections.values()}
        for topic, raw, stamp in source.read_messages(raw=True):
            target.write(topic, raw, stamp, raw=True, connection_header=headers[topic])
    with open(bag_path, "rb") as mine, open(rewritten, "rb") as theirs:
        check(mine.read() == theirs.read(),
              f"rosbag's writer writes other bytes for the same messages ({rewritten})")

    run = subprocess.run([rosbag_tool, "info", bag_path], capture_output=True, text=True)
    check(run.returncode == 0, f"rosbag info exited {run.returncode}: {run.stderr}")
    check("quadrotor_msgs/PositionCommand" in run.stdout, "rosbag info does not list the types")

    for failure in failures[:30]:
        print("FAIL:", failure)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
