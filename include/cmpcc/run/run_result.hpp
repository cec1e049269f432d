#pragma once
/// @file
/// What one flight of a scenario gives, in memory: per controller its log and metrics, and the
/// undisturbed companion flight of CMPCC (the report's time profile).

#include <memory>
#include <vector>

#include "cmpcc/sim/flight_metrics.hpp"
#include "cmpcc/sim/flight_run.hpp"

namespace cmpcc::run {

/// One flown controller: its log and metrics.
struct FlownController {
  sim::FlightLog log;
  sim::FlightMetrics metrics;
};

/// Everything of one `cmpcc fly` (run::flyScenario).
struct RunResult {
  std::vector<FlownController> flights;
  /// CMPCC flown without the disturbances, for the report's time profile (optional).
  std::vector<sim::FlightTick> undisturbed_cmpcc;
  /// The true obstacles the flights met (sim::FlightSettings::obstacles): the scenario's world,
  /// with a Monte Carlo draw's crossing ball (run::applyObstacleDraw) among its unmapped ones.
  std::shared_ptr<const sim::ObstacleField> obstacles;
};

}  // namespace cmpcc::run
