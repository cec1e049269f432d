#!/usr/bin/env bash
# Mutation checks (issue 14): each mutation deliberately breaks one mechanism in a scratch copy of
# the source tree, rebuilds only the test executables that guard it and asserts that every one of
# the listed tests FAILS; the unmutated copy must pass the same tests first. The working tree and
# its build/ are never touched.
#
# Usage: tests/mutation/run_mutations.sh [--short] [--only NAME[,NAME...]] [--list] [--jobs N]
#   --short   the CI form: heap-temporary and jerk-weight-100x only (a few minutes, see below)
#   --only    just these mutations
#   --list    print the mutations and the tests that must fail, then exit
# Environment: CMPCC_MUTATION_DIR (default build-mutation/ in the repository: the scratch copy in
# src/ and its Release build in build/; kept between runs, so a second run builds incrementally).
#
# Needs report/dist (scripts/setup.sh builds it): the CLI test of command-offset-5cm writes a report.
#
# Exit status: 0 when every mutation was caught, 1 when one survived (or the unmutated copy failed
# a guarding test), 2 on a usage error or when a mutation no longer applies (its pattern is gone:
# update the mutation with the code).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
work="${CMPCC_MUTATION_DIR:-$root/build-mutation}"
src="$work/src"
build="$work/build"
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
    -h | --help) sed -n '2,17p' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) echo "run_mutations: unknown argument '$1'" >&2; exit 2 ;;
  esac
  shift
done

