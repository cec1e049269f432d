// `cmpcc fly`: parses the options into a run::FlightRequest, flies it (run::flyScenario: CMPCC
// and the tracking-only baseline on a scenario under its disturbances), prints the metrics side
// by side and writes the run's files (docs/run-output.md) into an output folder.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cmpcc/run/flight_bag.hpp"
#include "cmpcc/run/flight_request.hpp"
#include "cmpcc/run/metrics_table.hpp"
#include "cmpcc/run/monte_carlo_draw.hpp"
#include "cmpcc/run/run_output.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "commands.hpp"
#include "controller_flags.hpp"
#include "option_checks.hpp"

namespace cmpcc::cli {
namespace {

struct FlyOptions {
  std::string reference;
  std::string corridor;
  std::string scenario;
  std::string controller = "both";
  double duration = 0.0;
  double laps = 0.0;
  std::uint64_t seed = 1;
  bool seed_given = false;
  ControllerFlags controller_flags;
  bool solve_latency = false;
  double injected_latency = 0.0;
  std::vector<std::string> odometry_faults;
  std::string out;
  std::string bag;
  std::string wind;
  std::string hit;
  double gust = -1.0;
  bool no_disturbance = false;
  bool no_undisturbed = false;
  std::int64_t montecarlo_run = -1;
  std::uint64_t montecarlo_seed = 1;
  std::uint64_t montecarlo_runs = 0;
  std::string montecarlo_sweep;
};

std::vector<double> parseNumbers(const std::string& text, std::size_t count, const char* option) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    double value = 0.0;
    if (parseNumber(item, value) != NumberParse::ok) {
      throw std::invalid_argument(std::string(option) + ": '" + item + "' is not a number (in '" +
                                  text + "')");
    }
    values.push_back(value);
  }
  if (values.size() != count) {
    throw std::invalid_argument(std::string(option) + ": expected " + std::to_string(count) +
                                " comma-separated numbers, got '" + text + "'");
  }
  return values;
}

void applyWind(const std::string& text, sim::DisturbanceSpec& spec) {
  const std::vector<double> v = parseNumbers(text, 3, "--wind");
  spec.constant_wind = Eigen::Vector3d(v[0], v[1], v[2]);
}

void applyHit(const std::string& text, sim::DisturbanceSpec& spec) {
  const std::vector<double> v = parseNumbers(text, 5, "--hit");
  sim::ImpulseDisturbance impulse;
  impulse.start_time = v[0];
  impulse.force = Eigen::Vector3d(v[1], v[2], v[3]);
  impulse.duration = v[4];
  spec.impulses.push_back(impulse);
}

// A disturbance option (a list of numbers): parsed by `apply` into an empty DisturbanceSpec and
// checked by its validate(), so that the ranges are the simulator's.
CLI::Validator disturbanceOption(
    std::function<void(const std::string&, sim::DisturbanceSpec&)> apply) {
  return CLI::Validator(
      [apply](std::string& text) -> std::string {
        sim::DisturbanceSpec spec;
        try {
          apply(text, spec);
          spec.validate();
        } catch (const std::invalid_argument& error) {
          return "value '" + text + "' rejected: " + error.what();
        }
        return {};
      },
      "");
}

std::string defaultOutputDirectory() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &local);
  std::string base = std::string("runs/fly-") + stamp;
  std::string candidate = base;
  for (int suffix = 2; std::filesystem::exists(candidate); ++suffix) {
    candidate = base + "-" + std::to_string(suffix);
  }
  return candidate;
}

void printTable(const run::RunResult& result) { std::cout << run::metricsTable(result); }

sim::OdometryFault parseOdometryFault(const std::string& text) {
  const std::size_t comma = text.find(',');
  if (comma == std::string::npos) {
    throw std::invalid_argument("--odometry-fault: expected kind,start,duration, got '" + text +
                                "'");
  }
  const std::vector<double> times = parseNumbers(text.substr(comma + 1), 2, "--odometry-fault");
  sim::OdometryFault fault;
  try {
    fault.kind = sim::odometryFaultKindFrom(text.substr(0, comma));
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string("--odometry-fault: ") + error.what());
  }
  fault.start_time = times[0];
  fault.duration = times[1];
  return fault;
}

