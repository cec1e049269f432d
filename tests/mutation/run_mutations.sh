#!/usr/bin/env bash
# Mutation checks (issues 14 and 26; docs/testing.md): each mutation deliberately breaks one
# mechanism in a scratch copy of the source tree, rebuilds only the test executables that guard
# it and runs only its listed tests; it is caught when every listed test reports a
# `[  FAILED  ]` line. The unmutated copy must pass the same tests first. The working tree and
# its build/ are never touched. The mutations are in tests/mutation/mutations.txt.
#
# Usage: tests/mutation/run_mutations.sh [--short] [--only NAME[,NAME...]] [--list] [--jobs N]
#   (no option) the full set: every mutation of the table
#   --short   the CI set (the ctest mutation_short): the mutations marked "short"
#   --only    just these mutations
#   --list    print the mutations and the tests that must fail, then exit
#   --jobs    parallel build jobs (default 2)
# Environment: CMPCC_MUTATION_DIR (default build-mutation/ in the repository: the scratch copy in
# src/ and its Release build in src/build/; kept between runs, so a second run builds
# incrementally; with ccache, a first run reuses the objects of the tree's own build).
#   CMPCC_MUTATION_TIMEOUT seconds per test executable run (default 600).
#   CMPCC_MUTATION_TABLE another table (default tests/mutation/mutations.txt): to try a new
#   mutation against whole executables (executable:*) before listing the tests that catch it.
#
# The scratch copy is exactly the files git sees in the working tree (tracked, and untracked but
# not ignored, with their working-tree contents): files git no longer has are deleted from it,
# so its globbed sources are the tree's. report/dist (built by npm, ignored by git) is copied
# when present: the CLI tests of the full set write reports.
#
# A listed test counts as catching its mutation only when its output has a `[  FAILED  ]` line
# naming a test its filter selects. A crash, a timeout or an exit status without such a line is
# not a catch: it is reported as crashed / timed out. A mutated copy that does not build is
# reported as not building (fix the mutation).
#
# Results: one line per mutation on stdout and the table in $CMPCC_MUTATION_DIR/results.md.
# Exit status: 0 when every mutation was caught by every listed test; 1 when one survived, was
# only partly caught, crashed or timed out (or the unmutated copy failed a listed test); 2 on a
# usage error, or when a mutation no longer applies (its pattern is gone) or does not build.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
table="${CMPCC_MUTATION_TABLE:-$root/tests/mutation/mutations.txt}"
work="${CMPCC_MUTATION_DIR:-$root/build-mutation}"
src="$work/src"
# The build inside the copy, as build/ is inside the tree: with ccache (CMakeLists.txt) the same
# relative paths hit the tree's cached objects, and only a mutated file is compiled.
build="$src/build"
test_timeout="${CMPCC_MUTATION_TIMEOUT:-600}"
jobs=2
short=0
only=""
list=0
while [ $# -gt 0 ]; do
  case "$1" in
    --short) short=1 ;;
    --only) only="$2"; shift ;;
    --list) list=1 ;;
    --jobs) jobs="$2"; shift ;;
    -h | --help) sed -n '2,36p' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) echo "run_mutations: unknown argument '$1'" >&2; exit 2 ;;
  esac
  shift
done

