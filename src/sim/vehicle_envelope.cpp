#include "cmpcc/sim/vehicle_envelope.hpp"

#include <algorithm>

namespace cmpcc::sim {

VehicleEnvelope vehicleEnvelope(const SimulatorSettings& settings) {
  const QuadrotorParams& vehicle = settings.vehicle;
  const So3ControllerSettings& controller = settings.controller;
  VehicleEnvelope envelope;
  envelope.enabled = true;
  envelope.gravity = vehicle.gravity;
  envelope.max_tilt = controller.max_tilt;
  // Half the weight: with less, the attitude loop runs out of moment (a pitch moment is the
  // difference of two motors' thrusts, at most arm * thrust / 2: 0.64 N m at 0.5 g against the
  // 1.5 N m of a 1 rad attitude error) and a command reversing the tilt can flip the vehicle.
  envelope.min_thrust_acceleration =
      std::max(controller.min_vertical_acceleration, 0.5 * vehicle.gravity);
  envelope.max_thrust_acceleration =
      4.0 * vehicle.thrust_coefficient * vehicle.max_rpm * vehicle.max_rpm / vehicle.mass;
  return envelope;
}

}  // namespace cmpcc::sim
