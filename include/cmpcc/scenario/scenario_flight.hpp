#pragma once
/// @file
/// The flight settings a scenario asks for: its laps, its disturbances and the controller tuning
/// it states (Scenario::jerk_limit, else kSimulatedVehicleJerkLimit), on top of the defaults.
/// The first step of run::resolveFlightSettings, which the commands and the Python package use.

#include "cmpcc/scenario/scenario.hpp"
#include "cmpcc/sim/flight_run.hpp"

namespace cmpcc::scenario {

/// Jerk bound (m/s^3) of x, y, z of a simulated flight whose scenario states none
/// (Scenario::jerk_limit 0, such as files given as --reference --corridor): the simulated
/// vehicle turns its thrust that fast, and recovering a velocity error dv takes 2 sqrt(dv / j)
/// (docs/decisions.md, "Jerk bound"). MpcSettings keeps the authors' 8 for a user of the
/// library; `cmpcc fly --jerk-limit 8` flies that.
inline constexpr double kSimulatedVehicleJerkLimit = 30.0;

/// The defaults of a simulated flight, before any scenario: sim::FlightSettings{} whose
/// controller has the simulated vehicle's inner-loop lag, its envelope (off) and the jerk bound
/// kSimulatedVehicleJerkLimit. What `cmpcc fly --help` and docs/settings.md show as a flight's
/// default where it is not the library's.
sim::FlightSettings simulatedFlightDefaults(
    sim::ControllerKind controller = sim::ControllerKind::cmpcc);

/// simulatedFlightDefaults, then what the scenario states: its laps, disturbances, faults,
/// obstacles (and the planner's vehicle radius) and its jerk bound when it states one.
sim::FlightSettings flightSettings(const Scenario& scenario,
                                   sim::ControllerKind controller = sim::ControllerKind::cmpcc);

}  // namespace cmpcc::scenario
