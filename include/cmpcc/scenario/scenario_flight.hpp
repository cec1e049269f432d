#pragma once
/// @file
/// The flight settings a scenario asks for: its laps, its disturbances and the controller tuning
/// it states (Scenario::jerk_limit), on top of the defaults.

#include "cmpcc/scenario/scenario.hpp"
#include "cmpcc/sim/flight_run.hpp"

namespace cmpcc::scenario {

sim::FlightSettings flightSettings(const Scenario& scenario,
                                   sim::ControllerKind controller = sim::ControllerKind::cmpcc);

}  // namespace cmpcc::scenario