# ---- the mutations ---------------------------------------------------------------------------
# name | file | sed expression (must change the file) | tests that must fail, as
# executable:gtest_filter, space-separated. The sed expressions keep the code compiling.
mutations=(
  # The solver's dynamic-size path evaluates x'Qx through an Eigen temporary again (the bug of
  # issue 14 item 1): the allocation test must see it.
  "heap-temporary|src/core/qp/ipm_solver.cpp|s/f += 0\.5 \* x_\[k\]\.dot(Qx)/f += 0.5 * x_[k].dot(Q_[k] * x_[k])/|test_qp_ipm_allocation:IpmAllocation.DynamicKernelSolvesWithoutHeap"
  # 100 times the jerk weight: the closed-loop contouring error grows from ~0.5 mm to ~2 cm.
  "jerk-weight-100x|src/core/mpc/contouring_problem.cpp|s/qp_\.R\[k\] = 2\.0 \* settings_\.jerk_weight/qp_.R[k] = 200.0 * settings_.jerk_weight/|test_mpc_controller_closed_loop:ControllerClosedLoop.* test_sim_flight_run:FlightRun.UndisturbedCmpccFliesTheLapAccuratelyAndOnTime test_mpc_contouring_problem:ContouringProblem.DimsDynamicsAndJerkTermsAreTheTripleIntegrator"
  # The position command CMPCC sends to the flight controller is 5 cm off the plan (x). The
  # closed loop (the plan starts at the measured state, the observer absorbs the pull) keeps the
  # rms near 2 mm; the start transient (~15 mm) fails the max-error bounds.
  "command-offset-5cm|src/sim/flight_run.cpp|0,/command\.position = sample\.position;/s//command.position = sample.position + Eigen::Vector3d(0.05, 0.0, 0.0);/|test_sim_flight_run:FlightRun.UndisturbedCmpccFliesTheLapAccuratelyAndOnTime test_sim_disturbance_rejection:DisturbanceRejection.AfterAHitCmpccStaysInsideRejoinsAndLags test_cli_fly_command:FlyCommand.ReferenceAndCorridorFilesFlyUndisturbed"
  # Tube rows dropped: every row's bound is +inf, so the QP has no tube. Caught by the QP unit
  # test and by the flights where the tube decides (the downdraft over a skimmed floor).
  "tube-rows-dropped|src/core/mpc/contouring_problem.cpp|s/qp_\.ug\[k\](row) = tube\.b(row) - margin;/qp_.ug[k](row) = kInfinity;/|test_mpc_contouring_problem:ContouringProblem.TubeRowsOnThePositionsPaddedWithInactiveRowsAndSoftened test_sim_tube_binding:TubeBinding.UnderADowndraftTheTubeKeepsCmpccInsideAndWithoutItItLeaves"
  # The command's lead by the inner-loop lag dropped (the paper's command): a hit that throws
  # the vehicle out of the corridor starts a wall-to-wall swing.
  "lag-lead-dropped|src/core/mpc/trajectory_plan.cpp|s/sample\.acceleration + acceleration_lag_\.cwiseProduct(sample\.jerk) - disturbance_;/sample.acceleration - disturbance_;/|test_sim_hit_recovery:HitRecovery.ThrownOutCmpccComesBackOnceAndSettles"
  # Monte Carlo: every run gets the same draw (the run index no longer seeds it).
  "mc-draw-ignores-index|src/run/monte_carlo_draw.cpp|s/sim::deriveSeed(seed, draw_index)/sim::deriveSeed(seed, 0)/|test_run_monte_carlo:MonteCarloDraw.SameSeedAndIndexSameDrawOtherIndexOrSeedAnother test_run_monte_carlo:MonteCarloStudy.OneOrTwoThreadsGiveTheSameBytes"
  # Wilson interval without its centre shift (the Wald-like centre p).
  "mc-wilson-centre|src/run/study_statistics.cpp|s/const double centre = p + z2 \/ (2\.0 \* n);/const double centre = p;/|test_run_monte_carlo:StudyStatistics.WilsonIntervalMatchesHandComputedValues"
  # The sweep's 95 % point skips a failing step instead of stopping there.
  "mc-sweep-skips-failure|src/run/study_statistics.cpp|s/if (measure < rate) break;/if (measure < rate) continue;/|test_run_monte_carlo:StudyStatistics.LargestPassingValueStopsAtTheFirstFailingStep test_run_monte_carlo:StudyStatistics.SummaryOfASyntheticSweepTable"
  # Workers ignore the cancellation flag.
  "mc-cancel-ignored|src/run/monte_carlo.cpp|s/while (!failed\.load() \&\& !(options\.cancel \&\& options\.cancel->load()))/while (!failed.load())/|test_run_monte_carlo:MonteCarloStudy.CancellingKeepsTheFinishedRunsAsAPartialResult"
  # Shards overlap: each runs every index from its own on.
  "mc-shard-stride|src/run/monte_carlo.cpp|s/i < totalRuns(); i += shard\.count/i < totalRuns(); ++i/|test_run_monte_carlo:MonteCarloCommand.MergedShardsEqualTheUnshardedStudyByteForByte test_run_monte_carlo:MonteCarloStudy.SpecAndArgumentsAreChecked"
  # The study flies 10 ms longer than its replay by `cmpcc fly`.
  "mc-study-settings-drift|src/run/monte_carlo.cpp|s/settings\.duration = spec\.duration;/settings.duration = spec.duration + 0.01;/|test_run_monte_carlo:MonteCarloCommand.FlyReplaysOneRunOfTheStudyBitForBit"
  # Faults (tests/sim/flight_faults.cpp): NaN estimates let into the solver; the not-newer stamp
  # check dropped (a dropout is planned from the old sample); the frozen-position check dropped;
  # the stop point re-held at the vehicle's position on every failing step; a pending plan
  # replaced by the next step's when the solve latency exceeds the step.
  "nan-estimate-used|src/core/mpc/controller.cpp|s/    return FailureReason::invalid_estimate;/    return FailureReason::none;/|test_sim_flight_faults:FlightFaults.NanAndInfOdometryIsRejectedCountedAndFlownThrough"
  "stale-estimate-used|src/core/mpc/controller.cpp|s/if (estimate.stamp <= last_estimate_.stamp) return/if (false) return/|test_sim_flight_faults:FlightFaults.AnOdometryDropoutIsFlownOnThePreviousPlan"
  "frozen-estimate-used|src/core/mpc/controller.cpp|s/if (estimate.position == last_estimate_.position \&\&/if (false \&\& estimate.position == last_estimate_.position \&\&/|test_sim_flight_faults:FlightFaults.FrozenOdometryIsRejectedAndFlownThrough"
  "stop-point-drifts|src/core/mpc/controller.cpp|s/stopped [^ ]* !estimate_valid ? plan_/!estimate_valid ? plan_/|test_sim_flight_faults:FlightFaults.AnIterationCapOfOneFallsBackToThePreviousPlanThenStopsInside"
  # 64 bytes leaked per planner step: the long flight's allocation count and resident memory.
  "leak-per-step|src/sim/flight_run.cpp|s/      pending = controller->step(time, estimate);/      pending = controller->step(time, estimate);\n      { static char* volatile leak = nullptr; leak = new char[64]; }/|test_sim_long_flight:LongFlight.ThirtyMinutesOfGustyLapsKeepMemoryAndSolverEffortFlat"
  "busy-planner-overwrites|src/sim/flight_run.cpp|s/step % planner_steps == 0 \&\& has_pending)/step % planner_steps == 0 \&\& false)/|test_sim_flight_faults:FlightFaults.ASolveLongerThanTheStepSkipsStepsAndKeepsFlyingReproducibly"
  # A numeric option's value no longer goes through its settings' validate(): NaN and
  # out-of-range values pass the command line (docs/fuzzing.md).
  "option-check-skipped|src/cli/option_checks.hpp|s/          settings\.validate();/          (void)settings;/|test_cli_bad_input:BadInput.EveryNumericOption*"
  # A failed write keeps its new output folder.
  "output-folder-kept|src/run/output_directory.cpp|s/    clean_up();/    (void)clean_up;/|test_cli_bad_input:BadInput.AFailedWriteLeavesNoOutputFolder"
  # Binary files reach the parsers.
  "binary-file-read|src/io/text_file.cpp|s/bytes\.find('\\\\0')/std::string::npos/|test_io_trajectory_file:TrajectoryFile.FoldersFifosAndBinaryFilesAreRejectedBeforeParsing"
)
short_set="heap-temporary,jerk-weight-100x"

