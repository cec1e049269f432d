// `cmpcc montecarlo`: a Monte Carlo study of CMPCC against the tracking baseline on random
// draws of the scenario's disturbance ranges (run::runStudy), and `cmpcc merge`, which joins the
// shards of one study (docs/run-output.md "Monte Carlo study").

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cmpcc/run/study_files.hpp"
#include "cmpcc/run/study_merge.hpp"
#include "cmpcc/run/study_runner.hpp"
#include "cmpcc/run/study_summary.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "commands.hpp"
#include "controller_flags.hpp"

namespace cmpcc::cli {
namespace {

std::atomic<bool> interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");

void onInterrupt(int) {
  interrupted.store(true);
  // A second Ctrl-C ends the process at once.
  signal(SIGINT, SIG_DFL);
}

struct MonteCarloOptions {
  std::string scenario;
  std::uint64_t runs = 0;
  std::uint64_t seed = 1;
  unsigned jobs = 0;
  std::string shard;
  std::string sweep;
  double laps = 0.0;
  double duration = 0.0;
  ControllerFlags controller_flags;
  std::string out;
};

std::string minutesSeconds(double seconds) {
  const long total = static_cast<long>(seconds + 0.5);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%ld:%02ld", total / 60, total % 60);
  return buffer;
}

// A bar with rate and ETA on a terminal; a plain line per 10 % otherwise (logs, job arrays).
class ProgressPrinter {
 public:
  ProgressPrinter() : terminal_(isatty(STDERR_FILENO) != 0) {}

  void operator()(const run::StudyProgress& progress) {
    const double rate = progress.elapsed_s > 0.0 ? progress.done / progress.elapsed_s : 0.0;
    const double eta = rate > 0.0 ? (progress.total - progress.done) / rate : 0.0;
    if (terminal_) {
      constexpr int kWidth = 30;
      const int filled =
          static_cast<int>(kWidth * progress.done / std::max<std::uint64_t>(1, progress.total));
      std::fprintf(
          stderr, "\r[%s%s] %llu/%llu runs  %.2f runs/s  ETA %s ", std::string(filled, '#').c_str(),
          std::string(kWidth - filled, '.').c_str(), static_cast<unsigned long long>(progress.done),
          static_cast<unsigned long long>(progress.total), rate, minutesSeconds(eta).c_str());
      if (progress.done == progress.total) std::fprintf(stderr, "\n");
      std::fflush(stderr);
      return;
    }
    const std::uint64_t decile = 10 * progress.done / std::max<std::uint64_t>(1, progress.total);
    if (decile > printed_decile_) {
      printed_decile_ = decile;
      std::fprintf(stderr, "montecarlo: %llu/%llu runs (%llu %%), %.2f runs/s, ETA %s\n",
                   static_cast<unsigned long long>(progress.done),
                   static_cast<unsigned long long>(progress.total),
                   static_cast<unsigned long long>(10 * decile), rate, minutesSeconds(eta).c_str());
      std::fflush(stderr);
    }
  }

  void finishLine() const {
    if (terminal_) std::fprintf(stderr, "\n");
  }

