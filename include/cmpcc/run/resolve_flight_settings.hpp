#pragma once
/// @file
/// The one resolution of a flight's settings, as `cmpcc fly`, `cmpcc montecarlo`, a study's
/// replay and the Python package fly: the defaults (sim::FlightSettings, ControllerSettings),
/// then the scenario (scenario::flightSettings: its laps, disturbances, faults, obstacles, jerk
/// bound and the simulated vehicle's lag and envelope), then the options (FlightOverrides), then
/// the Monte Carlo draw. Every writer of those settings is a step of this function, in this
/// order, so a later step wins over an earlier one and no caller patches the result.

#include <vector>

#include "cmpcc/run/controller_options.hpp"
#include "cmpcc/run/monte_carlo_draw.hpp"
#include "cmpcc/scenario/monte_carlo_settings.hpp"
#include "cmpcc/scenario/scenario.hpp"
#include "cmpcc/sim/flight_faults.hpp"
#include "cmpcc/sim/flight_run.hpp"

namespace cmpcc::run {

/// What a flight changes on top of its scenario (the options of `cmpcc fly` and of a study).
struct FlightOverrides {
  double laps = 0.0;      ///< > 0: laps of a closed reference instead of the scenario's
  double duration = 0.0;  ///< > 0: fly exactly this long (s); 0: to the end
  /// Delay each command by the solve's wall-clock time (sim::FlightSettings).
  bool apply_solve_latency = false;
  /// > 0: sim::FlightFaults::solve_latency (s) instead of the scenario's.
  double injected_latency = 0.0;
  /// Added after the scenario's odometry faults.
  std::vector<sim::OdometryFault> odometry_faults;
  /// sim::FlightSettings::plan_snapshot_every (a study records none: 0); < 0 keeps the default.
  int plan_snapshot_every = -1;
  ControllerOptions controller;
};

/// A Monte Carlo run's draw and the ranges it was drawn from (both outlive the call).
struct DrawStep {
  const MonteCarloDraw& draw;
  const scenario::MonteCarloSettings& ranges;
};

/// The settings a flight of `scenario` flies with: defaults, scenario, overrides, then `draw`
/// (none: no draw). Not validated (sim::FlightSettings::validate names the field).
sim::FlightSettings resolveFlightSettings(const scenario::Scenario& scenario,
                                          const FlightOverrides& overrides,
                                          const DrawStep* draw = nullptr);

}  // namespace cmpcc::run
