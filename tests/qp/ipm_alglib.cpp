// Agreement of the IPM with ALGLIB's sparse interior-point QP solver on seeded random problems:
// 200 of the CMPCC shape (nx = 12, nu = 4) and a set of general shapes.

#include <gtest/gtest.h>

#include "cmpcc/qp/ipm_solver.hpp"
#include "qp_test_utils.hpp"

namespace cmpcc {
namespace {

using test::Rng;

/// At a degenerate constraint (multiplier and slack both ~0 at the optimum) an interior point
/// stops with both ~sqrt(mu): mu = 1e-11 left trial 47 (N = 40) 8.6e-5 from the optimum with
/// one floating-point order and 2e-7 with another (both paths converge to ALGLIB's point to
/// 7e-9 when pushed further), so the 1e-5 primal comparison needs mu <= 1e-12 (worst ratio to
/// the tolerance then 0.43 over the 200 problems, both paths).
IpmSettings tightSettings() {
  IpmSettings s = IpmSettings::robust();
  s.tol_stationarity = s.tol_equality = s.tol_inequality = 1e-9;
  s.tol_complementarity = 1e-12;
  s.max_iterations = 100;
  return s;
}

/// `primal_tol` is relative to 1 + |z_ref|_inf. The CMPCC cost is nearly flat along the
/// reference (only R = 1e-4 I on the jerks curves it), so a 1e-9 objective difference moves the
/// jerks by ~sqrt(2e-9 / 1e-4) = 4e-3: ALGLIB's answer is not accurate to 1e-5 there. Those
/// problems get a looser primal bound plus the check that our objective is not worse.
void expectAgreement(const OcpQp& qp, const std::string& label, double primal_tol = 1e-5) {
  IpmSolver solver(qp.dims, tightSettings());
  OcpQpSolution sol(qp.dims);
  const IpmInfo& info = solver.solve(qp, sol);
  ASSERT_EQ(info.status, IpmStatus::solved)
      << label << ": " << toString(info.status) << " after " << info.iterations << " iterations";
  const test::KktResiduals kkt = test::checkKkt(qp, sol);
  EXPECT_LT(kkt.worst(), 1e-7) << label << ": stat " << kkt.stationarity << " eq " << kkt.equality
                               << " ineq " << kkt.inequality << " dual " << kkt.dual_feasibility
                               << " comp " << kkt.complementarity;
  const StandardFormQp sf = toStandardForm(qp);
  const Eigen::VectorXd z = stackSolution(qp, sol);
  EXPECT_NEAR(sf.objective(z), info.objective, 1e-9 * (1.0 + std::abs(info.objective))) << label;
  const test::AlglibResult ref = test::solveWithAlglib(sf);
  ASSERT_GT(ref.termination, 0) << label;
  EXPECT_NEAR(info.objective, ref.objective, 1e-6 * (1.0 + std::abs(ref.objective))) << label;
  const double scale = 1.0 + ref.z.cwiseAbs().maxCoeff();
  EXPECT_LT((z - ref.z).cwiseAbs().maxCoeff(), primal_tol * scale) << label;
  EXPECT_LE(info.objective, ref.objective + 1e-9 * (1.0 + std::abs(ref.objective))) << label;
}

TEST(IpmAlglib, CmpccShapedRandomProblems) {
  Rng rng(20240601);
  const int horizons[] = {1, 2, 5, 10, 20, 40};
  for (int trial = 0; trial < 200; ++trial) {
    test::CmpccOptions opt;
    opt.N = horizons[trial % 6];
    opt.soft = trial % 4 != 3;  // a quarter with hard tube rows
    opt.min_rows = 4;
    opt.max_rows = trial % 10 == 0 ? 64 : 12;
    // Odd trials: jerk weight 0.05, well-conditioned enough for a 1e-5 primal comparison.
    const bool flat = trial % 2 == 0;
    opt.jerk_weight = flat ? 1e-4 : 0.05;
    const OcpQp qp = test::randomCmpccQp(rng, opt);
    expectAgreement(qp, "cmpcc trial " + std::to_string(trial) + " N " + std::to_string(opt.N),
                    flat ? 2e-3 : 1e-5);
  }
}

TEST(IpmAlglib, GeneralShapedRandomProblems) {
  Rng rng(77);
  for (int trial = 0; trial < 40; ++trial) {
    const int N = rng.integer(1, 15);
    const OcpQp qp = test::randomGeneralQp(rng, N, trial % 2 == 1);
    expectAgreement(qp, "general trial " + std::to_string(trial));
  }
}

}  // namespace
}  // namespace cmpcc
