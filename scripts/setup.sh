#!/usr/bin/env bash
# Installs everything cmpcc needs from Debian's packages and npm, then configures and builds
# the project in Release into build/. Idempotent: installed packages are not fetched again.
# Usage: scripts/setup.sh [--sanitize]   (--sanitize also builds build-sanitize/ with ASan+UBSan)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

packages=(build-essential cmake ccache git pkg-config libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev
  libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev libalglib-dev chromium
  clang libclang-rt-14-dev  # clang, its sanitizer and libFuzzer runtimes: test.sh, fuzz.sh
  # The Python package (docs/python.md), for Debian's /usr/bin/python3:
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-matplotlib
  python3-dask python3-distributed
  # ROS 1 from Debian 12 (docs/ros.md): catkin, roscpp, rospy, rostest, rosbag and the messages
  # the nodes use; rviz and Xvfb for sim.launch's view and its screenshot.
  ros-core-dev catkin ros-message-generation librostest-dev python3-rostest python3-rosbag
  libnav-msgs-dev libvisualization-msgs-dev libtf2-msgs-dev librosbag-storage-dev python3-genmsg
  python3-std-msgs python3-geometry-msgs python3-nav-msgs python3-tf2-msgs rviz xvfb x11-apps)
# Node.js and npm: the machine's own when present (a NodeSource nodejs already bundles npm and
# conflicts with Debian's npm package), Debian's otherwise.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  packages+=(nodejs npm)
fi
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  echo "setup: installing ${missing[*]}"
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

if [ -f report/package-lock.json ]; then
  (cd report && npm ci --no-audit --no-fund --loglevel=error && npm run --silent build)
fi

jobs="$(nproc 2>/dev/null || echo 2)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$jobs"
# `import cmpcc` for Debian's python3: a .pth file in this user's site-packages puts build/python
# (the package as the build assembles it) on sys.path (docs/python.md).
user_site="$(/usr/bin/python3 -m site --user-site)"
mkdir -p "$user_site"
echo "$root/build/python" >"$user_site/cmpcc-build.pth"
echo "setup: /usr/bin/python3 imports cmpcc from $root/build/python ($user_site/cmpcc-build.pth)"
# The ROS 1 workspace (ros/) against this build: `source build-ros/devel/setup.bash` afterwards.
scripts/build_ros.sh
if [ "${1:-}" = "--sanitize" ]; then
  cmake -S . -B build-sanitize -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_FLAGS_RELEASE=-O1 -DCMPCC_SANITIZE=ON -DCMPCC_BUILD_BENCHMARKS=OFF
  cmake --build build-sanitize -j "$jobs"
fi
