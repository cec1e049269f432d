#include "cmpcc/run/alglib_qp.hpp"

#include <optimization.h>

#include <chrono>
#include <cmath>

namespace cmpcc::run {

AlglibResult solveWithAlglib(const StandardFormQp& qp, double tolerance) {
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

}  // namespace cmpcc::run
