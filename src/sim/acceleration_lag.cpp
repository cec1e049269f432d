#include "cmpcc/sim/acceleration_lag.hpp"

namespace cmpcc::sim {

Eigen::Vector3d accelerationLag(const SimulatorSettings& settings) {
  const So3ControllerSettings& gains = settings.controller;
  return {gains.angular_rate_gain.y() / gains.rotation_gain.y(),
          gains.angular_rate_gain.x() / gains.rotation_gain.x(),
          settings.vehicle.motor_time_constant};
}

}  // namespace cmpcc::sim
