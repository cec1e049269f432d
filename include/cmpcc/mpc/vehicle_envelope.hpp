#pragma once
/// @file
/// What the vehicle can do with its thrust: a largest tilt of the thrust from world z and a
/// range of thrust per unit mass. The controller bounds the total acceleration it commands
/// (plan, inner-loop lead and disturbance compensation) to it, and the MPC's acceleration bounds
/// follow from it and the disturbance estimate (docs/decisions.md, "Vehicle envelope").

#include <Eigen/Core>

#include "cmpcc/core/setting_fields.hpp"

namespace cmpcc {

struct VehicleEnvelope {
  /// Off (default): the command and the MPC's bounds are the paper's (no envelope);
  /// `sim::vehicleEnvelope` gives the simulated vehicle's, which the scenarios switch on.
  bool enabled = false;
  /// With enabled off: the controller's vehicle-lag model, which feeds the disturbance observer,
  /// takes the command as cut by the vehicle's own position loop to this envelope (its tilt cone
  /// and thrust range), while the command sent and the MPC's bounds stay unbounded. Off
  /// (default): nothing models that cut, and a push the vehicle could not follow is read as a
  /// disturbance (docs/decisions.md, "The position loop's cut in the observer"). No effect
  /// with enabled on, which models the cut it makes itself.
  bool model_vehicle_cut = false;
  /// rad, largest angle between the thrust and world z, in (0, 1.15] (66 deg). Default 60 deg, a
  /// usual limit of an agile flight controller (the simulator's So3ControllerSettings::max_tilt).
  double max_tilt = 1.0471975511965976;
  /// m/s^2, least vertical thrust per unit mass the command may ask for, in [0, gravity): the
  /// attitude loop needs thrust to turn the vehicle. Default 1 (the simulator's
  /// So3ControllerSettings::min_vertical_acceleration).
  double min_thrust_acceleration = 1.0;
  /// m/s^2, largest thrust per unit mass, > gravity / cos(max_tilt) (the vehicle must hold its
  /// altitude at the largest tilt). Default 2.5 g, a conservative thrust-to-weight ratio for an
  /// agile quadrotor (the simulated one has 4.6).
  double max_thrust_acceleration = 2.5 * 9.81;
  /// m/s^2, > 0.
  double gravity = 9.81;
  /// m/s^2, > 0: the MPC's acceleration bounds always leave at least this much either way per
  /// axis (capped at MpcSettings::acceleration_limit), so they stay an interval around 0 and the
  /// QP feasible even when the estimated disturbance takes all of the envelope.
  double min_acceleration_bound = 1.0;

  /// Throws std::invalid_argument naming the field and the value (the ranges of
  /// vehicleEnvelopeSettingFields(), then the rules between fields).
  void validate() const;

  /// The command `acceleration` (m/s^2, world, without gravity) bounded to the envelope with
  /// altitude first: the vertical thrust g + a_z is clamped to [min_thrust_acceleration,
  /// max_thrust_acceleration], then the horizontal part is scaled down (direction kept) to
  /// min((g + a_z) tan(max_tilt), sqrt(max_thrust^2 - (g + a_z)^2)). Returned unchanged (bit for
  /// bit) when inside; `limited`, when given, says whether it was not.
  Eigen::Vector3d limit(const Eigen::Vector3d& acceleration, bool* limited = nullptr) const;

  /// The per-axis bounds [lower, upper] (m/s^2) of the planned acceleration a for a command
  /// a - disturbance within the envelope: vertically g + a_z - d_z in [min_thrust_acceleration,
  /// max_thrust_acceleration cos(max_tilt)] (the top leaves the whole tilt cone within the thrust
  /// range); horizontally, per axis, |a_i - d_i| <= R = (g - d_z) tan(max_tilt), the radius of the
  /// tilt cone at the vertical thrust that holds altitude (each axis alone within the cone: a
  /// necessary bound, limit() is the exact one). Then intersected with [-acceleration_limit,
  /// acceleration_limit] and widened to at least +-min_acceleration_bound (capped at the limit),
  /// so that lower < 0 < upper always holds.
  void accelerationBounds(const Eigen::Vector3d& disturbance,
                          const Eigen::Vector3d& acceleration_limit, Eigen::Vector3d& lower,
                          Eigen::Vector3d& upper) const;
};

/// The table of VehicleEnvelope's fields (cmpcc/core/setting_fields.hpp).
SettingFields<VehicleEnvelope> vehicleEnvelopeSettingFields();

}  // namespace cmpcc
