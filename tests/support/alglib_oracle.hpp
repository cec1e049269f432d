#pragma once
/// @file
/// A test oracle: ALGLIB's sparse interior-point QP (minqp) on the standard form of an OCP-QP,
/// every row a general constraint (as exported by cmpcc export-qp). Header-only, for the tests (the
/// product libraries do not link ALGLIB; docs/decisions.md, "Where the ALGLIB oracle and the step
/// harness live").

#include <optimization.h>

#include <Eigen/Core>
#include <chrono>
#include <cmath>

#include "cmpcc/qp/standard_form.hpp"

namespace cmpcc::test::alglib_oracle {

struct AlglibResult {
  bool solved = false;
  int termination_type = 0;  ///< ALGLIB's minqpreport.terminationtype (> 0: success)
  Eigen::VectorXd z;         ///< primal solution in the standard form's variable order
  double objective = 0.0;    ///< 1/2 z'Pz + q'z + constant
  double solve_time_us = 0.0;
};

/// Solves `qp` with ALGLIB's sparse interior-point method to `tolerance` (its stopping eps).
inline AlglibResult solveWithAlglib(const StandardFormQp& qp, double tolerance = 1e-9) {
  AlglibResult result;
  alglib::minqpstate state;
  alglib::minqpcreate(qp.n, state);

  alglib::sparsematrix hessian;
  alglib::sparsecreate(qp.n, qp.n, static_cast<alglib::ae_int_t>(qp.P.size()), hessian);
  // ALGLIB reads the upper triangle when isupper = true; duplicates add up.
  for (const Triplet& entry : qp.P) {
    alglib::sparseadd(hessian, entry.row, entry.col, entry.value);
  }
  alglib::sparseconverttocrs(hessian);
  alglib::minqpsetquadratictermsparse(state, hessian, true);

  alglib::real_1d_array linear;
  linear.setlength(qp.n);
  for (int i = 0; i < qp.n; ++i) linear[i] = qp.q(i);
  alglib::minqpsetlinearterm(state, linear);

  alglib::sparsematrix constraints;
  alglib::sparsecreate(qp.m, qp.n, static_cast<alglib::ae_int_t>(qp.A.size()), constraints);
  for (const Triplet& entry : qp.A) {
    alglib::sparseadd(constraints, entry.row, entry.col, entry.value);
  }
  alglib::sparseconverttocrs(constraints);
  alglib::real_1d_array lower;
  alglib::real_1d_array upper;
  lower.setlength(qp.m);
  upper.setlength(qp.m);
  for (int i = 0; i < qp.m; ++i) {
    lower[i] = std::isfinite(qp.l(i)) ? qp.l(i) : alglib::fp_neginf;
    upper[i] = std::isfinite(qp.u(i)) ? qp.u(i) : alglib::fp_posinf;
  }
  alglib::minqpsetlc2(state, constraints, lower, upper, qp.m);
  alglib::minqpsetalgosparseipm(state, tolerance);

  const auto started = std::chrono::steady_clock::now();
  alglib::minqpoptimize(state);
  alglib::real_1d_array solution;
  alglib::minqpreport report;
  alglib::minqpresults(state, solution, report);
  result.solve_time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - started).count();
  result.termination_type = static_cast<int>(report.terminationtype);
  result.solved = report.terminationtype > 0;
  result.z.resize(qp.n);
  for (int i = 0; i < qp.n; ++i) result.z(i) = solution[i];
  result.objective = qp.objective(result.z);
  return result;
}

}  // namespace cmpcc::test::alglib_oracle
