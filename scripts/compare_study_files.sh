#!/usr/bin/env bash
# The guard of a refactoring of the study code that must not change results: runs the same
# Monte Carlo studies (a plain one on room and on figure-eight, a sweep, one with controller
# options, and a study in three shards joined by `cmpcc merge`) with two builds of `cmpcc` and
# compares their folders. runs.jsonl and summary.json must be equal byte for byte (they hold no
# wall clock); timing.jsonl and timing.json must have the same fields (their values are wall
# clock); the exit codes and the printed summaries (without the wall-time line) must agree.
# Exit 0 when everything agrees, 1 otherwise.
# Usage: scripts/compare_study_files.sh OLD_CMPCC NEW_CMPCC [WORK_DIR]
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
    echo "compare_study_files: $binary is not an executable cmpcc" >&2
    exit 2
  fi
done

studies=(
  "--scenario room --runs 20 --seed 1"
  "--scenario figure-eight --runs 20 --seed 3"
  "--scenario figure-eight --runs 5 --seed 2 --sweep wind:0:6:4"
  "--scenario figure-eight-hit --runs 6 --seed 4 --sweep hit:0:2:2 --horizon 12 --no-observer"
)
# The study in shards, merged: its folder "merged" must equal the old build's.
sharded="--scenario room --runs 20 --seed 1"
shards=3

run_all() {
  local binary="$1" out="$2" i=0
  rm -rf "$out"
  mkdir -p "$out"
  for study in "${studies[@]}"; do
    i=$((i + 1))
    # shellcheck disable=SC2086  # each entry is a list of options
    "$binary" montecarlo $study --jobs 2 --out "$out/s$i" >"$out/s$i.stdout" 2>/dev/null
    echo "$? $study" >>"$out/index"
  done
  local folders=()
  for k in $(seq 0 $((shards - 1))); do
    # shellcheck disable=SC2086
    "$binary" montecarlo $sharded --jobs 2 --shard "$k/$shards" --out "$out/shard$k" \
      >"$out/shard$k.stdout" 2>/dev/null
    echo "$? $sharded --shard $k/$shards" >>"$out/index"
    folders=("$out/shard$k" "${folders[@]}")
  done
  "$binary" merge --out "$out/merged" "${folders[@]}" >"$out/merged.stdout" 2>&1
  echo "$? merge" >>"$out/index"
}

run_all "$old" "$work/old"
run_all "$new" "$work/new"

differences=0
if ! cmp -s "$work/old/index" "$work/new/index"; then
  echo "exit codes differ: $work/old/index $work/new/index"
  differences=1
fi
for folder in "$work"/old/*/; do
  name="$(basename "$folder")"
  for file in runs.jsonl summary.json; do
    if ! cmp -s "$folder$file" "$work/new/$name/$file"; then
      echo "differs: $name/$file"
      differences=1
    fi
  done
  for file in timing.jsonl timing.json; do
    if ! /usr/bin/python3 - "$folder$file" "$work/new/$name/$file" <<'PY'; then
import json, sys
def shape(value):
    if isinstance(value, dict):
        return {k: shape(v) for k, v in value.items()}
    if isinstance(value, list):
        return [shape(v) for v in value]
    return type(value).__name__
def load(path):
    with open(path) as f:
        text = f.read()
    if path.endswith(".jsonl"):
        return [shape(json.loads(line)) for line in text.splitlines() if line]
    return shape(json.loads(text))
sys.exit(0 if load(sys.argv[1]) == load(sys.argv[2]) else 1)
PY
      echo "differs: $name/$file (its fields)"
      differences=1
    fi
  done
  if ! cmp -s <(grep -v "^wall time" "$work/old/$name.stdout" | sed "s|$work/old/||") \
    <(grep -v "^wall time" "$work/new/$name.stdout" | sed "s|$work/new/||"); then
    echo "differs: what $name printed"
    differences=1
  fi
done
echo "compare_study_files: $(($(wc -l <"$work/old/index"))) commands, $([ $differences -eq 0 ] && echo "all equal" || echo "differences above") ($work)"
exit "$differences"
