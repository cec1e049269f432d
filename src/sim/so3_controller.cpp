#include "cmpcc/sim/so3_controller.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cmpcc/core/number_text.hpp"

namespace cmpcc::sim {
namespace {

[[noreturn]] void fail(const std::string& field, const std::string& requirement, double value) {
  std::ostringstream message;
  message << "So3ControllerSettings." << field << " " << requirement << ", got "
          << shortestNumberText(value);
  throw std::invalid_argument(message.str());
}

void requireGains(const char* name, const Eigen::Vector3d& gains, bool allow_zero) {
  for (int i = 0; i < 3; ++i) {
    const bool ok = std::isfinite(gains[i]) && (allow_zero ? gains[i] >= 0.0 : gains[i] > 0.0);
    if (!ok) {
      fail(std::string(name) + "[" + std::to_string(i) + "]",
           allow_zero ? "must be finite and >= 0" : "must be finite and > 0", gains[i]);
    }
  }
}

Eigen::Vector3d vee(const Eigen::Matrix3d& skew) {
  return Eigen::Vector3d(skew(2, 1), skew(0, 2), skew(1, 0));
}

}  // namespace

void So3ControllerSettings::validate() const {
  requireGains("position_gain", position_gain, false);
  requireGains("velocity_gain", velocity_gain, true);
  requireGains("integral_gain", integral_gain, true);
  requireGains("rotation_gain", rotation_gain, false);
  requireGains("angular_rate_gain", angular_rate_gain, true);
  if (!std::isfinite(max_integral_acceleration) || max_integral_acceleration < 0.0) {
    fail("max_integral_acceleration", "must be finite and >= 0", max_integral_acceleration);
  }
  if (!std::isfinite(max_tilt) || max_tilt <= 0.0 || max_tilt >= 1.5707963267948966) {
    fail("max_tilt", "must be in (0, pi/2) rad", max_tilt);
  }
  if (!std::isfinite(min_vertical_acceleration) || min_vertical_acceleration <= 0.0) {
    fail("min_vertical_acceleration", "must be finite and > 0", min_vertical_acceleration);
  }
}

Eigen::Vector3d attitudeError(const Eigen::Matrix3d& desired, const Eigen::Matrix3d& actual) {
  return 0.5 * vee(desired.transpose() * actual - actual.transpose() * desired);
}

So3Controller::So3Controller(const QuadrotorParams& nominal, const So3ControllerSettings& settings)
    : nominal_(nominal), settings_(settings) {
  nominal_.validate();
  settings_.validate();
}

AttitudeTarget So3Controller::positionLoop(const PositionCommand& command,
                                           const Eigen::Vector3d& position,
                                           const Eigen::Vector3d& velocity, double dt) {
  const Eigen::Vector3d position_error = command.position - position;
  const Eigen::Vector3d velocity_error = command.velocity - velocity;
  if (dt > 0.0) {
    integral_ += position_error * dt;
    for (int i = 0; i < 3; ++i) {
      if (settings_.integral_gain[i] > 0.0) {
        const double bound = settings_.max_integral_acceleration / settings_.integral_gain[i];
        integral_[i] = std::clamp(integral_[i], -bound, bound);
      } else {
        integral_[i] = 0.0;
      }
    }
  }
  Eigen::Vector3d acceleration = settings_.position_gain.cwiseProduct(position_error) +
                                 settings_.velocity_gain.cwiseProduct(velocity_error) +
                                 settings_.integral_gain.cwiseProduct(integral_) +
                                 command.acceleration;
  acceleration.z() += nominal_.gravity;

  // Keep the vertical part (altitude has priority) and shrink the horizontal part to the tilt.
  acceleration.z() = std::max(acceleration.z(), settings_.min_vertical_acceleration);
  const double horizontal = acceleration.head<2>().norm();
  const double horizontal_limit = acceleration.z() * std::tan(settings_.max_tilt);
  if (horizontal > horizontal_limit) acceleration.head<2>() *= horizontal_limit / horizontal;

  AttitudeTarget target;
  target.force = nominal_.mass * acceleration;
  const Eigen::Vector3d b3 = target.force.normalized();
  const Eigen::Vector3d heading(std::cos(command.yaw), std::sin(command.yaw), 0.0);
  // b3 has a positive z component, so it is never parallel to the horizontal heading.
  const Eigen::Vector3d b2 = b3.cross(heading).normalized();
  target.rotation.col(0) = b2.cross(b3);
  target.rotation.col(1) = b2;
  target.rotation.col(2) = b3;
  return target;
}

Eigen::Vector4d So3Controller::attitudeLoop(const AttitudeTarget& target,
                                            const Eigen::Quaterniond& attitude,
                                            const Eigen::Vector3d& angular_velocity,
                                            Wrench* wrench) const {
  const Eigen::Matrix3d rotation = attitude.toRotationMatrix();
  const Eigen::Vector3d error = attitudeError(target.rotation, rotation);
  const Eigen::Vector3d momentum = nominal_.inertia.cwiseProduct(angular_velocity);

  Wrench command;
  command.thrust = std::max(0.0, target.force.dot(rotation.col(2)));
  command.moment = -settings_.rotation_gain.cwiseProduct(error) -
                   settings_.angular_rate_gain.cwiseProduct(angular_velocity) +
                   angular_velocity.cross(momentum);
  if (wrench != nullptr) *wrench = command;

  const Eigen::Vector4d squared = mixSquaredRpm(nominal_, command).cwiseMax(0.0);
  return squared.cwiseSqrt().cwiseMax(nominal_.min_rpm).cwiseMin(nominal_.max_rpm);
}

}  // namespace cmpcc::sim
