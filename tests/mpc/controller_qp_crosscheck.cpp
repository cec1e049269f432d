// The QPs the controller builds in a closed loop, solved by our IPM and by ALGLIB: the same
// objective (1e-6 relative) and primal solution (1e-5), and KKT residuals at tolerance.

#include <gtest/gtest.h>

#include <vector>

#include "cmpcc/mpc/controller.hpp"
#include "cmpcc/qp/ipm_solver.hpp"
#include "cmpcc/qp/standard_form.hpp"
#include "cmpcc/run/alglib_qp.hpp"
#include "cmpcc/run/perfect_tracking.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "qp/qp_test_utils.hpp"

namespace cmpcc {
namespace {

std::vector<OcpQp> recordLoopQps(int steps, int every, const ControllerSettings& settings) {
  std::vector<OcpQp> qps;
  run::perfectTrackingLoop(scenario::figureEightReference(), scenario::figureEightCorridor(),
                           settings, steps, [&](int step, const CmpccController& controller) {
                             if (step % every == 0) qps.push_back(controller.lastQp());
                           });
  return qps;
}

void expectAgreement(const std::vector<OcpQp>& qps) {
  ASSERT_FALSE(qps.empty());
  for (std::size_t i = 0; i < qps.size(); ++i) {
    const OcpQp& qp = qps[i];
    IpmSolver solver(qp.dims, IpmSettings::robust());
    OcpQpSolution solution(qp.dims);
    const IpmInfo& info = solver.solve(qp, solution);
    ASSERT_EQ(info.status, IpmStatus::solved) << "QP " << i << ": " << toString(info.status);
    const test::KktResiduals kkt = test::checkKkt(qp, solution);
    // Residual tolerances: the solver's 1e-8 scaled by (1 + data norm), data norms here below
    // 1e3 (the slack weight): 1e-5 absolute covers them.
    EXPECT_LT(kkt.worst(), 1e-5) << "QP " << i;

    const StandardFormQp standard = toStandardForm(qp);
    const run::AlglibResult reference = run::solveWithAlglib(standard, 1e-10);
    ASSERT_TRUE(reference.solved) << "ALGLIB failed on QP " << i;
    const Eigen::VectorXd ours = stackSolution(qp, solution);
    EXPECT_NEAR(standard.objective(ours), reference.objective,
                1e-6 * (1.0 + std::abs(reference.objective)))
        << "QP " << i;
    EXPECT_LT((ours - reference.z).cwiseAbs().maxCoeff(), 1e-5) << "QP " << i;
  }
}

TEST(ControllerQpCrosscheck, SoftTubeQpsOfAClosedLoopLapAgreeWithAlglib) {
  expectAgreement(recordLoopQps(400, 25, ControllerSettings{}));
}

TEST(ControllerQpCrosscheck, LongHorizonQpsAgreeWithAlglib) {
  ControllerSettings settings;
  settings.mpc.horizon = 60;
  expectAgreement(recordLoopQps(120, 40, settings));
}

}  // namespace
}  // namespace cmpcc
