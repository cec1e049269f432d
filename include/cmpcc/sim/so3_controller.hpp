#pragma once
/// @file
/// Geometric tracking controller on SO(3) (Lee, Leok, McClamroch, CDC 2010) for the '+'
/// quadrotor of quadrotor.hpp: a position loop producing a force vector and a desired attitude,
/// and an attitude loop producing motor speeds.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cmpcc/sim/position_command.hpp"
#include "cmpcc/sim/quadrotor.hpp"
#include "cmpcc/sim/quadrotor_params.hpp"

namespace cmpcc::sim {

/// Gains and limits. The position-loop gains are accelerations per error (the force is
/// nominal mass times them), so they do not change with the vehicle's mass.
struct So3ControllerSettings {
  /// 1/s^2 per axis. With velocity_gain this places the linear error dynamics at 4 rad/s
  /// (horizontal) and 4.5 rad/s (vertical), damping ratio about 0.88, well below the attitude
  /// loop (about 24 rad/s with the default attitude gains and inertia) and the motors (30 rad/s).
  Eigen::Vector3d position_gain = Eigen::Vector3d(16.0, 16.0, 20.0);
  Eigen::Vector3d velocity_gain = Eigen::Vector3d(7.0, 7.0, 8.0);  ///< 1/s
  /// 1/s^3 per axis on the integral of the position error; 0 (off) as in the authors' controller.
  Eigen::Vector3d integral_gain = Eigen::Vector3d::Zero();
  /// m/s^2: bound on |integral_gain * integral| per axis (anti wind-up).
  double max_integral_acceleration = 3.0;
  /// N m / rad on the SO(3) attitude error e_R = 0.5 vee(Rd^T R - R^T Rd) (the authors' kR).
  Eigen::Vector3d rotation_gain = Eigen::Vector3d(1.5, 1.5, 1.0);
  /// N m s / rad on the body rate error (the authors' kOm).
  Eigen::Vector3d angular_rate_gain = Eigen::Vector3d(0.13, 0.13, 0.1);
  /// rad, largest angle between the commanded force and world z; in (0, pi/2).
  double max_tilt = 1.0471975511965976;
  /// m/s^2, lower bound of the vertical component of the commanded specific force, > 0, so the
  /// desired attitude stays defined when the command asks for free fall or worse.
  double min_vertical_acceleration = 1.0;

  /// Throws std::invalid_argument naming the field and value on negative or non-finite gains
  /// (position, rotation and rate gains must be > 0) or limits out of range.
  void validate() const;
};

/// Output of the position loop.
struct AttitudeTarget {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();         ///< N, world, after the tilt limit
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< desired body -> world
};

/// The controller. `nominal` is the model it believes in (mass, inertia, kf, km, arm, gravity);
/// the true vehicle may differ. Allocation-free.
class So3Controller {
 public:
  /// Validates both arguments (std::invalid_argument).
  So3Controller(const QuadrotorParams& nominal, const So3ControllerSettings& settings);

  /// Position loop: F = m (Kp e_p + Kv e_v + Ki int e_p + a_ff + g z), e = command - measured,
  /// tilt-limited; desired attitude with body z along F and body x as close to the commanded yaw
  /// as the tilt allows. Integrates the position error over `dt` (s, >= 0) when Ki != 0.
  AttitudeTarget positionLoop(const PositionCommand& command, const Eigen::Vector3d& position,
                              const Eigen::Vector3d& velocity, double dt);

  /// Attitude loop: thrust f = F . (R z_body), moments M = -kR e_R - kOm omega + omega x J omega,
  /// mixed to motor speeds (rpm) and clamped to the nominal [min_rpm, max_rpm]. `wrench`, when
  /// given, receives the thrust and moments before mixing.
  Eigen::Vector4d attitudeLoop(const AttitudeTarget& target, const Eigen::Quaterniond& attitude,
                               const Eigen::Vector3d& angular_velocity,
                               Wrench* wrench = nullptr) const;

  /// Clears the integral.
  void reset() { integral_.setZero(); }

  const So3ControllerSettings& settings() const { return settings_; }
  const QuadrotorParams& nominal() const { return nominal_; }

 private:
  QuadrotorParams nominal_;
  So3ControllerSettings settings_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
};

/// The attitude error e_R = 0.5 vee(Rd^T R - R^T Rd) (body frame; sin of the angle times axis
/// for a single-axis error).
Eigen::Vector3d attitudeError(const Eigen::Matrix3d& desired, const Eigen::Matrix3d& actual);

}  // namespace cmpcc::sim
