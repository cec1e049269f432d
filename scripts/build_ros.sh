#!/usr/bin/env bash
# Builds the ROS 1 workspace ros/ into build-ros/ against the libraries of build/ (docs/ros.md).
# catkin runs on Debian's /usr/bin/python3: another python3 earlier on PATH (pyenv) lacks
# catkin_pkg. Afterwards `source build-ros/devel/setup.bash` puts the packages on ROS's paths.
# Usage: scripts/build_ros.sh [extra cmake arguments, e.g. -DCMPCC_PX4CTRL_COMMAND=ON]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
if [ ! -f /usr/share/catkin/cmake/catkinConfig.cmake ]; then
  echo "build_ros: Debian's ROS 1 (catkin) is not installed: run scripts/setup.sh" >&2
  exit 2
fi
jobs="$(nproc 2>/dev/null || echo 2)"
export PATH="/usr/bin:$PATH"
# The libraries the nodes link, up to date in build/ (a no-op after a full build).
cmake --build build -j "$jobs" --target cmpcc_planner cmpcc_io cmpcc_sim cmpcc_node cmpcc_scenario \
  cmpcc_report cmpcc_run
cmake -S ros -B build-ros -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DCATKIN_DEVEL_PREFIX="$root/build-ros/devel" -DCMPCC_BUILD_DIR="$root/build" \
  -DCATKIN_ENABLE_TESTING=OFF "$@" >/dev/null
cmake --build build-ros -j "$jobs"
