#include "cmpcc/run/step_benchmark.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cmpcc/qp/standard_form.hpp"
#include "cmpcc/run/alglib_qp.hpp"
#include "cmpcc/run/perfect_tracking.hpp"

namespace cmpcc::run {

std::vector<StepBenchmarkRow> benchmarkSteps(const Trajectory& reference, const Corridor& corridor,
                                             const StepBenchmarkSettings& settings) {
  if (settings.steps <= settings.warmup_steps || settings.warmup_steps < 0 ||
      settings.alglib_samples < 0) {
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
    std::vector<double> alglib_us;
    std::vector<double> our_sampled_us;
    double iterations = 0.0;
    double gap = 0.0;
    const int timed = settings.steps - settings.warmup_steps;
    const int sample_every =
        settings.alglib_samples > 0 ? std::max(1, timed / settings.alglib_samples) : 0;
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
      const int index = step - settings.warmup_steps;
      if (sample_every > 0 && index % sample_every == 0 &&
          static_cast<int>(alglib_us.size()) < settings.alglib_samples &&
          report.source == PlanSource::solved) {
        const StandardFormQp qp = toStandardForm(c.lastQp());
        const AlglibResult reference_solution = solveWithAlglib(qp);
        if (!reference_solution.solved) return;
        alglib_us.push_back(reference_solution.solve_time_us);
        our_sampled_us.push_back(report.solver.solve_time_us);
        const double ours = qp.objective(stackSolution(c.lastQp(), c.lastSolution()));
        gap = std::max(gap, std::abs(ours - reference_solution.objective) /
                                (1.0 + std::abs(reference_solution.objective)));
      }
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
    row.alglib_solved = static_cast<int>(alglib_us.size());
    if (!alglib_us.empty()) {
      row.alglib_median_us = sim::percentiles(alglib_us).median;
      const double ours = sim::percentiles(our_sampled_us).median;
      row.alglib_ratio = ours > 0.0 ? row.alglib_median_us / ours : 0.0;
      row.max_objective_gap = gap;
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace cmpcc::run
