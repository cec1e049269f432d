#pragma once
/// @file
/// The simulated vehicle's envelope: the tilt and thrust range a CMPCC controller flying it
/// bounds its command to (ControllerSettings::envelope).

#include "cmpcc/mpc/vehicle_envelope.hpp"
#include "cmpcc/sim/simulator.hpp"

namespace cmpcc::sim {

/// The envelope of the simulated vehicle as its flight controller flies it, enabled: the
/// position loop's tilt limit (So3ControllerSettings::max_tilt), a least thrust of half the
/// weight (or the loop's min_vertical_acceleration if larger: below it the attitude loop lacks
/// the moment to turn the vehicle back), the thrust of four motors at max_rpm per unit of the
/// nominal mass (4 kf max_rpm^2 / m: 4.6 g with the default constants) and the gravity.
VehicleEnvelope vehicleEnvelope(const SimulatorSettings& settings);

}  // namespace cmpcc::sim
