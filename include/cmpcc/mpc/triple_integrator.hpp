#pragma once
/// @file
/// The per-axis model of CMPCC: a triple integrator (position, velocity, acceleration) driven by
/// a jerk held constant over each step, discretised exactly (zero-order hold on the jerk).

#include <Eigen/Core>

namespace cmpcc {

/// State transition of one axis over a time s under constant jerk:
/// [p, v, a](s) = A(s) [p, v, a](0) + B(s) j, with A(s) = [[1, s, s^2/2], [0, 1, s], [0, 0, 1]]
/// and B(s) = [s^3/6, s^2/2, s]. Exact for piecewise-constant jerk, unlike the paper's
/// B = [0, 0, dt] (see docs/decisions.md).
struct TripleIntegrator {
  static Eigen::Matrix3d transition(double s) {
    Eigen::Matrix3d a;
    a << 1.0, s, 0.5 * s * s, 0.0, 1.0, s, 0.0, 0.0, 1.0;
    return a;
  }
  static Eigen::Vector3d input(double s) { return {s * s * s / 6.0, 0.5 * s * s, s}; }
  /// [p, v, a] after time s from `state` under constant `jerk`.
  static Eigen::Vector3d propagate(const Eigen::Vector3d& state, double jerk, double s) {
    return {state(0) + s * state(1) + 0.5 * s * s * state(2) + s * s * s / 6.0 * jerk,
            state(1) + s * state(2) + 0.5 * s * s * jerk, state(2) + s * jerk};
  }
};

}  // namespace cmpcc
