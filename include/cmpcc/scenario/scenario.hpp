#pragma once
/// @file
/// A scenario: what a flight needs besides the controller settings: a reference, a corridor,
/// the disturbances, and how long to fly. A scenario made by the global planner also keeps the
/// world, the taught path and the planner settings its reference and corridor came from.

#include <optional>
#include <string>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/planning/global_planner.hpp"
#include "cmpcc/planning/world.hpp"
#include "cmpcc/scenario/monte_carlo_settings.hpp"
#include "cmpcc/sim/disturbance.hpp"
#include "cmpcc/sim/flight_faults.hpp"
#include "cmpcc/sim/local_cloud_settings.hpp"
#include "cmpcc/sim/range_sensor_settings.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::scenario {

struct Scenario {
  std::string name;
  std::string description;
  Trajectory reference;
  Corridor corridor;
  sim::DisturbanceSpec disturbances;
  /// Laps of a closed reference (ignored for an open one).
  double laps = 1.0;
  /// Jerk bound of x, y, z (m/s^3) the scenario is tuned for; 0: none stated, a flight uses the
  /// simulated vehicle's (kSimulatedVehicleJerkLimit, scenario_flight.hpp).
  double jerk_limit = 0.0;
  /// Injected faults (scenario files: odometry faults and the solve latency; docs/formats.md).
  sim::FlightFaults faults = {};
  /// Set for a scenario planned from a world and a taught path (scenario files with `world:`,
  /// the planner-made built-in scenarios): what `reference` and `corridor` were planned from,
  /// for the report's obstacles. Unset for a reference + corridor scenario.
  std::optional<planning::World> world = std::nullopt;
  std::optional<planning::TaughtPath> path = std::nullopt;
  std::optional<planning::PlannerSettings> planner = std::nullopt;
  /// Set when the planner also made a separate time profile (PlannerSettings::
  /// separate_time_profile): `reference` is then the path re-timed by it
  /// (planning::retimedReference), as a planner handing over a path and a time profile gives it,
  /// and these are the two parts: the planner's C2 path in its own time and the profile.
  std::optional<Trajectory> path_reference = std::nullopt;
  std::optional<planning::TimeProfile> time_profile = std::nullopt;
  /// The ranges `cmpcc montecarlo` draws from (the file's `montecarlo:` section, else defaults).
  MonteCarloSettings montecarlo = MonteCarloSettings{};
  /// The simulated range sensor (on for a local-corridor controller) and how its scans become
  /// the controller's cloud (the file's `range_sensor:` and `local_cloud:`, else defaults).
  sim::RangeSensorSettings range_sensor = {};
  sim::LocalCloudSettings local_cloud = {};
};

/// An undisturbed one-lap scenario flying `track`: its corridor, and the path re-timed by its
/// time profile when it has one (both parts kept in path_reference and time_profile), its
/// reference otherwise. The caller adds the world, the path and the planner settings.
Scenario plannedTrackScenario(std::string name, std::string description,
                              planning::PlannedTrack track);

}  // namespace cmpcc::scenario
