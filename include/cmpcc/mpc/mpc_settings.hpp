#pragma once
/// @file
/// Settings of the CMPCC problem. Defaults are the authors' shipped `mpcParameters.yaml`
/// (horizon 20, dt 0.05 s, qVTheta 0.005, the state and input bounds below).

#include <Eigen/Core>

namespace cmpcc {

struct MpcSettings {
  /// Step of the discretisation and of re-planning (s).
  double dt = 0.05;
  /// Number of stages N (horizon N * dt). 5..400.
  int horizon = 20;
  /// rho: weight of progress -rho * vt per stage (the authors' qVTheta). Larger = faster, looser.
  double progress_weight = 0.005;
  /// Weight of each squared jerk (x, y, z, t) per stage: keeps the QP strictly convex in u.
  double jerk_weight = 1e-4;

  /// Symmetric bounds per axis x, y, z (m/s, m/s^2, m/s^3).
  Eigen::Vector3d velocity_limit{10.0, 10.0, 10.0};
  Eigen::Vector3d acceleration_limit{10.0, 10.0, 10.0};
  Eigen::Vector3d jerk_limit{8.0, 8.0, 8.0};

  /// Bounds on the re-timing variable: vt = dt/dtau (dimensionless), at (1/s), jt (1/s^2).
  double progress_rate_min = -0.1;
  double progress_rate_max = 1.0;
  double progress_acceleration_limit = 20.0;
  double progress_jerk_limit = 15.0;
  /// Lower bound of t relative to the reference start (s); for an open reference t is also bounded
  /// above by its end. A closed reference wraps, so t has no upper bound there.
  double time_lower_margin = -0.1;

  /// Polygon tube constraints on/off (the authors' corridorConstrains).
  bool tube_constraints = true;
  /// Soften the tube with exact-penalty (L1) slacks so the QP stays feasible; false = the paper's
  /// hard tube.
  bool soft_tube = true;
  /// Linear penalty per metre of tube violation per stage. Must exceed the largest tube multiplier
  /// of the hard problem for the penalty to be exact; see docs/decisions.md for the choice.
  double tube_slack_weight = 100.0;
  /// Terminal velocity bound |v_mu,N| <= |p'_mu(theta_N)| (+ margin, m/s).
  bool terminal_velocity_constraint = true;
  double terminal_velocity_margin = 0.0;

  /// Throws std::invalid_argument naming the first bad field and its value.
  void validate() const;
};

}  // namespace cmpcc
