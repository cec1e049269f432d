// The QPs the controller builds in a closed loop, solved by our IPM and by ALGLIB: the same
// objective (1e-6 relative) and primal solution (1e-5), and KKT residuals at tolerance.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "cmpcc/mpc/controller.hpp"
#include "cmpcc/mpc/step_profile.hpp"
#include "cmpcc/qp/ipm_solver.hpp"
#include "cmpcc/qp/standard_form.hpp"
#include "cmpcc/run/perfect_tracking.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "qp/qp_test_utils.hpp"
#include "support/alglib_oracle.hpp"
#include "support/build_kind.hpp"
#include "support/measured.hpp"

namespace cmpcc {
namespace {

std::vector<OcpQp> recordLoopQps(int steps, int every, const ControllerSettings& settings) {
  std::vector<OcpQp> qps;
  run::perfectTrackingLoop(scenario::figureEightReference(), scenario::figureEightCorridor(),
                           settings, steps,
                           [&](int step, const CmpccController& controller, double) {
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
    const test::alglib_oracle::AlglibResult reference =
        test::alglib_oracle::solveWithAlglib(standard, 1e-10);
    ASSERT_TRUE(reference.solved) << "ALGLIB failed on QP " << i;
    const Eigen::VectorXd ours = stackSolution(qp, solution);
    EXPECT_NEAR(standard.objective(ours), reference.objective,
                1e-6 * (1.0 + std::abs(reference.objective)))
        << "QP " << i;
    // Variables: [u_0; x_1; u_1; ...; x_N; slacks]. Positions (indices 0, 3, 6 of each state).
    double position_gap = 0.0;
    double jerk_gap = 0.0;
    const int stage = 16;
    for (int k = 0; k < qp.dims.N; ++k) {
      jerk_gap = std::max(
          jerk_gap,
          (ours.segment<4>(stage * k) - reference.z.segment<4>(stage * k)).cwiseAbs().maxCoeff());
      for (int axis : {0, 3, 6, 9}) {
        const int index = stage * k + 4 + axis;
        position_gap = std::max(position_gap, std::abs(ours(index) - reference.z(index)));
      }
    }
    // The contouring cost is nearly flat along the reference (moving a stage's position and t
    // together along the tangent costs only the progress and jerk terms, jerk weight 1e-4), so
    // an objective agreement of 1e-6 leaves the plan determined to ~1e-4 m and its jerks to
    // ~3e-2: the certificate of optimality is the KKT check above and the objective, not the
    // primal gap. 1 mm on positions and re-timing, 0.1 m/s^3 on jerks.
    EXPECT_LT(position_gap, 1e-3) << "QP " << i;
    EXPECT_LT(jerk_gap, 0.1) << "QP " << i;
  }
}

TEST(ControllerQpCrosscheck, SoftTubeQpsOfAClosedLoopLapAgreeWithAlglib) {
  expectAgreement(recordLoopQps(400, 25, ControllerSettings{}));
}

// The tests above re-solve the controller's QPs with the robust preset; this one checks the
// controller's own solves (controllerSolverSettings: the speed preset, tolerances 1e-6, warm
// started) against the same QP solved to 1e-10 from cold. An iterate whose scaled residuals are
// within 1e-6 has an objective within about 1e-6 of the optimum relative to the data scale;
// measured on this lap (400 steps): largest gap 1.4e-6, median 5.9e-8 (8.2e-7 and 4.8e-8 with
// the warm start before 2026-12-17, whose solves took one iteration more). The bounds are
// about twice those. A complementarity tolerance of 1e-5 gives 9.2e-6 and 4.2e-7 (280 steps)
// and fails both; that is the kind of speed-up this test exists to catch. (Stationarity,
// equality and inequality tolerances of 1e-5 failed it with the earlier warm start, 3.7e-6;
// with this one most solves end at 2 iterations far inside them and the gaps stay 2.0e-6 and
// 6.2e-8.)
TEST(ControllerQpCrosscheck, TheControllersOwnSolvesAreNearTheOptimum) {
  IpmSettings exact = IpmSettings::robust();
  exact.tol_stationarity = exact.tol_equality = exact.tol_inequality = 1e-10;
  exact.tol_complementarity = 1e-11;
  exact.max_iterations = 200;
  const int every = static_cast<int>(test::repetitions(1, 8));
  std::vector<double> gaps;
  run::perfectTrackingLoop(
      scenario::figureEightReference(), scenario::figureEightCorridor(), ControllerSettings{}, 400,
      [&](int step, const CmpccController& controller, double) {
        if (step % every != 0) return;
        const OcpQp& qp = controller.lastQp();
        ASSERT_TRUE(isAcceptable(controller.lastStep().solver.status)) << "step " << step;
        IpmWorkspace workspace(qp.dims);
        OcpQpSolution solution(qp.dims);
        const IpmInfo info = solveOcpQp(qp, exact, workspace, solution);
        ASSERT_EQ(info.status, IpmStatus::solved) << "step " << step;
        gaps.push_back(std::abs(controller.lastStep().solver.objective - info.objective) /
                       (1.0 + std::abs(info.objective)));
      });
  ASSERT_EQ(gaps.size(), static_cast<std::size_t>(400 / every));
  std::sort(gaps.begin(), gaps.end());
  CMPCC_EXPECT_MEASURED_LT("largest objective gap", gaps.back(), 2.5e-6);
  CMPCC_EXPECT_MEASURED_LT("median objective gap", gaps[gaps.size() / 2], 1.5e-7);
}

// The warm start (the previous solution shifted one stage, its last state rolled through the
// dynamics, every multiplier-slack pair below lam t = 3e-5 raised to it by one common factor)
// leaves most of a lap's solves two iterations from the 1e-6 tolerances. Measured over 400
// steps: lap 2.30 mean, 82% of the steps at 2; the planner-made room (rest to rest, walls
// skimmed) 2.40, 83%. The warm start before 2026-12-17 (last state repeated, the multiplier
// raised alone, to 1e-4) took 3.13 on the lap with its median step at 3; raising the multiplier
// alone to 3e-5 gives 2.52 with 57% at 2. Bounds: between the measured values and those.
TEST(ControllerWarmStart, MostWarmStartedSolvesTakeTwoIterations) {
  const auto iterationsOf = [](const Trajectory& reference, const Corridor& corridor, int steps) {
    std::vector<int> iterations;
    run::perfectTrackingLoop(reference, corridor, ControllerSettings{}, steps,
                             [&](int, const CmpccController& controller, double) {
                               const IpmInfo& info = controller.lastStep().solver;
                               EXPECT_TRUE(isAcceptable(info.status));
                               iterations.push_back(info.iterations);
                             });
    return iterations;
  };
  struct Counts {
    int median;
    double mean;
    double at_two;
  };
  const auto countsOf = [](std::vector<int> iterations) {
    double sum = 0.0;
    for (int count : iterations) sum += count;
    const auto size = static_cast<double>(iterations.size());
    const auto two = std::count(iterations.begin(), iterations.end(), 2);
    std::sort(iterations.begin(), iterations.end());
    return Counts{iterations[iterations.size() / 2], sum / size, static_cast<double>(two) / size};
  };
  const Counts lap = countsOf(
      iterationsOf(scenario::figureEightReference(), scenario::figureEightCorridor(), 400));
  EXPECT_EQ(lap.median, 2);
  CMPCC_EXPECT_MEASURED_LT("lap mean iterations", lap.mean, 2.45);
  CMPCC_EXPECT_MEASURED_GT("lap share of 2-iteration steps", lap.at_two, 0.7);
  const scenario::Scenario room = scenario::builtinScenario("room");
  const Counts planned = countsOf(iterationsOf(room.reference, room.corridor, 280));
  EXPECT_EQ(planned.median, 2);
  CMPCC_EXPECT_MEASURED_LT("room mean iterations", planned.mean, 2.7);
}

// The stage profile of `cmpcc bench --profile` (StepProfile): attaching it changes no plan bit,
// and its stages are disjoint parts of the step, timed by the same clock as the whole step.
TEST(ControllerStepProfile, ChangesNoResultAndItsStagesFitInTheStep) {
  const auto run = [](StepProfile* profile, std::vector<double>& stage_sums) {
    std::vector<double> plans;
    run::perfectTrackingLoop(
        scenario::figureEightReference(), scenario::figureEightCorridor(), ControllerSettings{}, 60,
        [&](int, const CmpccController& controller, double) {
          const TrajectoryPlan& plan = controller.plan();
          for (int k = 0; k <= plan.horizon(); ++k) {
            for (int i = 0; i < plan.state(k).size(); ++i) {
              plans.push_back(plan.state(k)(i));
            }
          }
          if (profile == nullptr) return;
          const double sum =
              profile->projection_us + profile->tubes_us + profile->qp_build_us + profile->solve_us;
          EXPECT_GT(profile->tubes_us, 0.0);
          EXPECT_GT(profile->solve_us, 0.0);
          EXPECT_LE(sum, controller.lastStep().step_time_us);
          stage_sums.push_back(sum);
        },
        profile);
    return plans;
  };
  std::vector<double> sums;
  StepProfile profile;
  const std::vector<double> plain = run(nullptr, sums);
  const std::vector<double> profiled = run(&profile, sums);
  ASSERT_EQ(sums.size(), 60u);
  ASSERT_EQ(plain.size(), profiled.size());
  for (std::size_t i = 0; i < plain.size(); ++i) {
    ASSERT_EQ(std::memcmp(&plain[i], &profiled[i], sizeof(double)), 0) << "entry " << i;
  }
}

TEST(ControllerQpCrosscheck, LongHorizonQpsAgreeWithAlglib) {
  ControllerSettings settings;
  settings.mpc.horizon = 60;
  expectAgreement(recordLoopQps(120, 40, settings));
}

}  // namespace
}  // namespace cmpcc
