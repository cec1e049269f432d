#pragma once
/// @file
/// One flight of a scenario as `cmpcc fly` and the Python package's `cmpcc.fly` run it: what is
/// asked for (FlightRequest: the scenario, the controllers, and every option that changes the
/// scenario's settings), the settings that follow from it (prepareFlight), and the flights
/// themselves (flyScenario: each controller, its metrics, and the undisturbed CMPCC companion
/// flight of a disturbed scenario). Writing the files is separate (run::writeRunDirectory).

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cmpcc/run/controller_options.hpp"
#include "cmpcc/run/monte_carlo_draw.hpp"
#include "cmpcc/run/run_result.hpp"
#include "cmpcc/scenario/scenario.hpp"
#include "cmpcc/sim/disturbance.hpp"
#include "cmpcc/sim/flight_faults.hpp"
#include "cmpcc/sim/flight_run.hpp"

namespace cmpcc::run {

/// Fly run `run` of a `cmpcc montecarlo` study: its draw on top of the scenario (the replay
/// command of runs.jsonl).
struct MonteCarloReplay {
  std::uint64_t seed = 1;  ///< the study's seed
  std::uint64_t run = 0;   ///< the run's index
  /// The study's runs; needed with a sweep (0: run + 1).
  std::uint64_t runs = 0;
  /// The study's sweep NAME:MIN:MAX:STEPS (empty: none).
  std::string sweep;
};

/// What to fly. An unset option leaves the scenario's value (the documented defaults of
/// MpcSettings, ControllerSettings and sim::FlightSettings unless the scenario states its own).
struct FlightRequest {
  /// A built-in scenario name or a scenario file; empty: `reference` and `corridor`, or the
  /// first built-in scenario when those are empty too.
  std::string scenario;
  /// A reference trajectory file and a corridor file (flown undisturbed unless a disturbance
  /// option is given).
  std::string reference;
  std::string corridor;
  /// Flown in this order; the companion flight needs CMPCC first.
  std::vector<sim::ControllerKind> controllers = {sim::ControllerKind::cmpcc,
                                                  sim::ControllerKind::tracking};
  double laps = 0.0;      ///< > 0: laps of a closed reference instead of the scenario's
  double duration = 0.0;  ///< > 0: fly exactly this long (s)

  /// Disturbances: `no_disturbance` drops the scenario's, then the options below are added.
  bool no_disturbance = false;
  std::optional<std::uint64_t> seed;  ///< seed of the random disturbances
  std::optional<Eigen::Vector3d> wind;
  std::optional<sim::ImpulseDisturbance> hit;
  std::optional<double> gust;  ///< gust intensity (m/s)

  /// Controller settings (MpcSettings, ControllerSettings).
  ControllerOptions controller;

  /// Timing and faults (sim::FlightSettings, sim::FlightFaults; run::FlightOverrides).
  bool solve_latency = false;
  double injected_latency = 0.0;  ///< > 0: instead of the scenario's faults.solve_latency
  std::vector<sim::OdometryFault> odometry_faults;

  std::optional<MonteCarloReplay> montecarlo;
  /// Also fly CMPCC undisturbed when the scenario is disturbed and CMPCC flies first.
  bool undisturbed_companion = true;
};

/// A request resolved: the scenario (loaded, its disturbances changed by the options) and the
/// validated settings every controller flies with.
struct PreparedFlight {
  scenario::Scenario scenario;
  sim::FlightSettings settings;
  std::vector<sim::ControllerKind> controllers;
  bool undisturbed_companion = true;
  /// Set for a Monte Carlo replay: the run's draw (applied to `settings`).
  std::optional<MonteCarloDraw> montecarlo_draw;
};

/// Loads the inputs and resolves the settings (resolveFlightSettings: the scenario's, the options,
/// a replay's draw). Throws std::invalid_argument naming the option or
/// the field (settings' validate()), io::LoadError naming the file.
PreparedFlight prepareFlight(const FlightRequest& request);
/// As above on a scenario loaded before (request.scenario, .reference and .corridor are not
/// read): a caller flying one scenario many times loads (and plans) it once.
PreparedFlight prepareFlight(const FlightRequest& request, scenario::Scenario scenario);

/// Any disturbance at all (impulse, fan, gust or constant wind).
bool isDisturbed(const sim::DisturbanceSpec& disturbances);

/// Called about once per simulated second of each flight: the controller, the simulated time
/// and the planned end (s). An exception thrown here ends the flight and propagates.
using ControllerProgress =
    std::function<void(sim::ControllerKind controller, double time, double end_time)>;

/// Flies every controller of `flight` (each from the same settings), computes its metrics, and
/// the undisturbed CMPCC companion flight when the scenario is disturbed.
RunResult flyScenario(const PreparedFlight& flight, const ControllerProgress& progress = {});

}  // namespace cmpcc::run
