#!/usr/bin/env bash
# Runs the whole test suite: the Release build's tests (unit, CLI, install, browser), then the
# same unit tests built by clang with AddressSanitizer and UndefinedBehaviorSanitizer in
# build-sanitize/ (-O1 without NDEBUG: Eigen's bounds assertions are on there too; clang builds
# this tree in about half gcc's CPU time, docs/decisions.md), then
# the loaders' fuzzers for a fixed number of inputs from a fixed seed (scripts/fuzz.sh, 30000
# per target here, 1 to 15 s each: the same inputs on every run; docs/fuzzing.md).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
jobs="$(nproc 2>/dev/null || echo 2)"

cmake --build build -j "$jobs"
ctest --test-dir build --output-on-failure -j "$jobs"

cmake -S . -B build-sanitize -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS_RELEASE=-O1 -DCMPCC_SANITIZE=ON -DCMPCC_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-sanitize -j "$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-sanitize --output-on-failure -j "$jobs" -LE browser

CMPCC_FUZZ_RUNS="${CMPCC_FUZZ_RUNS:-30000}" CMPCC_FUZZ_SECONDS="${CMPCC_FUZZ_SECONDS:-60}" \
  scripts/fuzz.sh
