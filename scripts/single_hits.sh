#!/usr/bin/env bash
# The 120 single hits of issue 24 (docs/decisions.md, "Vehicle envelope", second round): on the
# built-in tracks figure-eight-calm, room-calm, forest, window and figure-eight-open, an impulse of
# 3, 4 and 5 N s as a 0.1 s force (F = 10 I newtons) in 8 horizontal directions (0, 45, ..., 315
# degrees from x), at 11 s on figure-eight-calm and at 40 % of the reference's duration elsewhere
# (reference_duration_s of a plain flight; HIT_TIMES="room-calm:7 forest:6.5 ..." sets them
# instead, per scenario). Each hit flies both controllers
# (`cmpcc fly --scenario S --hit T,FX,FY,0,0.1`, extra arguments appended, e.g. --set K=V), two at
# a time. Prints one line per hit where CMPCC has more corridor exits than the baseline, then the
# count of such "worse" hits and the exits summed over all hits.
# Usage: scripts/single_hits.sh CMPCC WORK_DIR [fly arguments...]
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 CMPCC WORK_DIR [fly arguments...]" >&2
  exit 2
fi
binary="$1"
work="$2"
shift 2
if [ ! -x "$binary" ]; then
  echo "single_hits: $binary is not an executable cmpcc" >&2
  exit 2
fi
mkdir -p "$work"

jobs="$work/jobs.txt"
: >"$jobs"
for scenario in figure-eight-calm room-calm forest window figure-eight-open; do
  hit_time=""
  for given in ${HIT_TIMES:-}; do
    if [ "${given%%:*}" = "$scenario" ]; then hit_time="${given##*:}"; fi
  done
  if [ -n "$hit_time" ]; then
    :
  elif [ "$scenario" = figure-eight-calm ]; then
    hit_time=11
  else
    "$binary" fly --scenario "$scenario" --controller tracking --no-undisturbed \
      --out "$work/plain-$scenario" >/dev/null
    hit_time=$(/usr/bin/python3 -c 'import json, sys
print("%.3f" % (0.4 * json.load(open(sys.argv[1]))["tracking"]["reference_duration_s"]))' \
      "$work/plain-$scenario/summary.json")
  fi
  for impulse in 3 4 5; do
    for degrees in 0 45 90 135 180 225 270 315; do
      force=$(/usr/bin/python3 -c 'import math, sys
f, a = 10 * float(sys.argv[1]), math.radians(float(sys.argv[2]))
print("%.2f,%.2f" % (f * math.cos(a) + 0.0, f * math.sin(a) + 0.0))' "$impulse" "$degrees")
      echo "$scenario $hit_time,$force,0,0.1 $work/$scenario-$impulse-$degrees" >>"$jobs"
    done
  done
done

# One hit per line: scenario, hit, output folder. The extra arguments reach every flight through
# FLY_EXTRA, split at spaces (none of them may contain one).
export binary
export FLY_EXTRA="$*"
xargs -P 2 -L 1 bash -c '"$binary" fly --scenario "$0" --hit "$1" --no-undisturbed --out "$2" \
  $FLY_EXTRA >"$2.log" 2>&1 || echo "single_hits: failed: $0 --hit $1 (log $2.log)" >&2' \
  <"$jobs"

/usr/bin/python3 - "$jobs" <<'EOF'
import json, sys
worse = 0
exits_cmpcc = 0
exits_tracking = 0
for line in open(sys.argv[1]):
    scenario, hit, out = line.split()
    summary = json.load(open(out + "/summary.json"))
    c = summary["cmpcc"]["corridor_exits"]
    t = summary["tracking"]["corridor_exits"]
    exits_cmpcc += c
    exits_tracking += t
    if c > t:
        worse += 1
        print("worse: %s --hit %s: CMPCC %d exits, baseline %d" % (scenario, hit, c, t))
print("hits worse: %d of 120; exits CMPCC %d, baseline %d" % (worse, exits_cmpcc, exits_tracking))
EOF
