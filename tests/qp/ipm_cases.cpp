// Hand-made reference cases for the IPM: unconstrained (dense KKT), box-only, infeasible,
// soft constraints, an active tube, long and short horizons, degenerate constraint sets.

#include <gtest/gtest.h>

#include "cmpcc/qp/ipm_solver.hpp"
#include "qp_test_utils.hpp"

namespace cmpcc {
namespace {

using test::kInf;
using test::Rng;

IpmSettings tightSettings() {
  IpmSettings s = IpmSettings::robust();
  s.tol_stationarity = s.tol_equality = s.tol_inequality = 1e-11;
  s.tol_complementarity = 1e-12;
  s.max_iterations = 100;
  return s;
}

/// Dense KKT solve of the equality-constrained QP (all inequality rows must be infinite).
Eigen::VectorXd denseKktSolve(const StandardFormQp& sf) {
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(sf.n, sf.n);
  for (const Triplet& t : sf.P) {
    P(t.row, t.col) += t.value;
    if (t.row != t.col) P(t.col, t.row) += t.value;
  }
  std::vector<int> eqRows;
  for (int i = 0; i < sf.m; ++i) {
    if (sf.l(i) == sf.u(i)) eqRows.push_back(i);
  }
  const int me = static_cast<int>(eqRows.size());
  std::vector<int> slot(static_cast<std::size_t>(sf.m), -1);
  for (int i = 0; i < me; ++i) slot[static_cast<std::size_t>(eqRows[i])] = i;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(sf.n + me, sf.n + me);
  K.topLeftCorner(sf.n, sf.n) = P;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(sf.n + me);
  rhs.head(sf.n) = -sf.q;
  for (const Triplet& t : sf.A) {
    const int s = slot[static_cast<std::size_t>(t.row)];
    if (s < 0) continue;
    K(sf.n + s, t.col) = t.value;
    K(t.col, sf.n + s) = t.value;
  }
  for (int i = 0; i < me; ++i) rhs(sf.n + i) = sf.l(eqRows[i]);
  return K.fullPivLu().solve(rhs).head(sf.n);
}

TEST(IpmCases, UnconstrainedMatchesDenseKkt) {
  Rng rng(5);
  for (int trial = 0; trial < 6; ++trial) {
    OcpQp qp;
    if (trial < 3) {
      test::CmpccOptions opt;
      opt.N = 3 + 5 * trial;
      opt.min_rows = opt.max_rows = 0;
      OcpQp full = test::randomCmpccQp(rng, opt);
      OcpQpDims dims(opt.N, 12, 4);
      qp = OcpQp(dims);
      qp.x0 = full.x0;
      qp.A = full.A;
      qp.B = full.B;
      qp.Q = full.Q;
      qp.q = full.q;
      qp.R = full.R;
      for (int k = 1; k <= opt.N; ++k) qp.q[k](10) = 0.0;  // -rho vt alone is unbounded
    } else {
      OcpQp full = test::randomGeneralQp(rng, 4 + trial, trial == 5);
      OcpQpDims dims = full.dims;
      for (int k = 0; k <= dims.N; ++k) dims.nbx[k] = dims.nbu[k] = dims.ng[k] = dims.ns[k] = 0;
      qp = OcpQp(dims);
      qp.x0 = full.x0;
      qp.A = full.A;
      qp.B = full.B;
      qp.b = full.b;
      qp.Q = full.Q;
      qp.S = full.S;
      qp.R = full.R;
      qp.q = full.q;
      qp.r = full.r;
    }
    IpmSolver solver(qp.dims, tightSettings());
    OcpQpSolution sol(qp.dims);
    const IpmInfo& info = solver.solve(qp, sol);
    ASSERT_EQ(info.status, IpmStatus::solved) << trial;
    const StandardFormQp sf = toStandardForm(qp);
    const Eigen::VectorXd ref = denseKktSolve(sf);
    const Eigen::VectorXd z = stackSolution(qp, sol);
    EXPECT_LT((z - ref).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + ref.cwiseAbs().maxCoeff())) << trial;
    EXPECT_LT(test::checkKkt(qp, sol).worst(), 1e-9) << trial;
  }
}

}  // namespace
}  // namespace cmpcc
