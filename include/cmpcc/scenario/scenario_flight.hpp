#pragma once
/// @file
/// The flight settings a scenario asks for: its laps, its disturbances and the controller tuning
/// it states (Scenario::jerk_limit), on top of the defaults.

#include "cmpcc/scenario/scenario.hpp"
#include "cmpcc/sim/flight_run.hpp"

namespace cmpcc::scenario {

/// Jerk bound (m/s^3) of x, y, z for a scenario that states none (files given as --reference
/// --corridor): what the simulated vehicle follows (docs/decisions.md); the authors' 8 stays
/// available as `cmpcc fly --jerk-limit 8`.
inline constexpr double kSimulatedVehicleJerkLimit = 30.0;

sim::FlightSettings flightSettings(const Scenario& scenario,
                                   sim::ControllerKind controller = sim::ControllerKind::cmpcc);

}  // namespace cmpcc::scenario