selected=()
for entry in "${mutations[@]}"; do
  name="${entry%%|*}"
  if [ -n "$only" ]; then
    [[ ",$only," == *",$name,"* ]] || continue
  elif [ "$short" -eq 1 ]; then
    [[ ",$short_set," == *",$name,"* ]] || continue
  fi
  selected+=("$entry")
done
if [ ${#selected[@]} -eq 0 ]; then
  echo "run_mutations: no mutation selected (--only '$only')" >&2
  exit 2
fi
if [ "$list" -eq 1 ]; then
  for entry in "${selected[@]}"; do
    IFS='|' read -r name file expression tests <<<"$entry"
    echo "$name ($file): must fail: $tests"
  done
  exit 0
fi

started=$(date +%s)
log() { echo "[mutation $(($(date +%s) - started))s] $*"; }

# ---- scratch copy: the working tree's files (tracked and untracked, not ignored) -------------
# Only files that differ are copied (with a fresh mtime), so the scratch build stays incremental.
log "syncing $root -> $src"
mkdir -p "$src" "$build"
(cd "$root" && git ls-files -z --cached --others --exclude-standard) |
  while IFS= read -r -d '' file; do
    [ -f "$root/$file" ] || continue
    if ! cmp -s "$root/$file" "$src/$file"; then
      mkdir -p "$(dirname "$src/$file")"
      cp "$root/$file" "$src/$file"
    fi
  done

# The report bundle is built by npm (ignored by git): `cmpcc fly` needs it for report.html.
if [ -d "$root/report/dist" ]; then
  mkdir -p "$src/report/dist"
  for file in "$root"/report/dist/*; do
    cmp -s "$file" "$src/report/dist/$(basename "$file")" || cp "$file" "$src/report/dist/"
  done
fi

if [ ! -f "$build/CMakeCache.txt" ]; then
  log "configuring $build"
  cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMPCC_BUILD_BENCHMARKS=OFF >"$work/configure.log"
fi

targets_of() {
  local tests="$1" t out=()
  for t in $tests; do out+=("${t%%:*}"); done
  printf '%s\n' "${out[@]}" | sort -u | tr '\n' ' '
}

build_targets() {
  # shellcheck disable=SC2086
  cmake --build "$build" -j "$jobs" --target $1 >"$work/build.log" 2>&1 || {
    tail -30 "$work/build.log"
    return 1
  }
}

# Runs one executable:filter; returns the test's exit status.
run_test() {
  local executable="${1%%:*}" filter="${1#*:}"
  timeout 600 "$build/tests/$executable" --gtest_filter="$filter" --gtest_brief=1 \
    >"$work/test.log" 2>&1
}

survived=0
for entry in "${selected[@]}"; do
  IFS='|' read -r name file expression tests <<<"$entry"
  targets="$(targets_of "$tests")"
  log "$name: building the unmutated $targets"
  build_targets "$targets" || { log "$name: the unmutated copy does not build"; exit 1; }
  for test in $tests; do
    if ! run_test "$test"; then
      tail -20 "$work/test.log"
      log "$name: $test fails WITHOUT the mutation: fix the tree first"
      exit 1
    fi
  done

  cp "$src/$file" "$work/original"
  sed -i -e "$expression" "$src/$file"
  if cmp -s "$src/$file" "$work/original"; then
    cp "$work/original" "$src/$file"
    log "$name: the mutation no longer applies to $file (pattern not found): update it"
    exit 2
  fi
  log "$name: mutated $file; building $targets"
  if ! build_targets "$targets"; then
    cp "$work/original" "$src/$file"
    log "$name: the mutated copy does not build: fix the mutation"
    exit 2
  fi
  for test in $tests; do
    if run_test "$test"; then
      log "$name: SURVIVED: $test passes with the mutation"
      survived=$((survived + 1))
    else
      failed="$(grep -E '^\[  FAILED  \] [A-Za-z]' "$work/test.log" | sed -e 's/^\[  FAILED  \] //' -e 's/ (.*//' | sort -u | tr '\n' ' ')"
      log "$name: caught by $test (failed: ${failed:-exit status, no gtest failure line})"
      # The measured values the failing tests print (support/measured.hpp).
      grep -F '[ measured ]' "$work/test.log" | sed 's/^/    /' || true
    fi
  done
  # A new mtime, so that the next build recompiles the restored file.
  cp "$work/original" "$src/$file"
  touch "$src/$file"
done

if [ "$survived" -gt 0 ]; then
  log "$survived mutation check(s) survived"
  exit 1
fi
log "all ${#selected[@]} mutation(s) caught"
