#!/usr/bin/env python3
"""The messages' MD5 sums: a running so3 controller, px4ctrl or the authors' planner accept a
connection only when they equal their own. The built messages are checked as generated, and both
PositionCommand flavours' sources by genmsg (only one of them is built at a time)."""
import os
import sys

import genmsg
import genmsg.msg_loader as loader

EXPECTED = {
    ("quadrotor_msgs", "msg/PositionCommand.msg"): "4712f0609ca29a79af79a35ca3e3967a",
    ("quadrotor_msgs", "msg_px4ctrl/PositionCommand.msg"): "2809eb0c779bbce5b8d66b95a05bd27b",
    ("decomp_ros_msgs", "msg/Polyhedron.msg"): "30e67f500a403ad4875ae4600d46dde5",
    ("decomp_ros_msgs", "msg/PolyhedronArray.msg"): "ff07031dce96f472bf57a9bfa0a84d0a",
}


def source_md5(root, package, path):
    context = genmsg.MsgContext.create_default()
    name = package + "/" + os.path.splitext(os.path.basename(path))[0]
    spec = loader.load_msg_from_file(context, os.path.join(root, package, path), name)
    search = {"std_msgs": ["/usr/share/std_msgs/msg"], "geometry_msgs": ["/usr/share/geometry_msgs/msg"],
              package: [os.path.join(root, package, os.path.dirname(path))]}
    loader.load_depends(context, spec, search)
    return genmsg.compute_md5(context, spec)


def main():
    root = sys.argv[1]
    failures = []
    for (package, path), expected in EXPECTED.items():
        actual = source_md5(root, package, path)
        print(f"{package}/{path}: {actual}")
        if actual != expected:
            failures.append(f"{package}/{path}: {actual}, expected {expected}")
    from decomp_ros_msgs.msg import Polyhedron, PolyhedronArray
    from quadrotor_msgs.msg import PositionCommand
    built = {"quadrotor_msgs/PositionCommand": PositionCommand._md5sum,
             "decomp_ros_msgs/Polyhedron": Polyhedron._md5sum,
             "decomp_ros_msgs/PolyhedronArray": PolyhedronArray._md5sum}
    flavours = {EXPECTED[("quadrotor_msgs", "msg/PositionCommand.msg")],
                EXPECTED[("quadrotor_msgs", "msg_px4ctrl/PositionCommand.msg")]}
    print("built:", built)
    if built["quadrotor_msgs/PositionCommand"] not in flavours:
        failures.append("built PositionCommand: " + built["quadrotor_msgs/PositionCommand"])
    if built["decomp_ros_msgs/Polyhedron"] != EXPECTED[("decomp_ros_msgs", "msg/Polyhedron.msg")]:
        failures.append("built Polyhedron: " + built["decomp_ros_msgs/Polyhedron"])
    if built["decomp_ros_msgs/PolyhedronArray"] != EXPECTED[("decomp_ros_msgs", "msg/PolyhedronArray.msg")]:
        failures.append("built PolyhedronArray: " + built["decomp_ros_msgs/PolyhedronArray"])
    for failure in failures:
        print("MD5 mismatch:", failure, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
