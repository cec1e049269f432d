#pragma once
/// @file
/// Settings of the CMPCC problem. Defaults are the authors' shipped `mpcParameters.yaml`
/// (horizon 20, dt 0.05 s, qVTheta 0.005, the state and input bounds below).

#include <Eigen/Core>

#include "cmpcc/core/setting_fields.hpp"

namespace cmpcc {

struct MpcSettings {
  /// Step of the discretisation and of re-planning (s).
  double dt = 0.05;
  /// Number of stages N (horizon N * dt). 5..400.
  int horizon = 20;
  /// rho: weight of progress -rho * vt per stage (the authors' qVTheta). Larger = faster, looser.
  double progress_weight = 0.005;
  /// Weight of (vt - 1)^2 per stage: the re-timing keeps the reference's clock unless the
  /// contouring error outweighs it (not in the paper; docs/decisions.md, "Progress"). 0 = the
  /// paper's linear term alone.
  double progress_rate_weight = 0.1;
  /// Weight of (t_k - clock_k)^2 per stage (1/s^2): the re-timing is drawn back to the
  /// reference's clock (the reference time the vehicle would be at had it never been delayed:
  /// its time at the controller's first step plus the time flown since). With
  /// progress_rate_max > 1 a lag is made up afterwards (docs/decisions.md, "Progress"). 0 = off
  /// (with progress_rate_max = 1 and progress_rate_weight = 0: the paper's cost).
  double clock_weight = 0.5;
  /// Weight of each squared jerk (x, y, z, t) per stage: keeps the QP strictly convex in u.
  double jerk_weight = 1e-4;

  /// Symmetric bounds per axis x, y, z (m/s, m/s^2, m/s^3).
  Eigen::Vector3d velocity_limit{10.0, 10.0, 10.0};
  Eigen::Vector3d acceleration_limit{10.0, 10.0, 10.0};
  Eigen::Vector3d jerk_limit{8.0, 8.0, 8.0};

  /// Bounds on the re-timing variable: vt = dt/dtau (dimensionless), at (1/s), jt (1/s^2).
  double progress_rate_min = -0.1;
  /// vt <= 1.1 (the authors': 1): room to make up a lag towards the reference's clock.
  double progress_rate_max = 1.1;
  double progress_acceleration_limit = 20.0;
  double progress_jerk_limit = 15.0;
  /// Lower bound of t relative to the reference start (s); for an open reference t is also bounded
  /// above by its end. A closed reference wraps, so t has no upper bound there. Only used with
  /// `bound_time`: by default t is free and an open reference holds its end points beyond its
  /// ends (a hard bound on t can make the QP infeasible at the end of a track).
  double time_lower_margin = -0.1;
  bool bound_time = false;

  /// Polygon tube constraints on/off (the authors' corridorConstrains).
  bool tube_constraints = true;
  /// Soften the tube with exact-penalty (L1) slacks so the QP stays feasible; false = the paper's
  /// hard tube.
  bool soft_tube = true;
  /// Linear penalty per metre of tube violation per stage. Must exceed the largest tube multiplier
  /// of the hard problem for the penalty to be exact; see docs/decisions.md for the choice.
  double tube_slack_weight = 100.0;
  /// Safety margin (m): the tube keeps the plan this far inside the corridor's slice; where the
  /// slice is narrower than twice the margin the plan takes its middle. Default 0.05 m: a few
  /// times the vehicle's undisturbed tracking error at 4 m/s (docs/decisions.md, "Tube margin").
  double tube_margin = 0.05;
  /// Terminal velocity bound |v_mu,N| <= |p'_mu(theta_N)| (+ margin, m/s), as rows with L1
  /// slacks of `terminal_velocity_slack_weight` per m/s (exact: met whenever it can be).
  bool terminal_velocity_constraint = true;
  double terminal_velocity_margin = 0.0;
  double terminal_velocity_slack_weight = 100.0;

  /// Throws std::invalid_argument naming the first bad field and its value ("MpcSettings.horizon:
  /// 2 is not in [5, 400]"): the ranges of mpcSettingFields(), then progress_rate_max >
  /// progress_rate_min.
  void validate() const;
};

/// Every field's name, unit, help and valid range, in declaration order (the ranges validate()
/// checks; settings_description.hpp lists them as "mpc.<name>").
SettingFields<MpcSettings> mpcSettingFields();

}  // namespace cmpcc
