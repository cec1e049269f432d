#pragma once
/// @file
/// The controller-step benchmark behind `cmpcc bench`: perfect-tracking runs at several horizons,
/// timing every step (projection, tubes, QP construction and solve) on the wall clock and the
/// thread CPU clock, optionally by stage (StepProfile). ALGLIB on the same QPs is a test and a
/// Google Benchmark (docs/solver.md), not part of the product.

#include <vector>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/mpc/controller_settings.hpp"
#include "cmpcc/mpc/step_profile.hpp"
#include "cmpcc/sim/flight_metrics.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::run {

struct StepBenchmarkSettings {
  std::vector<int> horizons{10, 20, 40, 80, 160};
  int steps = 400;        ///< planner steps per horizon (400 = 20 s at dt 0.05)
  int warmup_steps = 20;  ///< first steps not timed (caches, first solves from cold)
  /// Also time the step's stages (StepProfile: projection, tubes, QP build, solve).
  bool profile = false;
  ControllerSettings controller;
};

struct StepBenchmarkRow {
  int horizon = 0;
  int steps = 0;
  sim::Percentiles step_us;      ///< whole step, wall clock (the controller's StepReport)
  sim::Percentiles step_cpu_us;  ///< whole step, thread CPU time (preemption excluded)
  sim::Percentiles solve_us;     ///< our QP solve alone
  double mean_iterations = 0.0;
  /// Medians of the stages' wall time (zeros unless StepBenchmarkSettings::profile).
  StepProfile profile_median_us;
  long fallbacks = 0;
};

std::vector<StepBenchmarkRow> benchmarkSteps(const Trajectory& reference, const Corridor& corridor,
                                             const StepBenchmarkSettings& settings);

}  // namespace cmpcc::run
