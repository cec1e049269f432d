#include "cmpcc/run/flight_request.hpp"

#include <filesystem>
#include <stdexcept>
#include <utility>

#include "cmpcc/io/corridor_file.hpp"
#include "cmpcc/io/trajectory_file.hpp"
#include "cmpcc/run/monte_carlo.hpp"
#include "cmpcc/run/resolve_flight_settings.hpp"
#include "cmpcc/run/scenario_argument.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"

namespace cmpcc::run {
namespace {

scenario::Scenario loadInputs(const FlightRequest& request) {
  if (!request.scenario.empty()) {
    if (!request.reference.empty() || !request.corridor.empty()) {
      throw std::invalid_argument("--scenario cannot be combined with --reference/--corridor");
    }
    return loadScenarioArgument(request.scenario);
  }
  if (request.reference.empty() != request.corridor.empty()) {
    throw std::invalid_argument("--reference and --corridor go together");
  }
  if (request.reference.empty()) {
    return scenario::builtinScenario(scenario::builtinScenarioNames().front());
  }
  // A reference and a corridor fly undisturbed unless a disturbance is given.
  return scenario::Scenario{std::filesystem::path(request.reference).stem().string(),
                            request.reference + " in " + request.corridor,
                            io::loadTrajectory(request.reference),
                            io::loadCorridor(request.corridor),
                            {},
                            1.0};
}

void applyDisturbanceOptions(const FlightRequest& request, sim::DisturbanceSpec& spec) {
  if (request.no_disturbance) spec = sim::DisturbanceSpec{};
  if (request.seed) spec.seed = *request.seed;
  if (request.wind) spec.constant_wind = *request.wind;
  if (request.hit) spec.impulses.push_back(*request.hit);
  if (request.gust) {
    sim::GustDisturbance gust;
    gust.intensity = *request.gust;
    spec.gusts.push_back(gust);
  }
  spec.validate();
}

FlightOverrides flightOverrides(const FlightRequest& request) {
  FlightOverrides overrides;
  overrides.laps = request.laps;
  overrides.duration = request.duration;
  overrides.apply_solve_latency = request.solve_latency;
  overrides.injected_latency = request.injected_latency;
  overrides.odometry_faults = request.odometry_faults;
  overrides.controller = request.controller;
  return overrides;
}

// Run I of a `cmpcc montecarlo` study: the same draw on the same settings, so the same flight.
MonteCarloDraw monteCarloReplayDraw(const FlightRequest& request,
                                    const scenario::Scenario& scenario,
                                    const sim::FlightSettings& undrawn) {
  if (!request.reference.empty()) {
    throw std::invalid_argument("--montecarlo-run needs --scenario (the study's scenario)");
  }
  const MonteCarloReplay& replay = *request.montecarlo;
  StudySpec spec;
  spec.seed = replay.seed;
  if (!replay.sweep.empty()) {
    if (replay.runs == 0) {
      throw std::invalid_argument(
          "--montecarlo-sweep needs --montecarlo-runs R (the study's --runs)");
    }
    spec.sweep = parseSweep(replay.sweep);
    spec.runs = replay.runs;
  } else {
    spec.runs = replay.runs > 0 ? replay.runs : replay.run + 1;
  }
  spec.ranges = scenario.montecarlo;
  spec.validate();
  return studyDraw(spec, replay.run, nominalFlightDuration(scenario.reference, undrawn));
}

}  // namespace

PreparedFlight prepareFlight(const FlightRequest& request) {
  return prepareFlight(request, loadInputs(request));
}

PreparedFlight prepareFlight(const FlightRequest& request, scenario::Scenario scenario) {
  applyDisturbanceOptions(request, scenario.disturbances);
  const FlightOverrides overrides = flightOverrides(request);
  sim::FlightSettings settings = resolveFlightSettings(scenario, overrides);
  std::optional<MonteCarloDraw> draw;
  if (request.montecarlo) {
    draw = monteCarloReplayDraw(request, scenario, settings);
    const DrawStep step{*draw, scenario.montecarlo};
    settings = resolveFlightSettings(scenario, overrides, &step);
  }
  settings.validate();
  return PreparedFlight{std::move(scenario), std::move(settings), request.controllers,
                        request.undisturbed_companion, draw};
}

bool isDisturbed(const sim::DisturbanceSpec& disturbances) {
  return !disturbances.impulses.empty() || !disturbances.fans.empty() ||
         !disturbances.gusts.empty() || disturbances.constant_wind.norm() > 0.0;
}

RunResult flyScenario(const PreparedFlight& flight, const ControllerProgress& progress) {
  const scenario::Scenario& scenario = flight.scenario;
  RunResult result;
  result.obstacles = flight.settings.obstacles;
  for (const sim::ControllerKind kind : flight.controllers) {
    sim::FlightSettings settings = flight.settings;
    settings.controller = kind;
    sim::FlightProgress controller_progress;
    if (progress) {
      controller_progress = [&progress, kind](double time, double end) {
        progress(kind, time, end);
      };
    }
    FlownController flown{
        sim::runFlight(scenario.reference, scenario.corridor, settings, controller_progress), {}};
    flown.metrics = sim::computeMetrics(flown.log);
    result.flights.push_back(std::move(flown));
  }
  if (isDisturbed(scenario.disturbances) && flight.undisturbed_companion &&
      !flight.controllers.empty() && flight.controllers.front() == sim::ControllerKind::cmpcc) {
    sim::FlightSettings calm = flight.settings;
    calm.controller = sim::ControllerKind::cmpcc;
    calm.simulator.disturbances = sim::DisturbanceSpec{};
    calm.plan_snapshot_every = 0;
    result.undisturbed_cmpcc = sim::runFlight(scenario.reference, scenario.corridor, calm).ticks;
  }
  return result;
}

}  // namespace cmpcc::run
