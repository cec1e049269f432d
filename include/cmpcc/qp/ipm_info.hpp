#pragma once
/// @file
/// Status and statistics of one interior-point solve.

namespace cmpcc {

enum class IpmStatus {
  solved,             ///< all four scaled residuals below tolerance
  max_iterations,     ///< iteration cap reached first; the last iterate is returned
  primal_infeasible,  ///< no point satisfies the hard constraints (see docs/solver.md)
  dual_infeasible,    ///< the objective is unbounded below on the feasible set
  numerical_failure,  ///< NaN / Inf, or a Riccati factorisation that lost definiteness
  /// Iteration cap reached with every scaled residual within
  /// IpmSettings::inaccurate_tolerance_factor times its tolerance (OSQP's solved_inaccurate):
  /// usable, less accurate. Never reported when that factor is 1 (the default).
  solved_inaccurate
};

/// Human-readable message for a status (static storage).
const char* toString(IpmStatus status);

/// The solution may be used: solved or solved_inaccurate. The one acceptability gate (the
/// warm start of IpmSolver and the cold retry of solveOcpQp use it too).
constexpr bool isAcceptable(IpmStatus status) {
  return status == IpmStatus::solved || status == IpmStatus::solved_inaccurate;
}

struct IpmInfo {
  IpmStatus status = IpmStatus::max_iterations;
  int iterations = 0;
  double res_stationarity = 0.0;     ///< inf-norm of the Lagrangian gradient (unscaled)
  double res_equality = 0.0;         ///< inf-norm of the dynamics residual (unscaled)
  double res_inequality = 0.0;       ///< inf-norm of the inequality (slack) residual (unscaled)
  double res_complementarity = 0.0;  ///< mean complementarity mu
  double objective = 0.0;            ///< QP objective at the returned iterate (incl. soft penalty)
  double solve_time_us =
      0.0;  ///< wall time of solve(), std::chrono::steady_clock, us (both solves)
  /// The warm-started solve was not acceptable and was repeated from cold in the same call
  /// (IpmSettings::cold_retry); iterations and solve_time_us then count both solves.
  bool cold_retried = false;
  /// The integrator-chain path was used (OcpQp::dynamics declared it and
  /// IpmSettings::use_integrator_chain allowed it).
  bool integrator_chain = false;
};

}  // namespace cmpcc
