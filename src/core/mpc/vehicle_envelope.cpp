#include "cmpcc/mpc/vehicle_envelope.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cmpcc {
namespace {

constexpr double kHalfPi = 1.5707963267948966;

}  // namespace

void VehicleEnvelope::validate() const {
  const auto fail = [](const char* field, double value, const std::string& rule) {
    throw std::invalid_argument(std::string("VehicleEnvelope.") + field + " = " +
                                std::to_string(value) + ": must be " + rule);
  };
  if (!(std::isfinite(gravity) && gravity > 0.0)) fail("gravity", gravity, "finite and > 0");
  if (!(max_tilt > 0.0 && max_tilt < kHalfPi)) fail("max_tilt", max_tilt, "in (0, pi/2) rad");
  if (!(min_thrust_acceleration >= 0.0 && min_thrust_acceleration < gravity)) {
    fail("min_thrust_acceleration", min_thrust_acceleration, "in [0, gravity) m/s^2");
  }
  const double hover_at_tilt = gravity / std::cos(max_tilt);
  if (!(std::isfinite(max_thrust_acceleration) && max_thrust_acceleration > hover_at_tilt)) {
    fail("max_thrust_acceleration", max_thrust_acceleration,
         "finite and > gravity / cos(max_tilt) = " + std::to_string(hover_at_tilt) + " m/s^2");
  }
  if (!(std::isfinite(min_acceleration_bound) && min_acceleration_bound > 0.0)) {
    fail("min_acceleration_bound", min_acceleration_bound, "finite and > 0 m/s^2");
  }
}

Eigen::Vector3d VehicleEnvelope::limit(const Eigen::Vector3d& acceleration, bool* limited) const {
  Eigen::Vector3d result = acceleration;
  bool changed = false;
  // Altitude first: the vertical thrust per unit mass within the thrust range.
  double vertical = acceleration.z() + gravity;
  if (!(vertical >= min_thrust_acceleration)) {
    vertical = min_thrust_acceleration;
    changed = true;
  } else if (vertical > max_thrust_acceleration) {
    vertical = max_thrust_acceleration;
    changed = true;
  }
  if (changed) result.z() = vertical - gravity;
  // Then the horizontal part, in its direction, to the tilt cone and the thrust left over.
  const double room =
      std::min(vertical * std::tan(max_tilt),
               std::sqrt(std::max(
                   0.0, max_thrust_acceleration * max_thrust_acceleration - vertical * vertical)));
  const double horizontal = result.head<2>().norm();
  if (horizontal > room) {
    result.head<2>() *= room / horizontal;
    changed = true;
  }
  if (limited != nullptr) *limited = changed;
  return result;
}

void VehicleEnvelope::accelerationBounds(const Eigen::Vector3d& disturbance,
                                         const Eigen::Vector3d& acceleration_limit,
                                         Eigen::Vector3d& lower, Eigen::Vector3d& upper) const {
  const double top = max_thrust_acceleration * std::cos(max_tilt);
  // Vertical: g + a_z - d_z within [min thrust, the largest vertical thrust that still leaves the
  // whole tilt cone within the thrust range].
  lower.z() = min_thrust_acceleration - gravity + disturbance.z();
  upper.z() = top - gravity + disturbance.z();
  // Horizontal: each axis alone keeps the command a - d within the tilt cone at the thrust that
  // holds altitude (a_z = 0): |a_x - d_x| <= R, |a_y - d_y| <= R. A necessary condition, not a
  // sufficient one (a diagonal plan may still ask for up to sqrt(2) R, which limit() cuts).
  const double hold = std::clamp(gravity - disturbance.z(), min_thrust_acceleration, top);
  const double radius = hold * std::tan(max_tilt);
  lower.x() = disturbance.x() - radius;
  upper.x() = disturbance.x() + radius;
  lower.y() = disturbance.y() - radius;
  upper.y() = disturbance.y() + radius;
  for (int axis = 0; axis < 3; ++axis) {
    const double bound = acceleration_limit(axis);
    const double floor = std::min(min_acceleration_bound, bound);
    lower(axis) = std::min(std::max(lower(axis), -bound), -floor);
    upper(axis) = std::max(std::min(upper(axis), bound), floor);
  }
}

}  // namespace cmpcc
