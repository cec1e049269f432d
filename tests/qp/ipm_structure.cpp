// The integrator-chain path of the IPM (IpmSettings::use_integrator_chain, docs/solver.md) against
// the general path on the same QPs: the declared structure and its check, agreement of the iterates
// after a fixed number of iterations (same Newton steps up to rounding), agreement of the converged
// solutions, and problems with degenerate stages (no rows, zero-width boxes, all-padding rows, Q =
// 0, S != 0, b != 0, rows that touch every state and input).

#include <gtest/gtest.h>

#include <functional>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cmpcc/qp/ipm_solver.hpp"
#include "qp_test_utils.hpp"

namespace cmpcc {
namespace {

using test::kInf;
using test::Rng;

/// Triple-integrator blocks for step dt (user order: 3 * axis + derivative).
Eigen::MatrixXd chainA(double dt) { return test::cmpccA(dt); }
Eigen::MatrixXd chainB(double dt) { return test::cmpccB(dt); }

struct ChainOptions {
  int N = 12;
  bool vary_dt = true;      ///< a different dt per stage (chain coefficients per stage)
  bool cross_terms = true;  ///< S != 0 and rows with D on some stages
  bool affine = true;       ///< b != 0
  bool degenerate = true;   ///< stages with no rows, Q = 0, padding rows
  bool zero_width = true;   ///< a zero-width state box (lb = ub) on some stages
  bool soft = true;
};

/// A random QP with the chain dynamics and general everything else, feasible by construction
/// around a random trajectory (margins as in test::randomCmpccQp, so some bounds are active).
OcpQp randomChainQp(Rng& rng, const ChainOptions& opt) {
  const int N = opt.N;
  OcpQpDims dims(N, 12, 4);
  for (int k = 0; k <= N; ++k) {
    dims.nbx[k] = k > 0 ? rng.integer(0, 12) : 0;
    dims.nbu[k] = k < N ? rng.integer(0, 4) : 0;
    dims.ng[k] = (opt.degenerate && k % 5 == 2) ? 0 : rng.integer(1, 6);
    dims.ns[k] = opt.soft ? rng.integer(0, dims.ng[k]) : 0;
  }
  OcpQp qp(dims);
  std::vector<Eigen::VectorXd> xs(N + 1), us(N + 1);
  xs[0] = rng.vector(12, -1, 1);
  qp.x0 = xs[0];
  for (int k = 0; k <= N; ++k) {
    us[k] = rng.vector(dims.nu[k], -2, 2);
    if (k < N) {
      const double dt = opt.vary_dt ? rng.uniform(0.02, 0.2) : 0.05;
      qp.A[k] = chainA(dt);
      qp.B[k] = chainB(dt);
      if (opt.affine) qp.b[k] = rng.vector(12, -0.05, 0.05);
      xs[k + 1] = qp.A[k] * xs[k] + qp.B[k] * us[k] + qp.b[k];
    }
    const int nx = 12, nu = dims.nu[k];
    // Joint PSD Hessian; S only on some stages; Q = 0 on some stages.
    const Eigen::MatrixXd G = rng.matrix(nx + nu, 6, -1, 1);
    Eigen::MatrixXd H = G * G.transpose();
    H.bottomRightCorner(nu, nu) += 0.05 * Eigen::MatrixXd::Identity(nu, nu);
    const bool zeroQ = opt.degenerate && k % 4 == 1;
    const bool withS = opt.cross_terms && k % 3 == 0;
    qp.Q[k] = zeroQ ? Eigen::MatrixXd::Zero(nx, nx) : Eigen::MatrixXd(H.topLeftCorner(nx, nx));
    if (nu > 0) {
      qp.R[k] = H.bottomRightCorner(nu, nu);
      if (withS && !zeroQ) qp.S[k] = H.bottomLeftCorner(nu, nx);
      qp.r[k] = rng.vector(nu, -1, 1);
    }
    qp.q[k] = rng.vector(nx, -1, 1);
    std::vector<int> perm(12);
    for (int i = 0; i < 12; ++i) perm[i] = i;
    for (int j = 0; j < dims.nbx[k]; ++j) {
      std::swap(perm[j], perm[rng.integer(j, 11)]);
      qp.idxbx[k][j] = perm[j];
      const double v = xs[k](perm[j]);
      if (opt.zero_width && j == 0 && k % 6 == 3) {
        qp.lbx[k](j) = qp.ubx[k](j) = v;  // zero-width box
        continue;
      }
      qp.lbx[k](j) = rng.coin(0.2) ? -kInf : v - rng.uniform(0.02, 1.0);
      qp.ubx[k](j) = rng.coin(0.2) ? kInf : v + rng.uniform(0.02, 1.0);
    }
    std::vector<int> permu(4);
    for (int i = 0; i < 4; ++i) permu[i] = i;
    for (int j = 0; j < dims.nbu[k]; ++j) {
      std::swap(permu[j], permu[rng.integer(j, 3)]);
      qp.idxbu[k][j] = permu[j];
      const double v = us[k](permu[j]);
      qp.lbu[k](j) = v - rng.uniform(0.02, 1.0);
      qp.ubu[k](j) = v + rng.uniform(0.02, 1.0);
    }
    for (int i = 0; i < dims.ng[k]; ++i) {
      if (opt.degenerate && i == 0 && k % 7 == 4) continue;  // padding row: C = 0, +-inf
      const bool dense = opt.cross_terms && i % 2 == 1;
      if (dense) {
        qp.C[k].row(i) = rng.vector(12, -1, 1).transpose();
        if (nu > 0) qp.D[k].row(i) = rng.vector(nu, -1, 1).transpose();
      } else {
        for (int a = 0; a < 3; ++a) qp.C[k](i, 3 * a) = rng.uniform(-1, 1);  // positions only
      }
      const double g = qp.C[k].row(i).dot(xs[k]) + qp.D[k].row(i).dot(us[k]);
      qp.lg[k](i) = rng.coin(0.5) ? -kInf : g - rng.uniform(0.02, 0.5);
      qp.ug[k](i) = g + rng.uniform(0.02, 0.5);
    }
    for (int s = 0; s < dims.ns[k]; ++s) qp.zs[k](s) = rng.uniform(10, 100);
  }
  qp.dynamics = DynamicsKind::integrator_chain;
  qp.validate();
  return qp;
}

IpmSettings tightSettings(bool chain) {
  IpmSettings s = IpmSettings::robust();
  s.tol_stationarity = s.tol_equality = s.tol_inequality = 1e-10;
  s.tol_complementarity = 1e-12;
  s.max_iterations = 100;
  s.use_integrator_chain = chain;
  return s;
}

/// Largest difference of two solutions over every primal and dual field, and the largest
/// magnitude of the first (for a relative scale).
struct SolutionGap {
  double gap = 0.0;
  double scale = 0.0;
};
SolutionGap compare(const OcpQpSolution& a, const OcpQpSolution& b) {
  SolutionGap g;
  auto field = [&](const std::vector<Eigen::VectorXd>& x, const std::vector<Eigen::VectorXd>& y) {
    for (std::size_t k = 0; k < x.size(); ++k) {
      if (x[k].size() == 0) continue;
      g.gap = std::max(g.gap, (x[k] - y[k]).cwiseAbs().maxCoeff());
      g.scale = std::max(g.scale, x[k].cwiseAbs().maxCoeff());
    }
  };
  field(a.x, b.x);
  field(a.u, b.u);
  field(a.pi, b.pi);
  field(a.lam_lbx, b.lam_lbx);
  field(a.lam_ubx, b.lam_ubx);
  field(a.lam_lbu, b.lam_lbu);
  field(a.lam_ubu, b.lam_ubu);
  field(a.lam_lg, b.lam_lg);
  field(a.lam_ug, b.lam_ug);
  field(a.sl, b.sl);
  field(a.su, b.su);
  field(a.nu_sl, b.nu_sl);
  field(a.nu_su, b.nu_su);
  return g;
}

struct PathResult {
  IpmInfo info;
  OcpQpSolution sol;
};
PathResult solveWith(const OcpQp& qp, const IpmSettings& settings) {
  PathResult r{IpmInfo(), OcpQpSolution(qp.dims)};
  IpmWorkspace ws(qp.dims);
  r.info = solveOcpQp(qp, settings, ws, r.sol);
  return r;
}

/// After the same fixed number of iterations both paths hold the same iterate up to rounding:
/// every Newton step solves the same linear system. The iteration is stopped at 6 (mu still
/// >= ~1e-6, so the barrier Hessians are moderately conditioned, lam / t <= ~1e8) and the
/// differences must stay below 1e-10 relative to the iterate's size (measured worst 2e-13).
double expectSameIterates(const OcpQp& qp, const std::string& label) {
  IpmSettings fixed = tightSettings(true);
  fixed.tol_stationarity = fixed.tol_equality = fixed.tol_inequality = 1e-300;
  fixed.tol_complementarity = 1e-300;
  fixed.max_iterations = 6;
  const PathResult s = solveWith(qp, fixed);
  fixed.use_integrator_chain = false;
  const PathResult g = solveWith(qp, fixed);
  EXPECT_TRUE(s.info.integrator_chain) << label;
  EXPECT_FALSE(g.info.integrator_chain) << label;
  EXPECT_EQ(s.info.iterations, 6) << label;
  EXPECT_EQ(g.info.iterations, 6) << label;
  const SolutionGap gap = compare(s.sol, g.sol);
  EXPECT_LT(gap.gap, 1e-10 * (1.0 + gap.scale)) << label;
  EXPECT_NEAR(s.info.res_complementarity, g.info.res_complementarity,
              1e-10 * g.info.res_complementarity)
      << label;
  return gap.gap / (1.0 + gap.scale);
}

/// Converged (1e-8 residuals, mu 1e-10): both meet the KKT conditions to the solver's scaled
/// tolerance (1e-8 x (1 + data norm), the weights z reach 100 here: 1e-6), reach the same
/// objective, and the same point up to the accuracy an interior point has at degenerate
/// constraints (~sqrt(mu) = 1e-5, docs/solver.md). Returns the primal gap over 1 + scale.
/// Zero-width boxes are tested separately (ZeroWidthBoxes): with tolerances 1e-8 and below
/// both paths sometimes stall at stationarity ~1e-6 or lose the definiteness of Rbar there
/// (lam / t of both sides grows without bound and the Riccati factors lose accuracy), which
/// one path or the other hits depending on rounding: a limit of the solver, not a disagreement.
double expectSameSolution(const OcpQp& qp, const std::string& label, double tol = 1e-8,
                          double tol_mu = 1e-10, double primal_tol = 1e-5) {
  IpmSettings settings = tightSettings(true);
  settings.tol_stationarity = settings.tol_equality = settings.tol_inequality = tol;
  settings.tol_complementarity = tol_mu;
  const PathResult s = solveWith(qp, settings);
  settings.use_integrator_chain = false;
  const PathResult g = solveWith(qp, settings);
  EXPECT_EQ(s.info.status, IpmStatus::solved) << label << ": " << toString(s.info.status);
  EXPECT_EQ(g.info.status, IpmStatus::solved) << label << ": " << toString(g.info.status);
  EXPECT_TRUE(s.info.integrator_chain) << label;
  EXPECT_LT(test::checkKkt(qp, s.sol).worst(), 1e-6) << label;
  EXPECT_LT(test::checkKkt(qp, g.sol).worst(), 1e-6) << label;
  EXPECT_NEAR(s.info.objective, g.info.objective, 1e-8 * (1.0 + std::abs(g.info.objective)))
      << label;
  double primal = 0.0, scale = 0.0;
  for (int k = 0; k <= qp.dims.N; ++k) {
    primal = std::max(primal, (s.sol.x[k] - g.sol.x[k]).cwiseAbs().maxCoeff());
    scale = std::max(scale, g.sol.x[k].cwiseAbs().maxCoeff());
    if (qp.dims.nu[k] > 0) {
      primal = std::max(primal, (s.sol.u[k] - g.sol.u[k]).cwiseAbs().maxCoeff());
      scale = std::max(scale, g.sol.u[k].cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(primal, primal_tol * (1.0 + scale)) << label;
  return primal / (1.0 + scale);
}

TEST(IpmStructure, RandomChainProblemsSameIterates) {
  Rng rng(91);
  double worst = 0.0;
  for (int trial = 0; trial < 40; ++trial) {
    ChainOptions opt;
    opt.N = 1 + trial % 15;
    opt.vary_dt = trial % 2 == 0;
    opt.cross_terms = trial % 3 != 0;
    opt.affine = trial % 4 != 1;
    opt.degenerate = trial % 5 != 4;
    opt.soft = trial % 6 != 5;
    worst = std::max(
        worst, expectSameIterates(randomChainQp(rng, opt), "chain trial " + std::to_string(trial)));
  }
  std::cout << "worst relative iterate gap between the paths: " << worst << "\n";
}

TEST(IpmStructure, RandomChainProblemsSameSolution) {
  Rng rng(92);
  double worst = 0.0;
  for (int trial = 0; trial < 40; ++trial) {
    ChainOptions opt;
    opt.N = 1 + trial % 15;
    opt.vary_dt = trial % 2 == 1;
    opt.cross_terms = trial % 3 != 1;
    opt.affine = trial % 4 != 2;
    opt.degenerate = trial % 5 != 0;
    opt.soft = trial % 6 != 0;
    opt.zero_width = false;
    // Measured worst relative primal gap 1e-11 (no degenerate constraint at these optima):
    // 1e-8 keeps a wide margin for rounding changes.
    worst = std::max(
        worst, expectSameSolution(randomChainQp(rng, opt), "chain trial " + std::to_string(trial),
                                  1e-8, 1e-10, 1e-8));
  }
  std::cout << "worst relative primal gap between the paths: " << worst << "\n";
}

TEST(IpmStructure, CmpccProblemsWithActiveTubeRows) {
  Rng rng(93);
  int withActiveRows = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 24; ++trial) {
    test::CmpccOptions opt;
    opt.N = 1 + 7 * (trial % 6);
    opt.soft = trial % 3 != 2;
    opt.min_rows = 4;
    opt.max_rows = trial % 4 == 0 ? 32 : 12;
    opt.jerk_weight = trial % 2 == 0 ? 1e-4 : 0.05;
    const OcpQp qp = test::randomCmpccQp(rng, opt);
    const std::string label = "cmpcc trial " + std::to_string(trial);
    worst = std::max(worst, expectSameIterates(qp, label));
    // No zero-width boxes here: tight tolerances converge. The flat problems (jerk weight 1e-4:
    // the cost barely curves along the reference) get the looser primal bound of
    // ipm_alglib.cpp, the others 1e-5.
    expectSameSolution(qp, label, 1e-10, 1e-12, opt.jerk_weight < 1e-3 ? 2e-3 : 1e-5);
    const PathResult s = solveWith(qp, tightSettings(true));
    double rowMultiplier = 0.0;
    for (int k = 0; k <= qp.dims.N; ++k) {
      if (qp.dims.ng[k] > 0) rowMultiplier = std::max(rowMultiplier, s.sol.lam_ug[k].maxCoeff());
    }
    if (rowMultiplier > 1e-3) ++withActiveRows;
  }
  // The set must exercise active tube rows: the margins are drawn from [0.02, 0.8] m and the
  // cost pulls off the trajectory, so a good part of the problems has a row multiplier > 1e-3.
  EXPECT_GE(withActiveRows, 8);
  std::cout << withActiveRows << " of 24 with active tube rows; worst relative iterate gap "
            << worst << "\n";
}

/// Zero-width state boxes (an equality written as a box) at the controller's tolerances.
TEST(IpmStructure, ZeroWidthBoxes) {
  Rng rng(96);
  for (int trial = 0; trial < 20; ++trial) {
    ChainOptions opt;
    opt.N = 4 + trial % 12;
    opt.cross_terms = trial % 2 == 0;
    const OcpQp qp = randomChainQp(rng, opt);
    const std::string label = "zero-width trial " + std::to_string(trial);
    IpmSettings settings = IpmSettings::robust();
    settings.tol_stationarity = settings.tol_equality = settings.tol_inequality = 1e-6;
    settings.tol_complementarity = 1e-8;
    for (bool chain : {true, false}) {
      settings.use_integrator_chain = chain;
      const PathResult r = solveWith(qp, settings);
      EXPECT_EQ(r.info.status, IpmStatus::solved) << label << " chain " << chain;
      // Scaled tolerance 1e-6 x (1 + data norm, here up to z = 100).
      EXPECT_LT(test::checkKkt(qp, r.sol).worst(), 1e-4) << label << " chain " << chain;
    }
  }
}

/// The structure is declared (OcpQp::dynamics), not detected by the solver: the check
/// (hasIntegratorChainDynamics, behind OcpQp::validate) accepts the test chains and rejects a QP
/// that only nearly has the structure; declared general, such a QP takes the general path, bit
/// for bit the same as with use_integrator_chain = false.
TEST(IpmStructure, OnlyDeclaredChainsTakeTheChainPathAndTheDeclarationIsChecked) {
  Rng rng(94);
  const OcpQp base = test::randomCmpccQp(rng, test::CmpccOptions());
  ASSERT_TRUE(hasIntegratorChainDynamics(base));
  ASSERT_TRUE(solveWith(base, tightSettings(true)).info.integrator_chain);
  Rng chain_rng(3);
  EXPECT_TRUE(hasIntegratorChainDynamics(randomChainQp(chain_rng, ChainOptions())));
  OcpQp undeclared = base;
  undeclared.dynamics = DynamicsKind::general;
  EXPECT_FALSE(solveWith(undeclared, tightSettings(true)).info.integrator_chain);
  const int stage = 7;
  std::vector<std::function<void(OcpQp&)>> breaks = {
      [&](OcpQp& qp) { qp.A[stage](4, 0) = 1e-12; },                 // coupling between axes
      [&](OcpQp& qp) { qp.A[stage](3, 4) *= 1.0 + 1e-15; },          // axes differ
      [&](OcpQp& qp) { qp.A[stage](5, 5) = 0.999; },                 // not a pure integrator
      [&](OcpQp& qp) { qp.A[stage](1, 0) = 0.01; },                  // below the diagonal
      [&](OcpQp& qp) { qp.B[stage](0, 1) = 1e-9; },                  // input coupling
      [&](OcpQp& qp) { qp.B[stage](10, 3) = -qp.B[stage](10, 3); },  // axes differ in B
  };
  for (std::size_t i = 0; i < breaks.size(); ++i) {
    OcpQp qp = base;
    breaks[i](qp);
    EXPECT_FALSE(hasIntegratorChainDynamics(qp)) << "case " << i;
    EXPECT_THROW(qp.validate(), std::invalid_argument) << "case " << i;
    qp.dynamics = DynamicsKind::general;
    EXPECT_NO_THROW(qp.validate()) << "case " << i;
    const PathResult s = solveWith(qp, tightSettings(true));
    const PathResult g = solveWith(qp, tightSettings(false));
    EXPECT_FALSE(s.info.integrator_chain) << "case " << i;
    EXPECT_EQ(s.info.status, IpmStatus::solved) << "case " << i;
    EXPECT_EQ(s.info.iterations, g.info.iterations) << "case " << i;
    const SolutionGap gap = compare(s.sol, g.sol);
    EXPECT_EQ(gap.gap, 0.0) << "case " << i;
  }
}

/// The chain path works in its own state order internally: a warm start from its own answer
/// must find that answer again (the permutation round-trips), and infeasibility is reported
/// as on the general path.
TEST(IpmStructure, WarmStartAndInfeasibilityOnTheChainPath) {
  Rng rng(95);
  test::CmpccOptions opt;
  opt.N = 20;
  const OcpQp qp = test::randomCmpccQp(rng, opt);
  IpmSettings settings = tightSettings(true);
  const PathResult cold = solveWith(qp, settings);
  ASSERT_EQ(cold.info.status, IpmStatus::solved);
  settings.warm_start = true;
  settings.warm_start_min_slack = 1e-9;
  settings.warm_start_min_complementarity = 0.0;
  OcpQpSolution sol = cold.sol;
  IpmWorkspace ws(qp.dims);
  const IpmInfo warm = solveOcpQp(qp, settings, ws, sol);
  ASSERT_EQ(warm.status, IpmStatus::solved);
  EXPECT_TRUE(warm.integrator_chain);
  EXPECT_LE(warm.iterations, 3);
  const SolutionGap gap = compare(cold.sol, sol);
  EXPECT_LT(gap.gap, 1e-6 * (1.0 + gap.scale));

  // Hard tube, and an initial velocity 50 m/s beyond what the jerk and acceleration boxes can
  // bring back inside the velocity boxes: primal infeasible on both paths.
  opt.soft = false;
  OcpQp infeasible = test::randomCmpccQp(rng, opt);
  infeasible.x0(1) += 50.0;
  for (bool chain : {true, false}) {
    const PathResult r = solveWith(infeasible, tightSettings(chain));
    EXPECT_EQ(r.info.status, IpmStatus::primal_infeasible) << chain;
    EXPECT_EQ(r.info.integrator_chain, chain);
  }
}

}  // namespace
}  // namespace cmpcc
