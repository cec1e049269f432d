#pragma once
/// @file
/// Rigid-body quadrotor with first-order motor dynamics and air-relative quadratic drag,
/// integrated with classical RK4.
///
/// Frames: world is z up (gravity along -z). Body is x forward, y left, z up along the thrust.
/// '+' layout: motor 0 on +x, motor 1 on -x, motor 2 on +y, motor 3 on -y, all at arm_length.
/// Motors 0 and 1 spin clockwise seen from above, so their reaction moment is +km w^2 about body
/// z; motors 2 and 3 spin counter-clockwise (-km w^2).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cmpcc/sim/disturbance.hpp"
#include "cmpcc/sim/quadrotor_params.hpp"

namespace cmpcc::sim {

/// Full state of the vehicle.
struct QuadrotorState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< m, world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< m/s, world
  /// Rotation body -> world (a body vector b maps to attitude * b in world). Unit.
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< rad/s, body frame
  Eigen::Vector4d motor_rpm = Eigen::Vector4d::Zero();         ///< actual motor speeds, rpm
};

/// Collective thrust (N, along body +z) and body moments (N m) produced by the rotors.
struct Wrench {
  double thrust = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
};

/// Thrust and moments of motor speeds `rpm` (the '+' layout above).
Wrench rotorWrench(const QuadrotorParams& params, const Eigen::Vector4d& rpm);
/// Squared motor speeds (rpm^2, possibly negative: not realisable) that produce `wrench` exactly;
/// the inverse of rotorWrench on squared speeds.
Eigen::Vector4d mixSquaredRpm(const QuadrotorParams& params, const Wrench& wrench);

/// The simulated vehicle. Owns its state; step() advances it with a held motor command.
class Quadrotor {
 public:
  /// Validates `params` (std::invalid_argument). Starts at rest at the origin, level, with the
  /// motors at hover speed.
  explicit Quadrotor(const QuadrotorParams& params);

  const QuadrotorParams& params() const { return params_; }
  const QuadrotorState& state() const { return state_; }
  /// Replaces the state; the attitude is normalised. Throws std::invalid_argument on
  /// non-finite values or a zero quaternion.
  void setState(const QuadrotorState& state);

  /// Advances by dt (s, > 0) with the commanded speeds `rpm_command` (clamped to
  /// [min_rpm, max_rpm]) held. `disturbances.beginStep(t, dt)` must have been called for this
  /// step by the owner; its force and wind are read at every RK4 stage.
  void step(double dt, const Eigen::Vector4d& rpm_command, const DisturbanceSet& disturbances);

  /// Aerodynamic drag on air-relative velocity v_rel = v - wind: -c |v_rel| v_rel, N, world.
  Eigen::Vector3d dragForce(const Eigen::Vector3d& air_relative_velocity) const;

 private:
  using Vector17 = Eigen::Matrix<double, 17, 1>;
  Vector17 derivative(const Vector17& x, const Eigen::Vector4d& rpm_command,
                      const DisturbanceSet& disturbances) const;

  QuadrotorParams params_;
  QuadrotorState state_;
};

}  // namespace cmpcc::sim
