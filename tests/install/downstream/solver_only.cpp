// The solver alone (cmpcc::qp): linked without the controller's, the planner's or the
// geometry's objects, it solves a one-stage QP whose answer is known in closed form.
#include <cmpcc/qp/ipm_solver.hpp>

#include <cmath>
#include <iostream>

int main() {
  // min 1/2 x0^2 + 1/2 u0^2 + 1/2 x1^2  s.t.  x1 = x0 + u0, x0 = 1: u0 = -1/2, x1 = 1/2.
  const cmpcc::OcpQpDims dims(1, 1, 1);
  cmpcc::OcpQp qp(dims);
  qp.x0 = Eigen::VectorXd::Ones(1);
  qp.A[0] = Eigen::MatrixXd::Identity(1, 1);
  qp.B[0] = Eigen::MatrixXd::Identity(1, 1);
  for (int k = 0; k <= 1; ++k) qp.Q[k] = Eigen::MatrixXd::Identity(1, 1);
  qp.R[0] = Eigen::MatrixXd::Identity(1, 1);
  qp.validate();
  cmpcc::OcpQpSolution solution(dims);
  cmpcc::IpmSolver solver(dims);
  const cmpcc::IpmInfo& info = solver.solve(qp, solution);
  const double u0 = solution.u[0](0);
  const double x1 = solution.x[1](0);
  std::cout << "qp: " << cmpcc::toString(info.status) << " in " << info.iterations
            << " iterations, u0 = " << u0 << ", x1 = " << x1 << "\n";
  // The solver's default tolerances are 1e-8 on the scaled residuals: 1e-6 is far above them.
  const bool right =
      cmpcc::isAcceptable(info.status) && std::fabs(u0 + 0.5) < 1e-6 && std::fabs(x1 - 0.5) < 1e-6;
  return right ? 0 : 1;
}
