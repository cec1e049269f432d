#!/usr/bin/env bash
# Builds the libFuzzer targets of the file loaders in build-fuzz/ (clang, ASan + UBSan) and runs
# each for a bounded time on its seed corpus fuzz/corpus/<target>/ (docs/fuzzing.md).
# Usage: scripts/fuzz.sh [TARGET...]      (default: every target)
#   CMPCC_FUZZ_SECONDS  seconds per target (default 15)
#   CMPCC_FUZZ_JOBS     targets run at the same time (default: the number of cores)
#   CMPCC_FUZZ_RUNS     inputs per target instead of a time budget, with the fixed seed
#                       CMPCC_FUZZ_SEED (default 1): the same inputs on every machine, so a
#                       finding reproduces (what scripts/test.sh runs; CMPCC_FUZZ_SECONDS then
#                       only guards against a slow machine)
# Exit 0 when no target found anything (and, with CMPCC_FUZZ_RUNS, each ran that many inputs);
# otherwise 1, the inputs in build-fuzz/findings/<target>/. Every run starts from the seed corpus
# alone: the inputs a fuzzer keeps go to a fresh work folder build-fuzz/work/<target>/ (emptied
# first, never into the repository), so a reused machine runs the same inputs as a fresh one.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

seconds="${CMPCC_FUZZ_SECONDS:-15}"
budget=(-max_total_time="$seconds")
if [ -n "${CMPCC_FUZZ_RUNS:-}" ]; then
  budget+=(-runs="$CMPCC_FUZZ_RUNS" -seed="${CMPCC_FUZZ_SEED:-1}")
fi
jobs="${CMPCC_FUZZ_JOBS:-$(nproc 2>/dev/null || echo 2)}"
all_targets=(trajectory_csv trajectory_yaml corridor scenario qp world point_cloud_pcd
  point_cloud_ply point_cloud_xyz)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all_targets[@]}")

launcher=()
command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build-fuzz -DCMPCC_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -gline-tables-only" "${launcher[@]}" >/dev/null
build_targets=()
for target in "${targets[@]}"; do build_targets+=("fuzz_$target"); done
cmake --build build-fuzz -j "$(nproc 2>/dev/null || echo 2)" --target "${build_targets[@]}"

# Longest input per target: a few times the largest seed, enough for every construct.
max_len() {
  case "$1" in
    scenario | world) echo 2048 ;;
    *) echo 4096 ;;
  esac
}

run_target() {
  local target="$1"
  local work="build-fuzz/work/$target" findings="build-fuzz/findings/$target" log executed
  log="build-fuzz/fuzz_$target.log"
  rm -rf "$work"
  mkdir -p "$work" "$findings"
  # -timeout: one input taking 5 s is a hang; -rss_limit_mb: a loader asking for more is a finding.
  if build-fuzz/"fuzz_$target" "${budget[@]}" -max_len="$(max_len "$target")" \
    -timeout=5 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$findings/" \
    "$work" "fuzz/corpus/$target" >"$log" 2>&1; then
    executed="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)"
    if [ -z "$executed" ]; then
      echo "fuzz: $target: no input count in $log"
      return 1
    fi
    if [ -n "${CMPCC_FUZZ_RUNS:-}" ] && [ "$executed" -lt "$CMPCC_FUZZ_RUNS" ]; then
      echo "fuzz: $target: only $executed of the $CMPCC_FUZZ_RUNS inputs asked for ran (the" \
        "${seconds} s budget ran out first: raise CMPCC_FUZZ_SECONDS)"
      return 1
    fi
    echo "fuzz: $target: ok ($executed inputs)"
  else
    echo "fuzz: $target: FINDING, see build-fuzz/fuzz_$target.log and $findings/"
    tail -n 40 "$log"
    return 1
  fi
}

failed=0
running=0
for target in "${targets[@]}"; do
  run_target "$target" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n || failed=1
    running=$((running - 1))
  fi
done
while [ "$running" -gt 0 ]; do
  wait -n || failed=1
  running=$((running - 1))
done
exit "$failed"
