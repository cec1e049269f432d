#pragma once
/// @file
/// The controller-step benchmark behind `cmpcc bench`: perfect-tracking runs at several horizons,
/// timing every step (projection, tubes, QP construction and solve), with ALGLIB solving a sample
/// of the same QPs for comparison.

#include <vector>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/mpc/controller_settings.hpp"
#include "cmpcc/mpc/step_profile.hpp"
#include "cmpcc/sim/flight_metrics.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::run {

struct StepBenchmarkSettings {
  std::vector<int> horizons{10, 20, 40, 80, 160};
  int steps = 400;          ///< planner steps per horizon (400 = 20 s at dt 0.05)
  int warmup_steps = 20;    ///< first steps not timed (caches, first solves from cold)
  int alglib_samples = 10;  ///< QPs per horizon also solved by ALGLIB (0: none)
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
  int alglib_solved = 0;
  double alglib_median_us = 0.0;
  /// ALGLIB's median solve time / ours, on the same QPs.
  double alglib_ratio = 0.0;
  /// Largest |objective(ours) - objective(ALGLIB)| / (1 + |objective(ALGLIB)|) on those QPs.
  double max_objective_gap = 0.0;
};

std::vector<StepBenchmarkRow> benchmarkSteps(const Trajectory& reference, const Corridor& corridor,
                                             const StepBenchmarkSettings& settings);

}  // namespace cmpcc::run
