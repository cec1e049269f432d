#include "cmpcc/scenario/scenario_flight.hpp"

#include <memory>

#include "cmpcc/sim/acceleration_lag.hpp"
#include "cmpcc/sim/vehicle_envelope.hpp"

namespace cmpcc::scenario {

sim::FlightSettings simulatedFlightDefaults(sim::ControllerKind controller) {
  sim::FlightSettings settings;
  settings.controller = controller;
  settings.cmpcc.acceleration_lag = sim::accelerationLag(settings.simulator);
  // The simulated vehicle's envelope, opt-in (`--set envelope.enabled=true`): it stops the flips
  // but, with the observer's gain tuned without it, does not raise the studies' success rates
  // (docs/decisions.md, "Vehicle envelope").
  settings.cmpcc.envelope = sim::vehicleEnvelope(settings.simulator);
  settings.cmpcc.envelope.enabled = false;
  settings.cmpcc.mpc.jerk_limit.setConstant(kSimulatedVehicleJerkLimit);
  return settings;
}

sim::FlightSettings flightSettings(const Scenario& scenario, sim::ControllerKind controller) {
  sim::FlightSettings settings = simulatedFlightDefaults(controller);
  settings.laps = scenario.laps;
  settings.simulator.disturbances = scenario.disturbances;
  settings.faults = scenario.faults;
  settings.range_sensor = scenario.range_sensor;
  settings.local_cloud = scenario.local_cloud;
  if (scenario.world) {
    settings.obstacles = std::make_shared<const sim::ObstacleField>(*scenario.world);
    if (scenario.planner) settings.vehicle_radius = scenario.planner->vehicle_radius;
  }
  if (scenario.jerk_limit > 0.0) settings.cmpcc.mpc.jerk_limit.setConstant(scenario.jerk_limit);
  return settings;
}

}  // namespace cmpcc::scenario
