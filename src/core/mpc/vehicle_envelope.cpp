#include "cmpcc/mpc/vehicle_envelope.hpp"

#include "cmpcc/core/number_text.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cmpcc {
namespace {

// 66 degrees: with every other field inside its range (the thrust at least its default 2.5 g, at
// most 9.84 of gravity) the vehicle still holds altitude at this tilt, g / cos(66 deg) = 24.2.
constexpr double kMaxTilt = 1.15;

}  // namespace

namespace {

using E = VehicleEnvelope;

constexpr SettingField<E> kFields[] = {
    flagSetting<E>("enabled", &E::enabled,
                   "Bound the command to the vehicle's tilt and thrust range and the MPC's "
                   "accelerations to what is left of it after the disturbance estimate; off (the "
                   "default) is the paper's command (docs/decisions.md, \"Vehicle envelope\")."),
    flagSetting<E>("model_vehicle_cut", &E::model_vehicle_cut,
                   "With enabled off: the observer is fed what the vehicle's own position loop "
                   "cuts off the command at this envelope (tilt cone, thrust range); the command "
                   "itself is not bounded (docs/decisions.md, \"The position loop's cut in the "
                   "observer\")."),
    realSetting<E>("max_tilt", &E::max_tilt, "rad", openBelowRange(0.0, kMaxTilt),
                   "Largest angle of the thrust from world z the command may ask for (up to 66 "
                   "degrees: the default thrust range holds altitude there)."),
    realSetting<E>("min_thrust_acceleration", &E::min_thrust_acceleration, "m/s^2",
                   closedRange(0.0, 9.7),
                   "Least vertical thrust per unit mass the command may ask for (below gravity): "
                   "the attitude loop needs thrust to turn the vehicle."),
    realSetting<E>("max_thrust_acceleration", &E::max_thrust_acceleration, "m/s^2",
                   closedRange(20.0, 1000.0),
                   "Largest thrust per unit mass (above gravity / cos(max_tilt), so the vehicle "
                   "holds its altitude at the largest tilt)."),
    realSetting<E>("gravity", &E::gravity, "m/s^2", closedRange(9.76, 9.84),
                   "Gravity the thrust must carry (Earth's, 9.76 to 9.84 from the equator to the "
                   "poles and with height)."),
    realSetting<E>("min_acceleration_bound", &E::min_acceleration_bound, "m/s^2",
                   closedRange(0.01, 100.0),
                   "The MPC's acceleration bounds keep at least this much either way per axis, so "
                   "the QP stays feasible when the estimate takes all of the envelope."),
};

}  // namespace

SettingFields<VehicleEnvelope> vehicleEnvelopeSettingFields() {
  return {kFields, sizeof(kFields) / sizeof(kFields[0])};
}

void VehicleEnvelope::validate() const {
  checkSettingFields(vehicleEnvelopeSettingFields(), *this, "VehicleEnvelope.");
  // The rules between fields: thrust below gravity to turn, enough thrust to hold at full tilt.
  if (!(min_thrust_acceleration < gravity)) {
    throw std::invalid_argument(
        "VehicleEnvelope.min_thrust_acceleration: " + shortestNumberText(min_thrust_acceleration) +
        " is not below gravity " + shortestNumberText(gravity));
  }
  const double hover_at_tilt = gravity / std::cos(max_tilt);
  if (!(max_thrust_acceleration > hover_at_tilt)) {
    throw std::invalid_argument(
        "VehicleEnvelope.max_thrust_acceleration: " + shortestNumberText(max_thrust_acceleration) +
        " is not above gravity / cos(max_tilt) = " + shortestNumberText(hover_at_tilt));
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
