#pragma once
/// @file
/// Status and statistics of one interior-point solve.

namespace cmpcc {

enum class IpmStatus {
  solved,             ///< all four scaled residuals below tolerance
  max_iterations,     ///< iteration cap reached first; the last iterate is returned
  primal_infeasible,  ///< no point satisfies the hard constraints (see docs/solver.md)
  dual_infeasible,    ///< the objective is unbounded below on the feasible set
  numerical_failure   ///< NaN / Inf, or a Riccati factorisation that lost definiteness
};

/// Human-readable message for a status (static storage).
const char* toString(IpmStatus status);

struct IpmInfo {
  IpmStatus status = IpmStatus::max_iterations;
  int iterations = 0;
  double res_stationarity = 0.0;     ///< inf-norm of the Lagrangian gradient (unscaled)
  double res_equality = 0.0;         ///< inf-norm of the dynamics residual (unscaled)
  double res_inequality = 0.0;       ///< inf-norm of the inequality (slack) residual (unscaled)
  double res_complementarity = 0.0;  ///< mean complementarity mu
  double objective = 0.0;            ///< QP objective at the returned iterate (incl. soft penalty)
  double solve_time_us = 0.0;        ///< wall time of solve(), std::chrono::steady_clock, us
  /// The integrator-chain path was used (OcpQp::dynamics declared it and
  /// IpmSettings::use_integrator_chain allowed it).
  bool integrator_chain = false;
};

}  // namespace cmpcc
