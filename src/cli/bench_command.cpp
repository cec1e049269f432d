// `cmpcc bench`: times the controller step (projection, tubes, QP construction and solve) in
// the perfect-tracking loop at several horizons: wall clock and thread CPU time, optionally by
// stage (--profile).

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
  std::string scenario;
  std::string reference;
  std::string corridor;
  std::vector<int> horizons{10, 20, 40, 80, 160};
  int steps = 400;
  bool json = false;
  bool profile = false;
};

/// The track to time: a scenario's (its jerk bound too, undisturbed: the loop is perfect
/// tracking), files, or the built-in figure-eight lap.
struct Track {
  Trajectory reference;
  Corridor corridor;
  std::string label;
  double jerk_limit = 0.0;
};

Track loadTrack(const BenchOptions& options) {
  if (!options.scenario.empty()) {
    const scenario::Scenario flown = loadScenarioArgument(options.scenario);
    return {flown.reference, flown.corridor, "scenario " + flown.name, flown.jerk_limit};
  }
  if (!options.reference.empty()) {
    return {io::loadTrajectory(options.reference), io::loadCorridor(options.corridor),
            options.reference, 0.0};
  }
  return {scenario::figureEightReference(), scenario::figureEightCorridor(),
          "built-in figure-eight", 0.0};
}

int bench(const BenchOptions& options) {
  if (options.reference.empty() != options.corridor.empty()) {
    throw std::invalid_argument("--reference and --corridor go together");
  }
  if (!options.scenario.empty() && !options.reference.empty()) {
    throw std::invalid_argument("--scenario and --reference/--corridor exclude each other");
  }
  run::StepBenchmarkSettings settings;
  const Track track = loadTrack(options);
  if (track.jerk_limit > 0.0) settings.controller.mpc.jerk_limit.setConstant(track.jerk_limit);
  settings.horizons = options.horizons;
  settings.steps = options.steps;
  settings.profile = options.profile;
  const std::vector<run::StepBenchmarkRow> rows =
      run::benchmarkSteps(track.reference, track.corridor, settings);

  if (options.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const run::StepBenchmarkRow& row : rows) {
      out.push_back({{"N", row.horizon},
                     {"steps", row.steps},
                     {"median_us", row.step_us.median},
                     {"p90_us", row.step_us.p90},
                     {"p99_us", row.step_us.p99},
                     {"max_us", row.step_us.max},
                     {"cpu_median_us", row.step_cpu_us.median},
                     {"cpu_p90_us", row.step_cpu_us.p90},
                     {"cpu_p99_us", row.step_cpu_us.p99},
                     {"cpu_max_us", row.step_cpu_us.max},
                     {"solve_median_us", row.solve_us.median},
                     {"mean_iterations", row.mean_iterations},
                     {"fallbacks", row.fallbacks}});
      if (options.profile) {
        out.back()["profile_median_us"] = {{"projection", row.profile_median_us.projection_us},
                                           {"tubes", row.profile_median_us.tubes_us},
                                           {"qp_build", row.profile_median_us.qp_build_us},
                                           {"solve", row.profile_median_us.solve_us}};
      }
    }
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << "controller step (projection + tubes + QP build + solve), perfect tracking, "
            << track.label << "; wall clock, then thread CPU time (cpu_*), us\n";
  std::printf("%5s %9s %9s %9s %9s %9s %9s %9s %9s %9s %8s %8s\n", "N", "median_us", "p90_us",
              "p99_us", "max_us", "cpu_med", "cpu_p90", "cpu_p99", "cpu_max", "solve_us", "mean_it",
              "fallback");
  for (const run::StepBenchmarkRow& row : rows) {
    std::printf("%5d %9.1f %9.1f %9.1f %9.1f %9.1f %9.1f %9.1f %9.1f %9.1f %8.2f %8ld\n",
                row.horizon, row.step_us.median, row.step_us.p90, row.step_us.p99, row.step_us.max,
                row.step_cpu_us.median, row.step_cpu_us.p90, row.step_cpu_us.p99,
                row.step_cpu_us.max, row.solve_us.median, row.mean_iterations, row.fallbacks);
  }
  if (options.profile) {
    std::cout << "median wall time of the step's stages (us; StepProfile)\n";
    std::printf("%5s %12s %9s %10s %9s\n", "N", "projection", "tubes", "qp_build", "solve");
    for (const run::StepBenchmarkRow& row : rows) {
      const StepProfile& p = row.profile_median_us;
      std::printf("%5d %12.1f %9.1f %10.1f %9.1f\n", row.horizon, p.projection_us, p.tubes_us,
                  p.qp_build_us, p.solve_us);
    }
  }
  return 0;
}

}  // namespace

void addBenchCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* command = app.add_subcommand(
      "bench", "time the controller step at several horizons (perfect-tracking loop)");
  command->add_option(
      "--scenario", options->scenario,
      "time a scenario's track (built-in: " + builtinScenarioList() + ", or a file)");
  command->add_option("--reference", options->reference,
                      "reference trajectory file (default: the built-in figure-eight lap)");
  command->add_option("--corridor", options->corridor, "corridor file (with --reference)");
  command->add_option("--horizons", options->horizons, "horizons N to time")
      ->delimiter(',')
      ->check(validatedBy<MpcSettings, int>([](MpcSettings& s, int v) { s.horizon = v; }));
  command->add_option("--steps", options->steps, "planner steps per horizon")
      ->check(numberIn(40, 100000));
  command->add_flag("--json", options->json, "print the table as JSON");
  command->add_flag("--profile", options->profile,
                    "also the median time of projection, tube slicing, QP build and solve");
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