# ---- the table -----------------------------------------------------------------------------
# name | sets | file | sed expression | tests (fields separated by " | ").
names=()
files=()
expressions=()
test_lists=()
while IFS= read -r line || [ -n "$line" ]; do
  [[ "$line" =~ ^[[:space:]]*(#|$) ]] && continue
  fields="${line// | /$'\x1f'}"
  IFS=$'\x1f' read -r name sets file expression tests extra <<<"$fields"
  if [ -z "$tests" ] || [ -n "${extra:-}" ]; then
    echo "run_mutations: malformed table line: $line" >&2
    exit 2
  fi
  if [ -n "$only" ]; then
    [[ ",$only," == *",$name,"* ]] || continue
  elif [ "$short" -eq 1 ]; then
    [[ ",$sets," == *",short,"* ]] || continue
  fi
  names+=("$name")
  files+=("$file")
  expressions+=("$expression")
  test_lists+=("$tests")
done <"$table"
if [ ${#names[@]} -eq 0 ]; then
  echo "run_mutations: no mutation selected (--only '$only')" >&2
  exit 2
fi
if [ -n "$only" ]; then
  for wanted in ${only//,/ }; do
    [[ " ${names[*]} " == *" $wanted "* ]] || { echo "run_mutations: no mutation '$wanted'" >&2; exit 2; }
  done
fi
if [ "$list" -eq 1 ]; then
  for i in "${!names[@]}"; do echo "${names[$i]} (${files[$i]}): must fail: ${test_lists[$i]}"; done
  exit 0
fi

started=$(date +%s)
log() { echo "[mutation $(($(date +%s) - started))s] $*"; }

# ---- scratch copy: exactly the files git sees ------------------------------------------------
# Only files that differ are copied (with a fresh mtime), so the scratch build stays incremental;
# files the list does not have are deleted.
if ! git -C "$root" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  echo "run_mutations: $root is not a git work tree: the scratch copy is the files git sees" >&2
  exit 2
fi
log "syncing $root -> $src"
mkdir -p "$src" "$build"
wanted="$work/files.wanted"
present="$work/files.present"
(cd "$root" && git ls-files -z --cached --others --exclude-standard) |
  while IFS= read -r -d '' file; do
    [ -f "$root/$file" ] && [ ! -L "$root/$file" ] && printf '%s\0' "$file"
  done | sort -z -u >"$wanted"
while IFS= read -r -d '' file; do
  if ! cmp -s "$root/$file" "$src/$file"; then
    mkdir -p "$(dirname "$src/$file")"
    cp "$root/$file" "$src/$file"
  fi
done <"$wanted"
(cd "$src" && find . \( -path ./report/dist -o -path ./build \) -prune -o \( -type f -o -type l \) -printf '%P\0') |
  sort -z -u >"$present"
removed=0
while IFS= read -r -d '' file; do
  rm -f "$src/$file"
  removed=$((removed + 1))
done < <(comm -z -23 "$present" "$wanted")
[ "$removed" -eq 0 ] || log "deleted $removed file(s) git no longer has from the scratch copy"
find "$src" -mindepth 1 -type d -empty -not -path "$src/build" -not -path "$src/build/*" -delete

# The report bundle is built by npm (ignored by git): `cmpcc fly` needs it for report.html.
if [ -d "$root/report/dist" ]; then
  mkdir -p "$src/report/dist"
  for file in "$root"/report/dist/*; do
    cmp -s "$file" "$src/report/dist/$(basename "$file")" || cp "$file" "$src/report/dist/"
  done
fi

if [ ! -f "$build/CMakeCache.txt" ]; then
  log "configuring $build"
  cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMPCC_BUILD_BENCHMARKS=OFF \
    -DCMPCC_BUILD_PYTHON=OFF >"$work/configure.log"
fi

targets_of() {
  local t out=()
  for t in $1; do out+=("${t%%:*}"); done
  printf '%s\n' "${out[@]}" | sort -u | tr '\n' ' '
}

build_targets() {
  # shellcheck disable=SC2086
  cmake --build "$build" -j "$jobs" --target $1 >"$work/build.log" 2>&1 || {
    tail -30 "$work/build.log"
    return 1
  }
}

# Runs one executable:filter into $work/test.log; sets `outcome` to passed, caught, crashed
# (exit status) or timed-out, and `failed` to the listed tests that reported FAILED.
run_test() {
  local executable="${1%%:*}" filter="${1#*:}" status=0 name
  timeout "$test_timeout" "$build/tests/$executable" --gtest_filter="$filter" --gtest_brief=1 \
    >"$work/test.log" 2>&1 || status=$?
  failed=""
  # `[  FAILED  ] Suite.Name (12 ms)` or, in the summary, `[  FAILED  ] Suite.Name, where ...`;
  # only names the filter selects count (gtest ran nothing else, but say so explicitly).
  while IFS= read -r name; do
    # shellcheck disable=SC2053
    if matches_filter "$name" "$filter"; then failed="$failed $name"; fi
  done < <(grep -E '^\[  FAILED  \] [A-Za-z_]' "$work/test.log" |
    sed -e 's/^\[  FAILED  \] //' -e 's/[ ,].*//' | sort -u)
  failed="${failed# }"
  if [ -n "$failed" ]; then
    outcome=caught
  elif [ "$status" -eq 0 ]; then
    outcome=passed
  elif [ "$status" -eq 124 ]; then
    outcome=timed-out
  else
    outcome="crashed (exit status $status, no FAILED line)"
  fi
}

# gtest filter semantics: ':'-separated globs, and after '-' the excluded ones.
matches_filter() {
  local name="$1" positive="${2%%-*}" negative="" pattern hit=0
  local -a included excluded
  [[ "$2" == *-* ]] && negative="${2#*-}"
  IFS=':' read -r -a included <<<"${positive:-*}"
  IFS=':' read -r -a excluded <<<"$negative"
  for pattern in "${included[@]}"; do
    # shellcheck disable=SC2053
    [[ "$name" == $pattern ]] && hit=1
  done
  for pattern in "${excluded[@]}"; do
    # shellcheck disable=SC2053
    [[ "$name" == $pattern ]] && hit=0
  done
  [ "$hit" -eq 1 ]
}

# ---- the unmutated copy: build everything selected once, run every listed test once --------
all_tests="$(printf '%s\n' "${test_lists[@]}" | tr ' ' '\n' | sed '/^$/d' | sort -u | tr '\n' ' ')"
all_targets="$(targets_of "$all_tests")"
for i in "${!names[@]}"; do
  # A restored file of an earlier, interrupted run is newer than its objects: rebuilt here.
  if [ ! -f "$src/${files[$i]}" ]; then
    log "${names[$i]}: ${files[$i]} does not exist: update the mutation"
    exit 2
  fi
done
log "building the unmutated $all_targets"
build_targets "$all_targets" || { log "the unmutated copy does not build"; exit 1; }
for test in $all_tests; do
  run_test "$test"
  if [ "$outcome" != passed ]; then
    tail -20 "$work/test.log"
    [ "$outcome" = caught ] && outcome="FAILED ($failed)"
    log "$test: $outcome WITHOUT any mutation: fix the tree first"
    exit 1
  fi
done
log "the unmutated copy passes every listed test"

results="$work/results.md"
{
  echo "| mutation | file | listed tests | result |"
  echo "|---|---|---|---|"
} >"$results"
bad=0
stale=0
for i in "${!names[@]}"; do
  name="${names[$i]}" file="${files[$i]}" expression="${expressions[$i]}" tests="${test_lists[$i]}"
  targets="$(targets_of "$tests")"
  cp "$src/$file" "$work/original"
  sed -i -e "$expression" "$src/$file"
  if cmp -s "$src/$file" "$work/original"; then
    cp "$work/original" "$src/$file"
    log "$name: the mutation no longer applies to $file (pattern not found): update it"
    echo "| $name | $file | $tests | STALE: pattern not found |" >>"$results"
    stale=$((stale + 1))
    continue
  fi
  mutation_started=$(date +%s)
  log "$name: mutated $file; building $targets"
  if ! build_targets "$targets"; then
    cp "$work/original" "$src/$file"
    touch "$src/$file"
    log "$name: the mutated copy does not build: fix the mutation"
    echo "| $name | $file | $tests | DOES NOT BUILD |" >>"$results"
    stale=$((stale + 1))
    continue
  fi
  caught=0 total=0 broken=0 summary=""
  for test in $tests; do
    total=$((total + 1))
    run_test "$test"
    case "$outcome" in
      caught)
        caught=$((caught + 1))
        log "$name: caught by $test (FAILED: $failed)"
        summary="$summary; ${test#*:}: caught"
        # The measured values the failing tests print (support/measured.hpp).
        grep -F '[ measured ]' "$work/test.log" | sed 's/^/    /' || true
        ;;
      passed)
        log "$name: SURVIVED: $test passes with the mutation"
        summary="$summary; ${test#*:}: passes"
        ;;
      *)
        broken=$((broken + 1))
        log "$name: NOT CAUGHT: $test $outcome"
        tail -5 "$work/test.log" | sed 's/^/    /'
        summary="$summary; ${test#*:}: $outcome"
        ;;
    esac
  done
  if [ "$caught" -eq "$total" ]; then
    verdict="caught"
  elif [ "$caught" -gt 0 ]; then
    verdict="PARTLY caught ($caught of $total)"
    bad=$((bad + 1))
  elif [ "$broken" -gt 0 ]; then
    verdict="NOT CAUGHT (a listed test crashed or timed out)"
    bad=$((bad + 1))
  else
    verdict="SURVIVED"
    bad=$((bad + 1))
  fi
  log "$name: $verdict ($(($(date +%s) - mutation_started)) s)"
  echo "| $name | $file | $tests | $verdict${summary:+ (${summary#; })} |" >>"$results"
  # A new mtime, so that the next build recompiles the restored file.
  cp "$work/original" "$src/$file"
  touch "$src/$file"
done

log "results in $results"
if [ "$stale" -gt 0 ]; then
  log "$stale mutation(s) no longer apply or do not build"
  exit 2
fi
if [ "$bad" -gt 0 ]; then
  log "$bad of ${#names[@]} mutation(s) not caught by every listed test"
  exit 1
fi
log "all ${#names[@]} mutation(s) caught"
