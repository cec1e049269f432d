#!/usr/bin/env bash
# Runs one of the ROS tests (ctest calls it; docs/ros.md): each rostest starts its own master.
#   scripts/ros_test.sh md5 | open_loop | faults | parameters | closed_loop SCENARIO | launch_files
#   scripts/ros_test.sh drop_in uav_simulator | ego_planner | px4ctrl
#   scripts/ros_test.sh sim_wind | latency [TICKS]
#   scripts/ros_test.sh parameter_table [--update]   (docs/ros.md's table against the node's)
# ROS_HOSTNAME=localhost: rostest's master must be reachable where the host name does not resolve.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="/usr/bin:$PATH"
export ROS_HOSTNAME=localhost
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export ROS_HOME="$work/ros_home"
set +u
# shellcheck disable=SC1091
source "$root/build-ros/devel/setup.bash"
set -u
case "$1" in
  md5)
    /usr/bin/python3 "$root/ros/cmpcc_ros/test/message_md5.py" "$root/ros"
    ;;
  open_loop | faults | parameters)
    CMPCC_ROS_DEVEL="$root/build-ros/devel" rostest cmpcc_ros "$1.test"
    ;;
  drop_in)
    rostest cmpcc_ros "drop_in_$2.test"
    ;;
  closed_loop)
    scenario="$2"
    "$root/build/cmpcc" fly --scenario "$scenario" --controller cmpcc --out "$work/fly" >/dev/null
    for run in 1 2; do
      rostest cmpcc_ros closed_loop.test scenario:="$scenario" \
        fly_summary:="$work/fly/summary.json" summary_file:="$work/ros_$run.json"
    done
    # Sim time and lock-step: the second flight is the first, number for number.
    if ! cmp -s "$work/ros_1.json" "$work/ros_2.json"; then
      echo "closed_loop $scenario: two flights over ROS differ:" >&2
      diff "$work/ros_1.json" "$work/ros_2.json" >&2 || true
      exit 1
    fi
    echo "closed_loop $scenario: over ROS"; cat "$work/ros_1.json"
    ;;
  sim_wind)
    "$root/build/cmpcc" fly --scenario room-calm --controller cmpcc --out "$work/fly" >/dev/null
    rostest cmpcc_ros sim_wind.test fly_summary:="$work/fly/summary.json"
    ;;
  latency)
    # The benchmark, short: a master of its own on a free port.
    port="$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("localhost", 0)); print(s.getsockname()[1])')"
    export ROS_MASTER_URI="http://localhost:$port"
    roslaunch -p "$port" cmpcc_ros latency_bench.launch ticks:="${2:-300}" | tee "$work/latency.log"
    grep -q '"planner_ticks"' "$work/latency.log"
    ;;
  parameter_table)
    "$root/build-ros/devel/lib/cmpcc_ros/cmpcc_node" --parameter-table >"$work/table.md"
    /usr/bin/python3 - "$root/docs/ros.md" "$work/table.md" "${2:-}" <<'PY'
import sys
doc_path, table_path, mode = sys.argv[1], sys.argv[2], sys.argv[3]
begin, end = "<!-- parameters:begin -->\n", "<!-- parameters:end -->"
doc = open(doc_path).read()
table = open(table_path).read()
head, rest = doc.split(begin, 1)
current, tail = rest.split(end, 1)
if current == table:
    sys.exit(0)
if mode == "--update":
    open(doc_path, "w").write(head + begin + table + end + tail)
    print("docs/ros.md: parameter table updated")
    sys.exit(0)
print("docs/ros.md: the parameter table is stale; regenerate it with "
      "scripts/ros_test.sh parameter_table --update", file=sys.stderr)
sys.exit(1)
PY
    ;;
  launch_files)
    # Each launch file parses and starts only nodes that exist in this workspace (or RViz).
    for file in "$root"/ros/cmpcc_ros/launch/*.launch "$root"/ros/cmpcc_ros/launch/drop_in/*.launch; do
      nodes="$(roslaunch --nodes "$file")"
      echo "$(basename "$file"): $(echo $nodes)"
      while read -r node; do
        [ -n "$node" ] || continue
        package_and_type="$(roslaunch --args "$node" "$file")"
        case "$package_and_type" in
          *cmpcc_ros/cmpcc_node* | *cmpcc_ros/cmpcc_sim_node* | *cmpcc_ros/cmpcc_latency_bench* | *rviz*) ;;
          *) echo "launch_files: $file starts an unknown node: $package_and_type" >&2; exit 1 ;;
        esac
      done <<<"$nodes"
    done
    ;;
  *)
    echo "ros_test.sh: unknown test '$1'" >&2
    exit 2
    ;;
esac