// The options as a run::FlightRequest: an option left at its sentinel (negative, 0 or empty) is
// not set, so the scenario's value stays.
run::FlightRequest flightRequest(const FlyOptions& options) {
  run::FlightRequest request;
  request.scenario = options.scenario;
  request.reference = options.reference;
  request.corridor = options.corridor;
  request.controllers.clear();
  if (options.controller == "cmpcc" || options.controller == "both") {
    request.controllers.push_back(sim::ControllerKind::cmpcc);
  }
  if (options.controller == "tracking" || options.controller == "both") {
    request.controllers.push_back(sim::ControllerKind::tracking);
  }
  request.laps = options.laps;
  request.duration = options.duration;
  request.no_disturbance = options.no_disturbance;
  if (options.seed_given) request.seed = options.seed;
  sim::DisturbanceSpec parsed;
  if (!options.wind.empty()) {
    applyWind(options.wind, parsed);
    request.wind = parsed.constant_wind;
  }
  if (!options.hit.empty()) {
    applyHit(options.hit, parsed);
    request.hit = parsed.impulses.back();
  }
  if (options.gust >= 0.0) request.gust = options.gust;
  request.controller = controllerOptionsFrom(options.controller_flags);
  request.solve_latency = options.solve_latency;
  request.injected_latency = options.injected_latency;
  for (const std::string& text : options.odometry_faults) {
    request.odometry_faults.push_back(parseOdometryFault(text));
  }
  if (options.montecarlo_run >= 0) {
    run::MonteCarloReplay replay;
    replay.seed = options.montecarlo_seed;
    replay.run = static_cast<std::uint64_t>(options.montecarlo_run);
    replay.runs = options.montecarlo_runs;
    replay.sweep = options.montecarlo_sweep;
    request.montecarlo = replay;
  }
  request.undisturbed_companion = !options.no_undisturbed;
  return request;
}

// Where --bag goes, checked before the flight so that a bad path costs no flight and leaves
// nothing behind. A bag in the --out folder itself is written into it with the run's files
// (the folder need not exist yet); elsewhere its folder must exist and be writable.
struct BagTarget {
  std::filesystem::path path;
  bool in_run_folder = false;
};

BagTarget bagTarget(const std::string& bag, const std::string& out) {
  namespace fs = std::filesystem;
  const auto fail = [&](const std::string& why) {
    return std::invalid_argument("--bag '" + bag + "': " + why);
  };
  if (bag.empty()) throw fail("empty path");
  BagTarget target;
  target.path = fs::path(bag).lexically_normal();
  if (target.path.filename().empty() || target.path.filename() == "." ||
      target.path.filename() == ".." || fs::is_directory(target.path)) {
    throw fail("is a folder, not a file");
  }
  fs::path folder = target.path.parent_path();
  if (folder.empty()) folder = ".";
  fs::path run_folder = fs::path(out).lexically_normal();
  if (run_folder.filename().empty()) run_folder = run_folder.parent_path();
  if (folder == run_folder) {
    target.in_run_folder = true;
    return target;
  }
  if (!fs::exists(folder)) throw fail("folder '" + folder.string() + "' does not exist");
  if (!fs::is_directory(folder)) throw fail("'" + folder.string() + "' is not a folder");
  if (::access(folder.c_str(), W_OK) != 0) {
    throw fail("cannot write in folder '" + folder.string() + "'");
  }
  return target;
}

int fly(const FlyOptions& options) {
  const run::PreparedFlight flight = run::prepareFlight(flightRequest(options));
  if (flight.montecarlo_draw) {
    std::cout << "montecarlo run " << options.montecarlo_run << " (seed " << options.montecarlo_seed
              << "): " << run::drawJson(*flight.montecarlo_draw).dump() << "\n";
  }
  const std::string out = options.out.empty() ? defaultOutputDirectory() : options.out;
  BagTarget bag;
  if (!options.bag.empty()) bag = bagTarget(options.bag, out);

  run::ControllerProgress progress;
  if (isatty(STDOUT_FILENO) != 0) {
    progress = [](sim::ControllerKind kind, double time, double end) {
      std::fprintf(stdout, "\rflying %-8s %6.1f s (at most %.0f s)", sim::toString(kind), time,
                   end);
      std::fflush(stdout);
    };
  }
  const run::RunResult result = run::flyScenario(flight, progress);
  if (progress) std::fprintf(stdout, "\r%60s\r", "");

  const scenario::Scenario& scenario = flight.scenario;
  std::cout << "scenario: " << scenario.name;
  if (!scenario.description.empty()) std::cout << " (" << scenario.description << ")";
  std::cout << "\n\n";
  printTable(result);
  run::ExtraRunFiles extra;
  if (!options.bag.empty()) {
    // The CMPCC flight (flown first when it is flown at all), else the baseline's.
    run::FlightBagInput input;
    input.reference = &scenario.reference;
    input.corridor = &scenario.corridor;
    input.log = &result.flights.front().log;
    input.plan_dt = flight.settings.cmpcc.mpc.dt;
    input.position_gain = flight.settings.simulator.controller.position_gain;
    input.velocity_gain = flight.settings.simulator.controller.velocity_gain;
    extra = [&bag, input](const std::filesystem::path& folder) {
      run::writeFlightBagFile(bag.in_run_folder ? folder / bag.path.filename() : bag.path, input);
    };
  }
  const std::string report = run::writeRunDirectory(out, scenario, result, extra);
  std::cout << "\noutput: " << out << "\nreport: " << report << "\n";
  if (!options.bag.empty()) std::cout << "bag: " << bag.path.string() << "\n";
  return 0;
}

}  // namespace

void addFlyCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<FlyOptions>();
  CLI::App* command = app.add_subcommand(
      "fly", "fly CMPCC and the tracking baseline in the simulator and compare them");
  command->add_option("--reference", options->reference, "reference trajectory file (.yaml, .csv)");
  command->add_option("--corridor", options->corridor,
                      "corridor file (cmpcc YAML or the authors' corridor.yaml)");
  command->add_option("--scenario", options->scenario,
                      "a built-in scenario name (" + builtinScenarioList() + "; default " +
                          scenario::builtinScenarioNames().front() +
                          ") or a scenario file (a world + path scenario is planned first)");
  command->add_option("--controller", options->controller, "cmpcc, tracking or both")
      ->check(CLI::IsMember({"cmpcc", "tracking", "both"}));
  command->add_option("--duration", options->duration, "fly exactly this long (s, at most 3600)")
      ->check(validatedBy<sim::FlightSettings, double>(
          [](sim::FlightSettings& s, double v) { s.duration = v; }));
  command->add_option("--laps", options->laps, "laps of a closed reference (at most 100)")
      ->check(validatedBy<sim::FlightSettings, double>(
          [](sim::FlightSettings& s, double v) { s.laps = v; }));
  command->add_option("--seed", options->seed, "seed of the random disturbances")
      ->check(numberIn<std::uint64_t>(0, std::numeric_limits<std::uint64_t>::max()))
      ->each([options](const std::string&) { options->seed_given = true; });
  addControllerFlags(*command, options->controller_flags);
  command->add_flag("--solve-latency", options->solve_latency,
                    "a plan is usable only after its measured solve time (not reproducible)");
  command
      ->add_option("--injected-latency", options->injected_latency,
                   "every plan is usable this long (s) after its step, reproducibly; the planner "
                   "skips the steps that fall due meanwhile")
      ->check(CLI::NonNegativeNumber);
  command
      ->add_option("--odometry-fault", options->odometry_faults,
                   "what the planner receives from the odometry, kind,start,duration (kind "
                   "nan, inf, dropout or frozen; s; duration 0: one planner step); repeatable")
      ->take_all();
  command->add_option("--out", options->out, "output folder (default: a new one under runs/)");
  command->add_option("--bag", options->bag,
                      "also write the flight as a ROS 1 bag (format 2.0) to this file: the CMPCC "
                      "flight (with --controller both too), the baseline's with --controller "
                      "tracking; docs/run-output.md");
  command->add_option("--wind", options->wind, "constant wind vx,vy,vz (m/s)")
      ->check(disturbanceOption(
          [](const std::string& text, sim::DisturbanceSpec& spec) { applyWind(text, spec); }));
  command->add_option("--hit", options->hit, "an impulse t,fx,fy,fz,duration (s, N, s)")
      ->check(disturbanceOption(
          [](const std::string& text, sim::DisturbanceSpec& spec) { applyHit(text, spec); }));
  command->add_option("--gust", options->gust, "gust intensity (m/s)")
      ->check(validatedBy<sim::DisturbanceSpec, double>([](sim::DisturbanceSpec& s, double v) {
        s.gusts.push_back(sim::GustDisturbance{});
        s.gusts.back().intensity = v;
      }));
  command->add_flag("--no-disturbance", options->no_disturbance,
                    "drop the scenario's disturbances (options given here still apply)");
  command->add_flag("--no-undisturbed", options->no_undisturbed,
                    "skip the undisturbed CMPCC flight for the report's time profile");
  command
      ->add_option("--montecarlo-run", options->montecarlo_run,
                   "fly run I of a cmpcc montecarlo study (its draw on top of the scenario)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--montecarlo-seed", options->montecarlo_seed,
                      "the study's --seed (default 1)");
  command
      ->add_option("--montecarlo-runs", options->montecarlo_runs,
                   "the study's --runs (needed with --montecarlo-sweep)")
      ->check(CLI::PositiveNumber);
  command->add_option("--montecarlo-sweep", options->montecarlo_sweep,
                      "the study's --sweep NAME:MIN:MAX:STEPS");
  command->callback([options, &exit_code] {
    try {
      exit_code = fly(*options);
    } catch (const std::exception& error) {
      std::cerr << "cmpcc fly: error: " << error.what() << "\n";
      exit_code = 2;
    }
  });
}

}  // namespace cmpcc::cli
