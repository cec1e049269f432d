#include "cmpcc/run/step_benchmark.hpp"

#include <stdexcept>
#include <string>

#include "cmpcc/run/perfect_tracking.hpp"

namespace cmpcc::run {

std::vector<StepBenchmarkRow> benchmarkSteps(const Trajectory& reference, const Corridor& corridor,
                                             const StepBenchmarkSettings& settings) {
  if (settings.steps <= settings.warmup_steps || settings.warmup_steps < 0) {
    throw std::invalid_argument("benchmarkSteps: steps (" + std::to_string(settings.steps) +
                                ") must exceed warmup_steps (" +
                                std::to_string(settings.warmup_steps) + ") >= 0");
  }
  std::vector<StepBenchmarkRow> rows;
  for (const int horizon : settings.horizons) {
    ControllerSettings controller = settings.controller;
    controller.mpc.horizon = horizon;
    std::vector<double> step_us;
    std::vector<double> step_cpu_us;
    std::vector<double> solve_us;
    std::vector<double> projection_us, tubes_us, qp_build_us, stage_solve_us;
    StepProfile profile;
    double iterations = 0.0;
    const int timed = settings.steps - settings.warmup_steps;
    for (std::vector<double>* samples : {&step_us, &step_cpu_us, &solve_us, &projection_us,
                                         &tubes_us, &qp_build_us, &stage_solve_us}) {
      samples->reserve(static_cast<std::size_t>(timed));
    }
    const auto observe = [&](int step, const CmpccController& c, double cpu_us) {
      if (step < settings.warmup_steps) return;
      const StepReport& report = c.lastStep();
      step_us.push_back(report.step_time_us);
      step_cpu_us.push_back(cpu_us);
      solve_us.push_back(report.solver.solve_time_us);
      if (settings.profile) {
        projection_us.push_back(profile.projection_us);
        tubes_us.push_back(profile.tubes_us);
        qp_build_us.push_back(profile.qp_build_us);
        stage_solve_us.push_back(profile.solve_us);
      }
      iterations += report.solver.iterations;
    };
    const ControllerStatistics statistics =
        perfectTrackingLoop(reference, corridor, controller, settings.steps, observe,
                            settings.profile ? &profile : nullptr);
    StepBenchmarkRow row;
    row.horizon = horizon;
    row.steps = timed;
    row.step_us = sim::percentiles(step_us);
    row.step_cpu_us = sim::percentiles(step_cpu_us);
    if (settings.profile) {
      row.profile_median_us.projection_us = sim::percentiles(projection_us).median;
      row.profile_median_us.tubes_us = sim::percentiles(tubes_us).median;
      row.profile_median_us.qp_build_us = sim::percentiles(qp_build_us).median;
      row.profile_median_us.solve_us = sim::percentiles(stage_solve_us).median;
    }
    row.solve_us = sim::percentiles(solve_us);
    row.mean_iterations = iterations / timed;
    row.fallbacks = static_cast<long>(statistics.fallbacks);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace cmpcc::run
