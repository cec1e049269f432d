#pragma once
/// @file
/// An independent reference solver: ALGLIB's interior-point QP (minqp, sparse IPM) on the
/// standard form of an OCP-QP. Used to cross-check our solver and in `cmpcc bench`.

#include <Eigen/Core>

#include "cmpcc/qp/standard_form.hpp"

namespace cmpcc::run {

struct AlglibResult {
  bool solved = false;
  int termination_type = 0;  ///< ALGLIB's minqpreport.terminationtype (> 0: success)
  Eigen::VectorXd z;         ///< primal solution in the standard form's variable order
  double objective = 0.0;    ///< 1/2 z'Pz + q'z + constant
  double solve_time_us = 0.0;
};

/// Solves `qp` with ALGLIB's sparse interior-point method to `tolerance` (its stopping eps).
AlglibResult solveWithAlglib(const StandardFormQp& qp, double tolerance = 1e-9);

}  // namespace cmpcc::run
