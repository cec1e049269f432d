// `cmpcc bench`: times the controller step (projection, tubes, QP construction and solve) in
// the perfect-tracking loop at several horizons, with ALGLIB on a sample of the same QPs.

#include <algorithm>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cmpcc/io/corridor_file.hpp"
#include "cmpcc/io/trajectory_file.hpp"
#include "cmpcc/mpc/mpc_settings.hpp"
#include "cmpcc/run/step_benchmark.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "commands.hpp"
#include "option_checks.hpp"

namespace cmpcc::cli {
namespace {

struct BenchOptions {
  std::string reference;
  std::string corridor;
  std::vector<int> horizons{10, 20, 40, 80, 160};
  int steps = 400;
  int alglib_samples = 10;
  bool json = false;
};

int bench(const BenchOptions& options) {
  if (options.reference.empty() != options.corridor.empty()) {
    throw std::invalid_argument("--reference and --corridor go together");
  }
  const bool builtin = options.reference.empty();
  const Trajectory reference =
      builtin ? scenario::figureEightReference() : io::loadTrajectory(options.reference);
  const Corridor corridor =
      builtin ? scenario::figureEightCorridor() : io::loadCorridor(options.corridor);
  run::StepBenchmarkSettings settings;
  settings.horizons = options.horizons;
  settings.steps = options.steps;
  settings.alglib_samples = options.alglib_samples;
  const std::vector<run::StepBenchmarkRow> rows =
      run::benchmarkSteps(reference, corridor, settings);

  if (options.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const run::StepBenchmarkRow& row : rows) {
      out.push_back({{"N", row.horizon},
                     {"steps", row.steps},
                     {"median_us", row.step_us.median},
                     {"p90_us", row.step_us.p90},
                     {"p99_us", row.step_us.p99},
                     {"max_us", row.step_us.max},
                     {"solve_median_us", row.solve_us.median},
                     {"mean_iterations", row.mean_iterations},
                     {"fallbacks", row.fallbacks},
                     {"alglib_samples", row.alglib_solved},
                     {"alglib_median_us", row.alglib_median_us},
                     {"alglib_ratio", row.alglib_ratio},
                     {"max_objective_gap", row.max_objective_gap}});
    }
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << "controller step (projection + tubes + QP build + solve), perfect tracking, "
            << (builtin ? "built-in figure-eight" : options.reference) << "\n";
  std::printf("%6s %10s %10s %10s %10s %10s %9s %9s %12s %9s\n", "N", "median_us", "p90_us",
              "p99_us", "max_us", "solve_us", "mean_it", "fallback", "alglib_us", "ratio");
  for (const run::StepBenchmarkRow& row : rows) {
    std::printf("%6d %10.1f %10.1f %10.1f %10.1f %10.1f %9.2f %9ld %12.1f %9.1f\n", row.horizon,
                row.step_us.median, row.step_us.p90, row.step_us.p99, row.step_us.max,
                row.solve_us.median, row.mean_iterations, row.fallbacks, row.alglib_median_us,
                row.alglib_ratio);
  }
  std::cout << "ratio = ALGLIB sparse IPM median solve time / ours, same QPs ("
            << options.alglib_samples << " per N); largest relative objective gap: ";
  double gap = 0.0;
  for (const run::StepBenchmarkRow& row : rows) gap = std::max(gap, row.max_objective_gap);
  std::cout << gap << "\n";
  return 0;
}

}  // namespace

void addBenchCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* command = app.add_subcommand(
      "bench", "time the controller step at several horizons (perfect-tracking loop)");
  command->add_option("--reference", options->reference, "reference trajectory file");
  command->add_option("--corridor", options->corridor, "corridor file");
  command->add_option("--horizons", options->horizons, "horizons N to time")
      ->delimiter(',')
      ->check(validatedBy<MpcSettings, int>([](MpcSettings& s, int v) { s.horizon = v; }));
  command->add_option("--steps", options->steps, "planner steps per horizon")
      ->check(numberIn(40, 100000));
  command
      ->add_option("--alglib-samples", options->alglib_samples,
                   "QPs per horizon also solved by ALGLIB (0: none)")
      ->check(numberIn(0, 1000));
  command->add_flag("--json", options->json, "print the table as JSON");
  command->callback([options, &exit_code] {
    try {
      exit_code = bench(*options);
    } catch (const std::exception& error) {
      std::cerr << "cmpcc bench: error: " << error.what() << "\n";
      exit_code = 2;
    }
  });
}

}  // namespace cmpcc::cli