 private:
  bool terminal_;
  std::uint64_t printed_decile_ = 0;
};

void printResult(const run::StudyResult& result, const std::string& report) {
  const nlohmann::json summary = run::studySummary(result);
  const nlohmann::json timing = run::studyTiming(result);
  std::cout << "scenario: " << result.spec.scenario_name << ", seed " << result.spec.seed << ", "
            << summary["runs_done"].get<std::uint64_t>() << " of "
            << summary["runs_planned"].get<std::uint64_t>() << " runs"
            << (result.complete ? "" : " (interrupted: partial result)") << "\n";
  if (!result.spec.controller.empty()) {
    std::cout << "controller options: " << run::controllerArgumentsText(result.spec.controller)
              << "\n";
  }
  // A rate (success, or collision-free in a study of a world) and its Wilson interval.
  const auto printRate = [](const char* controller, const char* what, const nlohmann::json& rate) {
    char line[256];
    std::snprintf(
        line, sizeof line, "  %-9s %s %llu/%llu = %5.1f %%  (95 %% Wilson %.1f .. %.1f %%)",
        controller, what, static_cast<unsigned long long>(rate["successes"].get<std::uint64_t>()),
        static_cast<unsigned long long>(rate["runs"].get<std::uint64_t>()),
        rate["success_rate"].is_number() ? 100.0 * rate["success_rate"].get<double>() : 0.0,
        100.0 * rate["wilson_95"][0].get<double>(), 100.0 * rate["wilson_95"][1].get<double>());
    std::cout << line << "\n";
  };
  for (const char* controller : {"cmpcc", "tracking"}) {
    const nlohmann::json& c = summary["controllers"][controller];
    printRate(controller, "success", c);
    if (c.contains("collision_free")) printRate(controller, "collision-free", c["collision_free"]);
  }
  if (!summary["sweep"].is_null()) {
    const nlohmann::json& sweep = summary["sweep"];
    const auto printLargest = [&sweep](const char* controller, const char* what,
                                       const nlohmann::json& largest) {
      const auto text = [&](const char* key) {
        return largest[key].is_null()
                   ? std::string("none")
                   : largest[key].dump() + " " + sweep["unit"].get<std::string>();
      };
      std::cout << "  " << controller << ": " << what << " >= 95 % up to "
                << sweep["quantity"].get<std::string>() << " " << text("point_estimate")
                << " (point estimate), " << text("lower_bound") << " (Wilson lower bound)\n";
    };
    for (const char* controller : {"cmpcc", "tracking"}) {
      const nlohmann::json& largest = sweep["largest_95"][controller];
      printLargest(controller, "success", largest);
      if (largest.contains("collision_free")) {
        printLargest(controller, "collision-free", largest["collision_free"]);
      }
    }
  }
  char line[128];
  std::snprintf(line, sizeof line, "wall time %.1f s, %.2f runs/s on %u threads",
                result.wall_time_s, timing["runs_per_second"].get<double>(), result.jobs);
  std::cout << (result.merged_shards > 0
                    ? std::string("merged ") + std::to_string(result.merged_shards) + " shards"
                    : std::string(line))
            << "\nreport: " << report << "\n";
}

int monteCarlo(const MonteCarloOptions& options) {
  run::StudySpec spec;
  spec.scenario_argument =
      options.scenario.empty() ? scenario::builtinScenarioNames().front() : options.scenario;
  spec.seed = options.seed;
  spec.runs = options.runs;
  if (!options.shard.empty()) spec.shard = run::parseShard(options.shard);
  if (!options.sweep.empty()) spec.sweep = run::parseSweep(options.sweep);
  spec.laps = options.laps;
  spec.duration = options.duration;
  spec.controller = controllerOptionsFrom(options.controller_flags);
  spec.validate();
  const scenario::Scenario scenario = loadScenarioArgument(spec.scenario_argument);
  spec.scenario_name = scenario.name;
  spec.ranges = scenario.montecarlo;

  ProgressPrinter printer;
  run::StudyOptions study;
  study.jobs = options.jobs;
  study.cancel = &interrupted;
  study.progress = [&printer](const run::StudyProgress& progress) { printer(progress); };
  interrupted.store(false);
  struct sigaction action {};
  struct sigaction previous {};
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &previous);
  run::StudyResult result;
  try {
    result = run::runStudy(scenario, spec, study);
  } catch (...) {
    sigaction(SIGINT, &previous, nullptr);
    throw;
  }
  sigaction(SIGINT, &previous, nullptr);
  if (!result.complete) printer.finishLine();
  const std::string report = run::writeStudyDirectory(options.out, result);
  printResult(result, report);
  // 128 + SIGINT, as a shell reports an interrupted command.
  return result.complete ? 0 : 130;
}

}  // namespace

void addMonteCarloCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<MonteCarloOptions>();
  CLI::App* command = app.add_subcommand(
      "montecarlo", "Monte Carlo study: CMPCC and the tracking baseline on the same random draws");
  command->add_option("--scenario", options->scenario,
                      "a built-in scenario name (" + builtinScenarioList() +
                          ") or a scenario file; its montecarlo: section gives the ranges");
  command->add_option("--runs", options->runs, "R: runs per controller (per sweep step)")
      ->required()
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{10000000}));
  command->add_option("--seed", options->seed, "seed of the study (default 1)");
  command->add_option("--jobs", options->jobs, "worker threads (default: the number of cores)")
      ->check(CLI::Range(1u, 4096u));
  command->add_option("--shard", options->shard,
                      "I/N: run only the indices i with i % N == I (0-based), for job arrays");
  command->add_option("--sweep", options->sweep,
                      "NAME:MIN:MAX:STEPS: hold one magnitude at STEPS values (hit, wind, gust, "
                      "position-noise, velocity-noise, delay, mass, drag, motor, offset)");
  command
      ->add_option("--laps", options->laps, "laps of a closed reference (default: the scenario's)")
      ->check(CLI::PositiveNumber);
  command->add_option("--duration", options->duration, "fly each run exactly this long (s)")
      ->check(CLI::PositiveNumber);
  // The controller options of `cmpcc fly`: every run of the study flies CMPCC with them (the
  // tracking baseline has none), and each run's replay command repeats them.
  addControllerFlags(*command, options->controller_flags);
  command->add_option("--out", options->out, "output folder")->required();
  command->callback([options, &exit_code] {
    try {
      exit_code = monteCarlo(*options);
    } catch (const std::exception& error) {
      std::cerr << "cmpcc montecarlo: error: " << error.what() << "\n";
      exit_code = 2;
    }
  });
}

void addMergeCommand(CLI::App& app, int& exit_code) {
  auto out = std::make_shared<std::string>();
  auto shards = std::make_shared<std::vector<std::string>>();
  CLI::App* command =
      app.add_subcommand("merge", "join the shard folders of one cmpcc montecarlo study into one");
  command->add_option("--out", *out, "output folder")->required();
  command->add_option("shards", *shards, "the shards' output folders")->required();
  command->callback([out, shards, &exit_code] {
    try {
      const run::StudyResult merged = run::mergeStudies(*shards);
      const std::string report = run::writeStudyDirectory(*out, merged);
      printResult(merged, report);
      exit_code = 0;
    } catch (const std::exception& error) {
      std::cerr << "cmpcc merge: error: " << error.what() << "\n";
      exit_code = 2;
    }
  });
}

}  // namespace cmpcc::cli
