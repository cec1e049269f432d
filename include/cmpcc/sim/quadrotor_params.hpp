#pragma once
/// @file
/// Physical constants of the simulated quadrotor. Defaults are the constants of the authors'
/// simulator (see docs/simulator.md).

#include <Eigen/Core>

namespace cmpcc::sim {

/// Rigid-body and propulsion constants of a '+' quadrotor. Units SI, except motor speeds, which are
/// in rpm (revolutions per minute) as in the authors' simulator, so kf and km are per rpm^2.
struct QuadrotorParams {
  double mass = 0.98;  ///< kg
  /// Principal moments of inertia about body x, y, z, kg m^2 (the body axes are principal).
  Eigen::Vector3d inertia = Eigen::Vector3d(2.64e-3, 2.64e-3, 4.96e-3);
  double thrust_coefficient = 8.98132e-9;  ///< kf, N / rpm^2; thrust of one motor = kf w^2
  /// km, N m / rpm^2; reaction moment of one motor = km w^2. The authors' value
  /// km = 0.07 * (3 * prop_radius) * kf (torque/thrust coefficient ratio 0.07 times a diameter-like
  /// length), i.e. km / kf = 0.01302 m.
  double moment_coefficient = 0.07 * (3.0 * 0.062) * 8.98132e-9;
  double arm_length = 0.26;             ///< m, centre to each motor axis
  double prop_radius = 0.062;           ///< m, informational (only enters through km's default)
  double motor_time_constant = 0.0333;  ///< s, first-order lag from commanded to actual speed
  double min_rpm = 1200.0;              ///< commanded speeds are clamped to [min_rpm, max_rpm]
  double max_rpm = 35000.0;
  /// c, N / (m/s)^2: drag force = -c |v_rel| v_rel on the air-relative velocity. The authors'
  /// value 0.1 * pi * arm_length^2 (a drag coefficient 0.1 times the disc of radius arm_length).
  double drag_coefficient = 0.1 * 3.14159265358979323846 * 0.26 * 0.26;
  double gravity = 9.81;  ///< m/s^2, acts along world -z

  /// Throws std::invalid_argument naming the field and value when a constant is non-finite,
  /// non-positive (drag may be zero) or min_rpm >= max_rpm.
  void validate() const;

  /// Motor speed at which four equal motors carry the weight: sqrt(m g / (4 kf)), rpm.
  double hoverRpm() const;
};

}  // namespace cmpcc::sim
