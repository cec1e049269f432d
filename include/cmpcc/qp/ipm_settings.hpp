#pragma once
/// @file
/// Settings of the interior-point OCP-QP solver.

#include "cmpcc/core/setting_fields.hpp"

namespace cmpcc {

/// Tolerances are on the residual inf-norms divided by (1 + the matching data norm), see
/// docs/solver.md: stationarity by 1 + max|q, r, z|, equality by 1 + max|b, x0|, inequality by
/// 1 + max finite |bound|; complementarity is the mean product mu (absolute).
struct IpmSettings {
  double tol_stationarity = 1e-8;       ///< scaled inf-norm of the Lagrangian gradient
  double tol_equality = 1e-8;           ///< scaled inf-norm of the dynamics residual
  double tol_inequality = 1e-8;         ///< scaled inf-norm of the inequality residual
  double tol_complementarity = 1e-8;    ///< mean complementarity mu
  int max_iterations = 50;              ///< Newton iterations (each: one factorisation, two solves)
  double mu0 = 1.0;                     ///< initial complementarity target for a cold start
  double fraction_to_boundary = 0.995;  ///< tau in alpha = min(1, tau * alpha_max), in (0, 1)
  /// Start from the primal/dual values in the solution passed to solve() (e.g. the previous
  /// solution shifted one stage), pushed into the interior by `warm_start_min_slack`.
  bool warm_start = false;
  double warm_start_min_slack = 1e-4;  ///< smallest slack / multiplier kept from a warm start
  /// Warm start: each pair of a multiplier and its slack starts with lam * t (and nu * s) at
  /// least this; a pair below it has both raised by the same factor, so lam / t (the active
  /// set of the guess) is kept and the start is this close to the central path. An unused
  /// soft slack may start below warm_start_min_slack, at this / z (its multiplier is ~z).
  /// 3e-5: docs/solver.md, "Warm start".
  double warm_start_min_complementarity = 3e-5;
  /// Primal infeasibility: declared when the largest inequality multiplier exceeds this value
  /// times (1 + max|q, r, z|) while the inequality residual is still above tolerance.
  double infeasibility_dual_bound = 1e8;
  /// Dual infeasibility (unbounded QP): primal iterate inf-norm above this times
  /// (1 + max finite |bound|, |b|, |x0|) while stationarity is still above tolerance.
  double unboundedness_primal_bound = 1e10;
  /// At the iteration cap, report solved_inaccurate instead of max_iterations when every scaled
  /// residual is within this factor of its tolerance (and mu within this factor of
  /// tol_complementarity). >= 1; 1 (default) switches the status off.
  double inaccurate_tolerance_factor = 1.0;
  /// With warm_start: when the warm-started solve is not acceptable (isAcceptable), solve once
  /// more from cold in the same call (a disturbance can move the optimum far from the guess).
  bool cold_retry = false;
  /// Use the dedicated integrator-chain path when the QP declares that structure
  /// (OcpQp::dynamics = DynamicsKind::integrator_chain: nx = 12, nu = 4, A = four identical
  /// unit upper-triangular 3x3 blocks, B = the matching 3x1 blocks, the CMPCC triple
  /// integrator; docs/solver.md). false: always the general path (same answers to rounding;
  /// for tests and comparisons).
  bool use_integrator_chain = true;

  /// Defaults above: tight tolerances, 50 iterations.
  static IpmSettings robust();
  /// 1e-6 tolerances, 25 iterations, warm start on: for the receding-horizon controller.
  static IpmSettings speed();

  /// Throws std::invalid_argument naming the field and value when out of range
  /// ("IpmSettings.max_iterations: 0 is not in [1, 1000]"; the ranges of ipmSettingFields()).
  void validate() const;
};

/// Every field's name, help and valid range, in declaration order (the ranges validate()
/// checks; settings_description.hpp lists them as "solver.<name>").
SettingFields<IpmSettings> ipmSettingFields();

}  // namespace cmpcc
