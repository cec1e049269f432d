#!/usr/bin/env bash
# The screenshot of docs/ros.md: sim.launch under Xvfb, RViz's window grabbed mid-flight.
#   scripts/ros_screenshot.sh [OUT.png]   (needs xvfb and x11-apps' xwd; Debian's python3 numpy
#   and matplotlib convert the grab)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/docs/images/ros-sim-launch.png}"
export PATH="/usr/bin:$PATH" ROS_HOSTNAME=localhost
work="$(mktemp -d)"
export ROS_HOME="$work/ros_home"
set +u
# shellcheck disable=SC1091
source "$root/build-ros/devel/setup.bash"
set -u
Xvfb :77 -screen 0 1280x900x24 >/dev/null 2>&1 &
xvfb=$!
trap 'kill $launch $xvfb 2>/dev/null || true; rm -rf "$work"' EXIT
export DISPLAY=:77
roslaunch cmpcc_ros sim.launch realtime_factor:=1.0 >"$work/launch.log" 2>&1 &
launch=$!
sleep 8
xwd -root -display :77 -out "$work/grab.xwd"
/usr/bin/python3 - "$work/grab.xwd" "$out" <<'PY'
import struct
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt

data = open(sys.argv[1], "rb").read()
fields = struct.unpack(">25I", data[:100])
width, height, bytes_per_line, colours = fields[4], fields[5], fields[12], fields[19]
offset = fields[0] + colours * 12
pixels = np.frombuffer(data[offset:offset + bytes_per_line * height], dtype=np.uint8)
image = pixels.reshape(height, bytes_per_line)[:, :width * 4].reshape(height, width, 4)
plt.imsave(sys.argv[2], image[:800, :900, [2, 1, 0]])
PY
echo "ros_screenshot: $out"
