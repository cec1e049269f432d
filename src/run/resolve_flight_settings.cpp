#include "cmpcc/run/resolve_flight_settings.hpp"

#include "cmpcc/scenario/scenario_flight.hpp"

namespace cmpcc::run {

sim::FlightSettings resolveFlightSettings(const scenario::Scenario& scenario,
                                          const FlightOverrides& overrides, const DrawStep* draw) {
  sim::FlightSettings settings = scenario::flightSettings(scenario);
  if (overrides.laps > 0.0) settings.laps = overrides.laps;
  if (overrides.duration > 0.0) settings.duration = overrides.duration;
  if (overrides.apply_solve_latency) settings.apply_solve_latency = true;
  // Not given (0) keeps the scenario file's faults.solve_latency, as in a study (`cmpcc fly` wrote
  // 0 over it before).
  if (overrides.injected_latency > 0.0) settings.faults.solve_latency = overrides.injected_latency;
  for (const sim::OdometryFault& fault : overrides.odometry_faults) {
    settings.faults.odometry.push_back(fault);
  }
  if (overrides.plan_snapshot_every >= 0) {
    settings.plan_snapshot_every = overrides.plan_snapshot_every;
  }
  applyControllerOptions(overrides.controller, settings.cmpcc);
  if (draw != nullptr) {
    applyDraw(draw->draw, draw->ranges, settings);
    applyObstacleDraw(draw->draw, scenario.reference, scenario.world, settings);
  }
  return settings;
}

}  // namespace cmpcc::run
