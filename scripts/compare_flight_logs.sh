#!/usr/bin/env bash
# The guard of a refactoring that must not change results: flies the built-in scenarios and four
# stress flights (odometry faults of every kind, a Monte Carlo replay with cold retries, latency
# with a hit, a hit that forces resets and stops) with two builds of `cmpcc` and compares their
# run folders. log_*.csv must be equal byte for byte; summary.json and report_data.json equal
# without their wall-clock and CPU-time fields. Exit 0 when everything agrees, 1 otherwise.
# Usage: scripts/compare_flight_logs.sh OLD_CMPCC NEW_CMPCC [WORK_DIR]
set -uo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 OLD_CMPCC NEW_CMPCC [WORK_DIR]" >&2
  exit 2
fi
old="$1"
new="$2"
work="${3:-$(mktemp -d)}"
for binary in "$old" "$new"; do
  if [ ! -x "$binary" ]; then
    echo "compare_flight_logs: $binary is not an executable cmpcc" >&2
    exit 2
  fi
done

flights=(
  "--scenario room" "--scenario room-calm" "--scenario figure-eight"
  "--scenario figure-eight-calm" "--scenario figure-eight-fan" "--scenario figure-eight-hit"
  "--scenario forest" "--scenario window" "--scenario figure-eight-open"
  "--scenario figure-eight --odometry-fault nan,3,0.5 --odometry-fault dropout,6,1 --odometry-fault frozen,9,0.5 --odometry-fault inf,12,0"
  "--scenario room --montecarlo-seed 1 --montecarlo-run 126"
  "--scenario figure-eight --hit 4,40,0,0,0.2 --injected-latency 0.03"
  "--scenario figure-eight-open --hit 2,0,60,0,0.3 --jerk-limit 3"
)

fly_all() {
  local binary="$1" out="$2" i=0
  rm -rf "$out"
  mkdir -p "$out"
  for flight in "${flights[@]}"; do
    i=$((i + 1))
    # shellcheck disable=SC2086  # each entry is a list of options
    "$binary" fly $flight --out "$out/f$i" >"$out/f$i.stdout" 2>&1
    echo "$? $flight" >>"$out/index"
  done
}

fly_all "$old" "$work/old"
fly_all "$new" "$work/new"

differences=0
if ! cmp -s "$work/old/index" "$work/new/index"; then
  echo "exit codes differ: $work/old/index $work/new/index"
  differences=1
fi
for folder in "$work"/old/f*/; do
  name="$(basename "$folder")"
  for file in "$folder"log_*.csv; do
    if ! cmp -s "$file" "$work/new/$name/$(basename "$file")"; then
      echo "differs: $name/$(basename "$file") ($(grep "" "$work/old/index" | sed -n "${name#f}p"))"
      differences=1
    fi
  done
  for file in summary.json report_data.json; do
    if ! /usr/bin/python3 - "$folder$file" "$work/new/$name/$file" <<'PY'; then
import json, re, sys
clock = re.compile(r"(_us|_ms|wall|cpu|timing|elapsed|real_time|solve_time|step_time)")
def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if not clock.search(k)}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value
old, new = (strip(json.load(open(path))) for path in sys.argv[1:3])
sys.exit(0 if old == new else 1)
PY
      echo "differs: $name/$file (without clock fields)"
      differences=1
    fi
  done
done
echo "compare_flight_logs: ${#flights[@]} flights, $([ $differences -eq 0 ] && echo "all equal" || echo "differences above") ($work)"
exit "$differences"
