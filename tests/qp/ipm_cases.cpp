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

/// Scalar chain x_{k+1} = x_k + u_k, cost sum 1/2 (x_k - 1)^2 + 1/2 u_k^2, used for the cases
/// whose answer is known by hand.
OcpQp scalarChain(int N) {
  OcpQpDims dims(N, 1, 1);
  OcpQp qp(dims);
  for (int k = 0; k <= N; ++k) {
    if (k < N) {
      qp.A[k](0, 0) = 1.0;
      qp.B[k](0, 0) = 1.0;
      qp.R[k](0, 0) = 1.0;
    }
    qp.Q[k](0, 0) = 1.0;
    qp.q[k](0) = -1.0;
  }
  return qp;
}

IpmInfo solveChecked(const OcpQp& qp, OcpQpSolution& sol, double kkt_tol = 1e-8,
                     bool tight = true) {
  IpmSolver solver(qp.dims, tight ? tightSettings() : IpmSettings::robust());
  const IpmInfo info = solver.solve(qp, sol);
  EXPECT_EQ(info.status, IpmStatus::solved) << toString(info.status);
  EXPECT_LT(test::checkKkt(qp, sol).worst(), kkt_tol);
  return info;
}

TEST(IpmCases, ActiveInputBoxMatchesAlglib) {
  // Every input wants to be ~+1 early on; an upper bound of 0.2 is active at several stages.
  OcpQp qp = scalarChain(6);
  OcpQpDims dims = qp.dims;
  for (int k = 0; k < 6; ++k) dims.nbu[k] = 1;
  OcpQp boxed(dims);
  boxed.A = qp.A;
  boxed.B = qp.B;
  boxed.Q = qp.Q;
  boxed.R = qp.R;
  boxed.q = qp.q;
  for (int k = 0; k < 6; ++k) {
    boxed.lbu[k](0) = -kInf;
    boxed.ubu[k](0) = 0.2;
  }
  OcpQpSolution sol(dims);
  solveChecked(boxed, sol);
  EXPECT_NEAR(sol.u[0](0), 0.2, 1e-8);  // active: the unconstrained optimum is larger
  int active = 0;
  for (int k = 0; k < 6; ++k) active += sol.lam_ubu[k](0) > 1e-6 ? 1 : 0;
  EXPECT_GE(active, 2);
  const test::AlglibResult ref = test::solveWithAlglib(toStandardForm(boxed));
  EXPECT_LT((stackSolution(boxed, sol) - ref.z).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(IpmCases, ZeroWidthBoxAndOneSidedInfiniteBounds) {
  // x_2 pinned by lb == ub, x_3 only bounded below, u_0 only bounded above.
  OcpQp base = scalarChain(4);
  OcpQpDims dims = base.dims;
  dims.nbx[2] = dims.nbx[3] = 1;
  dims.nbu[0] = 1;
  OcpQp qp(dims);
  qp.A = base.A;
  qp.B = base.B;
  qp.Q = base.Q;
  qp.R = base.R;
  qp.q = base.q;
  qp.lbx[2](0) = qp.ubx[2](0) = 0.3;
  qp.lbx[3](0) = 0.6;  // ubx stays +inf
  qp.ubu[0](0) = 0.1;  // lbu stays -inf
  OcpQpSolution sol(dims);
  solveChecked(qp, sol, 1e-7);
  EXPECT_NEAR(sol.x[2](0), 0.3, 1e-8);
  EXPECT_GE(sol.x[3](0), 0.6 - 1e-9);
  EXPECT_LE(sol.u[0](0), 0.1 + 1e-9);
  const test::AlglibResult ref = test::solveWithAlglib(toStandardForm(qp));
  EXPECT_LT((stackSolution(qp, sol) - ref.z).cwiseAbs().maxCoeff(), 1e-6);
}

/// A QP of `dims` (the stages of `from`, other row counts) with everything of `from` but its
/// general rows, which stay unset, and its dynamics declaration, which stays general.
OcpQp everythingButTheRows(const OcpQp& from, const OcpQpDims& dims) {
  OcpQp qp(dims);
  qp.x0 = from.x0;
  qp.A = from.A;
  qp.B = from.B;
  qp.Q = from.Q;
  qp.R = from.R;
  qp.q = from.q;
  qp.idxbx = from.idxbx;
  qp.lbx = from.lbx;
  qp.ubx = from.ubx;
  qp.idxbu = from.idxbu;
  qp.lbu = from.lbu;
  qp.ubu = from.ubu;
  return qp;
}

TEST(IpmCases, DuplicatedRowsAgreeWithSingleRow) {
  Rng rng(9);
  test::CmpccOptions opt;
  opt.N = 8;
  opt.min_rows = opt.max_rows = 4;
  opt.soft = false;
  const OcpQp single = test::randomCmpccQp(rng, opt);
  OcpQpDims dims = single.dims;
  for (int k = 1; k <= opt.N; ++k) dims.ng[k] = 8;
  OcpQp doubled = everythingButTheRows(single, dims);
  for (int k = 1; k <= opt.N; ++k) {
    doubled.C[k] << single.C[k], single.C[k];
    doubled.lg[k] << single.lg[k], single.lg[k];
    doubled.ug[k] << single.ug[k], single.ug[k];
  }
  OcpQpSolution a(single.dims), b(dims);
  const IpmInfo ia = solveChecked(single, a);
  const IpmInfo ib = solveChecked(doubled, b);
  EXPECT_NEAR(ia.objective, ib.objective, 1e-7 * (1.0 + std::abs(ia.objective)));
  for (int k = 1; k <= opt.N; ++k) {
    EXPECT_LT((a.x[k] - b.x[k]).cwiseAbs().maxCoeff(), 1e-4);
    // The multipliers of a duplicated pair share the single row's multiplier.
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(b.lam_ug[k](i) + b.lam_ug[k](i + 4), a.lam_ug[k](i),
                  1e-5 * (1.0 + a.lam_ug[k](i)));
    }
  }
}

// A row whose coefficients are all zero but whose bounds are finite constrains 0 itself. The
// solver keeps one scratch segment for the row values of every stage, so such a row must be
// written (as 0) at each gather: at the odd stages here it sits where the even stages keep a
// real tube row, whose value would otherwise be read in its place.
TEST(IpmCases, ARowWithZeroCoefficientsConstrainsZero) {
  Rng rng(21);
  test::CmpccOptions opt;
  opt.N = 8;
  opt.min_rows = opt.max_rows = 4;
  opt.soft = false;
  const OcpQp single = test::randomCmpccQp(rng, opt);
  OcpQpDims dims = single.dims;
  for (int k = 1; k <= opt.N; ++k) dims.ng[k] = 5;
  auto withZeroRows = [&](double lower, double upper) {
    OcpQp qp = everythingButTheRows(single, dims);
    qp.dynamics = single.dynamics;
    for (int k = 1; k <= opt.N; ++k) {
      const bool odd = k % 2 == 1;
      const int first = odd ? 1 : 0;  // the tube rows; row 0 (odd) or 4 (even) is the extra one
      qp.C[k].setZero();
      qp.C[k].middleRows(first, 4) = single.C[k];
      qp.lg[k].setConstant(-test::kInf);
      qp.ug[k].setConstant(test::kInf);
      qp.lg[k].segment(first, 4) = single.lg[k];
      qp.ug[k].segment(first, 4) = single.ug[k];
      if (odd) {
        qp.lg[k](0) = lower;
        qp.ug[k](0) = upper;
      }
    }
    return qp;
  };
  OcpQpSolution reference(single.dims), zero(dims), outside(dims);
  const IpmInfo ir = solveChecked(single, reference);
  const IpmInfo iz = solveChecked(withZeroRows(-1.0, 1.0), zero);
  // 0 in [-1, 1]: the rows change nothing but a barrier term of size mu.
  EXPECT_NEAR(ir.objective, iz.objective, 1e-7 * (1.0 + std::abs(ir.objective)));
  for (int k = 1; k <= opt.N; ++k) {
    EXPECT_LT((reference.x[k] - zero.x[k]).cwiseAbs().maxCoeff(), 1e-4) << "stage " << k;
    if (k % 2 == 1) {
      EXPECT_LT(zero.lam_lg[k](0) + zero.lam_ug[k](0), 1e-6) << "stage " << k;
    }
  }
  // 0 > -0.5: no plan can satisfy the rows.
  IpmWorkspace workspace(dims);
  const IpmInfo io =
      solveOcpQp(withZeroRows(-test::kInf, -0.5), tightSettings(), workspace, outside);
  EXPECT_NE(io.status, IpmStatus::solved);
}

/// A hard position constraint at stage 3 that the jerk box makes unreachable.
OcpQp unreachableTarget(bool soft, double weight) {
  const int N = 5;
  OcpQpDims dims(N, 12, 4);
  for (int k = 0; k < N; ++k) dims.nbu[k] = 4;
  dims.ng[3] = 1;
  dims.ns[3] = soft ? 1 : 0;
  OcpQp qp(dims);
  for (int k = 0; k < N; ++k) {
    qp.A[k] = test::cmpccA(0.05);
    qp.B[k] = test::cmpccB(0.05);
    qp.R[k] = 1e-2 * Eigen::MatrixXd::Identity(4, 4);
    qp.lbu[k].setConstant(-1.0);
    qp.ubu[k].setConstant(1.0);
  }
  for (int k = 1; k <= N; ++k) qp.Q[k] = 1e-2 * Eigen::MatrixXd::Identity(12, 12);
  // From rest, |jerk| <= 1 moves x by at most 27 dt^3 / 6 = 5.6e-4 m in 3 steps.
  qp.C[3](0, 0) = 1.0;
  qp.lg[3](0) = 0.1;
  if (soft) qp.zs[3](0) = weight;
  return qp;
}

TEST(IpmCases, InfeasibleHardProblemIsReported) {
  const OcpQp qp = unreachableTarget(false, 0.0);
  IpmSolver solver(qp.dims);
  OcpQpSolution sol(qp.dims);
  const IpmInfo& info = solver.solve(qp, sol);
  EXPECT_EQ(info.status, IpmStatus::primal_infeasible) << toString(info.status);
  EXPECT_LT(info.iterations, solver.settings().max_iterations);
  for (int k = 1; k <= qp.dims.N; ++k) EXPECT_TRUE(sol.x[k].allFinite());
}

TEST(IpmCases, InconsistentBoxIsPrimalInfeasibleWithoutIterating) {
  OcpQp qp = scalarChain(3);
  OcpQpDims dims = qp.dims;
  dims.nbu[1] = 1;
  OcpQp bad(dims);
  bad.A = qp.A;
  bad.B = qp.B;
  bad.R = qp.R;
  bad.lbu[1](0) = 1.0;
  bad.ubu[1](0) = 0.5;
  IpmSolver solver(dims);
  OcpQpSolution sol(dims);
  EXPECT_EQ(solver.solve(bad, sol).status, IpmStatus::primal_infeasible);
  EXPECT_EQ(solver.info().iterations, 0);
}

TEST(IpmCases, SoftRowRestoresFeasibilityWithMinimalViolation) {
  const OcpQp qp = unreachableTarget(true, 1e4);
  OcpQpSolution sol(qp.dims);
  solveChecked(qp, sol, 1e-6);
  // With a large exact-penalty weight the plan goes as far towards x >= 0.1 as the jerk box
  // allows: full positive jerk on x for the first three steps; the slack is the shortfall.
  const double dt = 0.05, reach = 27.0 * dt * dt * dt / 6.0;
  EXPECT_NEAR(sol.x[3](0), reach, 1e-8);
  EXPECT_NEAR(sol.maxSlack(), 0.1 - reach, 1e-8);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(sol.u[k](0), 1.0, 1e-6);
}

TEST(IpmCases, TubeActiveAtEveryStage) {
  // Reference pulls the position to x = 1; the tube x <= 0.02 holds it at every stage.
  const int N = 15;
  OcpQpDims dims(N, 12, 4);
  for (int k = 1; k <= N; ++k) dims.ng[k] = 1;
  OcpQp qp(dims);
  for (int k = 0; k < N; ++k) {
    qp.A[k] = test::cmpccA(0.05);
    qp.B[k] = test::cmpccB(0.05);
    qp.R[k] = 1e-4 * Eigen::MatrixXd::Identity(4, 4);
  }
  qp.x0(0) = 0.3;  // starts on the tube wall, at rest
  for (int k = 1; k <= N; ++k) {
    qp.Q[k](0, 0) = 2.0;
    qp.q[k](0) = -2.0;
    for (int j = 1; j < 12; ++j) qp.Q[k](j, j) = 1e-2;
    qp.C[k](0, 0) = 1.0;
    qp.ug[k](0) = 0.3;
  }
  OcpQpSolution sol(dims);
  solveChecked(qp, sol, 1e-7);
  int active = 0;
  for (int k = 1; k <= N; ++k) active += sol.lam_ug[k](0) > 1e-6 ? 1 : 0;
  EXPECT_EQ(active, N);
  const test::AlglibResult ref = test::solveWithAlglib(toStandardForm(qp));
  EXPECT_LT((stackSolution(qp, sol) - ref.z).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(IpmCases, ShortAndLongHorizons) {
  // CMPCC shape at N = 5 and a general shape at N = 400 (linear cost: Riccati, not dense).
  Rng rng(400);
  test::CmpccOptions opt;
  opt.N = 5;
  opt.jerk_weight = 0.05;
  const OcpQp shortQp = test::randomCmpccQp(rng, opt);
  const OcpQp longQp = test::randomGeneralQp(rng, 400, false);
  for (const OcpQp* qp : {&shortQp, &longQp}) {
    OcpQpSolution sol(qp->dims);
    const IpmInfo info = solveChecked(*qp, sol, 1e-6, false);
    const test::AlglibResult ref = test::solveWithAlglib(toStandardForm(*qp));
    EXPECT_NEAR(info.objective, ref.objective, 1e-6 * (1.0 + std::abs(ref.objective)))
        << qp->dims.N;
  }
}

TEST(IpmCases, SettingsAndDimsValidation) {
  IpmSettings s;
  s.max_iterations = 0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = IpmSettings();
  s.fraction_to_boundary = 1.0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = IpmSettings();
  s.warm_start_min_complementarity = -1e-6;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s.warm_start_min_complementarity = 0.0;  // off: only the absolute floor
  EXPECT_NO_THROW(s.validate());
  EXPECT_NO_THROW(IpmSettings::speed().validate());
  OcpQpDims dims(3, 2, 1);
  dims.nbx[0] = 1;
  EXPECT_THROW(dims.validate(), std::invalid_argument);
  OcpQp qp(OcpQpDims(3, 2, 1));
  qp.A[1](0, 0) = std::nan("");
  EXPECT_THROW(qp.validate(), std::invalid_argument);
  IpmSolver solver(OcpQpDims(3, 2, 1));
  OcpQpSolution wrong(OcpQpDims(4, 2, 1));
  EXPECT_THROW(solver.solve(OcpQp(OcpQpDims(3, 2, 1)), wrong), std::invalid_argument);
}

/// The iteration cap with residuals close to the tolerances: solved_inaccurate within
/// inaccurate_tolerance_factor, max_iterations without it (factor 1, the default).
TEST(IpmStatus, SolvedInaccurateAtTheCapWithinTheFactorOnly) {
  Rng rng(41);
  const OcpQp qp = test::randomCmpccQp(rng, test::CmpccOptions());
  IpmSettings settings = IpmSettings::speed();
  settings.warm_start = false;
  IpmWorkspace ws(qp.dims);
  OcpQpSolution sol(qp.dims);
  const IpmInfo full = solveOcpQp(qp, settings, ws, sol);
  ASSERT_EQ(full.status, IpmStatus::solved);
  ASSERT_GE(full.iterations, 3);
  // One iteration short of convergence: above the tolerances (factor 1), within 1e6 of them.
  settings.max_iterations = full.iterations - 1;
  const IpmInfo capped = solveOcpQp(qp, settings, ws, sol);
  EXPECT_EQ(capped.status, IpmStatus::max_iterations);
  EXPECT_FALSE(isAcceptable(capped.status));
  settings.inaccurate_tolerance_factor = 1e6;
  const IpmInfo inaccurate = solveOcpQp(qp, settings, ws, sol);
  EXPECT_EQ(inaccurate.status, IpmStatus::solved_inaccurate);
  EXPECT_TRUE(isAcceptable(inaccurate.status));
  EXPECT_EQ(inaccurate.iterations, capped.iterations);
  // Far from the optimum (one iteration from cold) even a large factor does not accept.
  settings.max_iterations = 1;
  settings.inaccurate_tolerance_factor = 10.0;
  EXPECT_EQ(solveOcpQp(qp, settings, ws, sol).status, IpmStatus::max_iterations);
  settings.inaccurate_tolerance_factor = 0.5;
  EXPECT_THROW(settings.validate(), std::invalid_argument);
}

/// cold_retry: a warm start that fails is repeated from cold in the same call, with the cold
/// solve's result bit for bit and both solves' iterations counted.
TEST(IpmStatus, ColdRetryRepeatsAFailedWarmSolveFromCold) {
  Rng rng(42);
  const OcpQp qp = test::randomCmpccQp(rng, test::CmpccOptions());
  IpmSettings settings = IpmSettings::speed();
  IpmWorkspace ws(qp.dims);
  OcpQpSolution cold_solution(qp.dims);
  settings.warm_start = false;
  const IpmInfo cold = solveOcpQp(qp, settings, ws, cold_solution);
  ASSERT_EQ(cold.status, IpmStatus::solved);
  // A guess far from the optimum, and a cap the cold start meets but this warm start does not.
  OcpQpSolution guess(qp.dims);
  for (int k = 1; k <= qp.dims.N; ++k) guess.x[k].setConstant(50.0);
  settings.warm_start = true;
  settings.max_iterations = cold.iterations;
  OcpQpSolution warm_solution = guess;
  const IpmInfo warm = solveOcpQp(qp, settings, ws, warm_solution);
  ASSERT_FALSE(isAcceptable(warm.status)) << toString(warm.status);
  EXPECT_FALSE(warm.cold_retried);
  settings.cold_retry = true;
  OcpQpSolution retried_solution = guess;
  const IpmInfo retried = solveOcpQp(qp, settings, ws, retried_solution);
  EXPECT_TRUE(retried.cold_retried);
  EXPECT_EQ(retried.status, IpmStatus::solved);
  EXPECT_EQ(retried.iterations, warm.iterations + cold.iterations);
  EXPECT_EQ(retried.objective, cold.objective);
  for (int k = 0; k <= qp.dims.N; ++k) {
    EXPECT_EQ(retried_solution.x[k], cold_solution.x[k]) << "stage " << k;
    EXPECT_EQ(retried_solution.u[k], cold_solution.u[k]) << "stage " << k;
  }
  // A warm start that succeeds is not repeated.
  OcpQpSolution good = cold_solution;
  const IpmInfo good_warm = solveOcpQp(qp, settings, ws, good);
  EXPECT_TRUE(isAcceptable(good_warm.status));
  EXPECT_FALSE(good_warm.cold_retried);
}

}  // namespace
}  // namespace cmpcc
