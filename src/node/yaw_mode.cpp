#include "cmpcc/node/yaw_mode.hpp"

#include <cmath>
#include <stdexcept>

namespace cmpcc::node {

const char* toString(YawMode mode) {
  switch (mode) {
    case YawMode::hold:
      return "hold";
    case YawMode::velocity:
      return "velocity";
  }
  return "unknown";
}

YawMode parseYawMode(const std::string& text) {
  if (text == "hold") return YawMode::hold;
  if (text == "velocity") return YawMode::velocity;
  throw std::invalid_argument("yaw_mode: '" + text + "' is neither 'hold' nor 'velocity'");
}

double yawOf(double w, double x, double y, double z) {
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

bool velocityYaw(const Eigen::Vector3d& velocity, const Eigen::Vector3d& acceleration,
                 double min_speed, double& yaw, double& yaw_rate) {
  const double speed_squared = velocity.x() * velocity.x() + velocity.y() * velocity.y();
  if (!(speed_squared >= min_speed * min_speed) || speed_squared == 0.0) return false;
  yaw = std::atan2(velocity.y(), velocity.x());
  yaw_rate = (velocity.x() * acceleration.y() - velocity.y() * acceleration.x()) / speed_squared;
  return true;
}

}  // namespace cmpcc::node
