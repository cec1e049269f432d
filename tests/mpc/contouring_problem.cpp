// The QP that ContouringProblem builds, entry by entry, against a small case derived by hand from
// the formulation in contouring_problem.hpp (N = 5, dt = 0.1, one tube with three rows):
// dynamics, the contouring cost as a function of the stage vector, every box bound, the tube rows
// and their padding, the soft-tube weights, and the t0 shift in and out of the QP.

#include "cmpcc/mpc/contouring_problem.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace cmpcc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kHorizon = 5;
constexpr double kDt = 0.1;
constexpr double kT0 = 12.5;  // absolute reference time of the initial state

MpcSettings smallSettings() {
  MpcSettings settings;
  settings.dt = kDt;
  settings.horizon = kHorizon;
  settings.progress_weight = 0.3;
  settings.jerk_weight = 0.02;
  settings.velocity_limit = Eigen::Vector3d(1.0, 2.0, 3.0);
  settings.acceleration_limit = Eigen::Vector3d(4.0, 5.0, 6.0);
  settings.jerk_limit = Eigen::Vector3d(7.0, 8.0, 9.0);
  settings.progress_rate_min = -0.2;
  settings.progress_rate_max = 1.5;
  settings.progress_acceleration_limit = 3.0;
  settings.progress_jerk_limit = 11.0;
  settings.tube_slack_weight = 40.0;
  settings.terminal_velocity_constraint = true;
  settings.terminal_velocity_margin = 0.25;
  settings.terminal_velocity_slack_weight = 60.0;
  settings.progress_rate_weight = 0.7;
  // The hand-made tubes below have no vertices, so the margin does not apply to them; its own
  // test builds slices with vertices.
  settings.tube_margin = 0.05;
  return settings;
}

// Stage k linearised at theta_k = t0 + 0.1 k + 0.02 on a slanted line.
StageLinearization stageAt(int k) {
  StageLinearization stage;
  stage.theta = kT0 + 0.1 * k + 0.02;
  stage.tangent = Eigen::Vector3d(0.8, -0.5, 0.1 * k);
  stage.position = Eigen::Vector3d(1.0 + 0.08 * k, 2.0 - 0.05 * k, 0.5);
  return stage;
}

// Three rows by hand (the problem reads C, b and the row count only).
PolygonTube threeRowTube(int k) {
  PolygonTube tube;
  tube.status = TubeStatus::ok;
  tube.C.resize(3, 3);
  tube.b.resize(3);
  tube.C << 0.0, 1.0, 0.0, 0.0, -0.6, 0.8, 0.6, 0.0, -0.8;
  tube.b << 2.5 + k, 0.75, -0.25 * k;
  return tube;
}

struct Built {
  std::vector<StageLinearization> stages;
  std::vector<PolygonTube> tubes;
  MpcState initial;
};

Built inputs(int empty_tube_stage) {
  Built built;
  built.stages.resize(kHorizon + 1);
  built.tubes.resize(kHorizon + 1);
  for (int k = 1; k <= kHorizon; ++k) {
    built.stages[k] = stageAt(k);
    if (k != empty_tube_stage) built.tubes[k] = threeRowTube(k);
  }
  built.initial << 1.0, 0.2, -0.1, 2.0, -0.3, 0.05, 0.5, 0.0, 0.01, kT0, 0.9, 0.02;
  return built;
}

TEST(ContouringProblem, DimsDynamicsAndJerkTermsAreTheTripleIntegrator) {
  ContouringProblem problem(smallSettings(), 4);
  // The structure is declared for the solver's integrator-chain path, and it holds.
  EXPECT_EQ(problem.qp().dynamics, DynamicsKind::integrator_chain);
  EXPECT_TRUE(hasIntegratorChainDynamics(problem.qp()));
  const OcpQp& qp = problem.qp();
  ASSERT_EQ(qp.dims.N, kHorizon);
  for (int k = 0; k <= kHorizon; ++k) {
    EXPECT_EQ(qp.dims.nx[k], 12);
    EXPECT_EQ(qp.dims.nu[k], k < kHorizon ? 4 : 0);
    EXPECT_EQ(qp.dims.nbu[k], k < kHorizon ? 4 : 0);
    EXPECT_EQ(qp.dims.nbx[k], k == 0 ? 0 : 9);
    // Four tube rows per stage, and at k = N the three terminal velocity rows after them.
    EXPECT_EQ(qp.dims.ng[k], k == 0 ? 0 : 4 + (k == kHorizon ? 3 : 0));
    EXPECT_EQ(qp.dims.ns[k], k == 0 ? 0 : 4 + (k == kHorizon ? 3 : 0));
  }
  // Per axis, dt = 0.1: A = [[1, 0.1, 0.005], [0, 1, 0.1], [0, 0, 1]], B = [1/6000, 0.005, 0.1].
  Eigen::Matrix3d a;
  a << 1.0, 0.1, 0.005, 0.0, 1.0, 0.1, 0.0, 0.0, 1.0;
  const Eigen::Vector3d b(1.0 / 6000.0, 0.005, 0.1);
  for (int k = 0; k < kHorizon; ++k) {
    for (int row_axis = 0; row_axis < 4; ++row_axis) {
      for (int col_axis = 0; col_axis < 4; ++col_axis) {
        const Eigen::Matrix3d block = qp.A[k].block<3, 3>(3 * row_axis, 3 * col_axis);
        const Eigen::Matrix3d expected = row_axis == col_axis ? a : Eigen::Matrix3d::Zero();
        EXPECT_LT((block - expected).cwiseAbs().maxCoeff(), 1e-15) << k << " " << row_axis;
        const Eigen::Vector3d column = qp.B[k].block<3, 1>(3 * row_axis, col_axis);
        const Eigen::Vector3d expected_b = row_axis == col_axis ? b : Eigen::Vector3d::Zero();
        EXPECT_LT((column - expected_b).cwiseAbs().maxCoeff(), 1e-15) << k << " " << row_axis;
      }
    }
    EXPECT_TRUE(qp.b[k].isZero(0.0));
    // Cost w |u|^2 = 1/2 u' (2 w I) u, w = 0.02; no cross term, no linear term.
    EXPECT_TRUE(qp.R[k].isApprox(0.04 * Eigen::Matrix4d::Identity(), 1e-15));
    EXPECT_TRUE(qp.S[k].isZero(0.0));
    EXPECT_TRUE(qp.r[k].isZero(0.0));
    EXPECT_EQ(qp.idxbu[k], (std::vector<int>{0, 1, 2, 3}));
    EXPECT_EQ(qp.lbu[k], Eigen::Vector4d(-7.0, -8.0, -9.0, -11.0));
    EXPECT_EQ(qp.ubu[k], Eigen::Vector4d(7.0, 8.0, 9.0, 11.0));
  }
}

TEST(ContouringProblem, StageCostIsTheLinearisedContouringErrorMinusProgress) {
  ContouringProblem problem(smallSettings(), 4);
  const Built built = inputs(-1);
  problem.update(built.initial, built.stages, built.tubes, kT0 - 0.1, kT0 + 7.0);
  const OcpQp& qp = problem.qp();
  // Stage 0 carries no state cost (x_0 is given).
  EXPECT_TRUE(qp.Q[0].isZero(0.0));
  EXPECT_TRUE(qp.q[0].isZero(0.0));
  std::mt19937_64 generator(11);
  std::uniform_real_distribution<double> uniform(-3.0, 3.0);
  for (int k = 1; k <= kHorizon; ++k) {
    const StageLinearization& stage = built.stages[k];
    const Eigen::Vector3d g = stage.tangent;
    // Hand-derived entries: |pos - g tau - c|^2 has Hessian 2 on each position, -2 g_i between
    // position i and tau, 2 |g|^2 on tau; c = p(theta) - g (theta - t0).
    const Eigen::Vector3d c = stage.position - g * (stage.theta - kT0);
    const int position[3] = {0, 3, 6};
    for (int i = 0; i < 3; ++i) {
      EXPECT_DOUBLE_EQ(qp.Q[k](position[i], position[i]), 2.0);
      EXPECT_DOUBLE_EQ(qp.Q[k](position[i], 9), -2.0 * g(i));
      EXPECT_DOUBLE_EQ(qp.Q[k](9, position[i]), -2.0 * g(i));
      EXPECT_NEAR(qp.q[k](position[i]), -2.0 * c(i), 1e-13);
    }
    EXPECT_NEAR(qp.Q[k](9, 9), 2.0 * g.squaredNorm(), 1e-14);
    EXPECT_NEAR(qp.q[k](9), 2.0 * g.dot(c), 1e-13);
    // -rho vt + w (vt - 1)^2 = 1/2 (2 w) vt^2 - (rho + 2 w) vt + w, rho 0.3, w 0.7.
    EXPECT_DOUBLE_EQ(qp.Q[k](10, 10), 1.4);
    EXPECT_DOUBLE_EQ(qp.q[k](10), -0.3 - 1.4);
    // Nothing else: the velocities, accelerations and at are free of cost.
    EXPECT_EQ((qp.Q[k].array() != 0.0).count(), 3 + 6 + 1 + 1) << "stage " << k;
    EXPECT_TRUE(qp.Q[k].isApprox(qp.Q[k].transpose(), 0.0));
    // As a function: 1/2 z'Qz + q'z equals, up to the constant |c|^2, the squared distance from
    // the position to the linearised reference point p(theta) + g (t0 + tau - theta), minus
    // rho vt, at any stage vector z.
    for (int trial = 0; trial < 5; ++trial) {
      Eigen::VectorXd z(12);
      for (int i = 0; i < 12; ++i) z(i) = uniform(generator);
      const Eigen::Vector3d pos(z(0), z(3), z(6));
      const Eigen::Vector3d linearised = stage.position + g * (kT0 + z(9) - stage.theta);
      const double expected =
          (pos - linearised).squaredNorm() - 0.3 * z(10) + 0.7 * (z(10) - 1.0) * (z(10) - 1.0);
      const double built_cost = 0.5 * z.dot(qp.Q[k] * z) + qp.q[k].dot(z) + c.squaredNorm() + 0.7;
      EXPECT_NEAR(built_cost, expected, 1e-11) << "stage " << k;
    }
  }
}

// The clock term w (t0 + tau_k - clock_k)^2, clock_k = clock + k dt (contouring_problem.hpp):
// on z = (..., tau, ...) it is 1/2 (2 w) tau^2 + 2 w (t0 - clock_k) tau + const, so against the
// same problem without a clock it adds exactly 2 w to Q(tau, tau) and 2 w (t0 - clock_k) to
// q(tau), and nothing else. Here w = 0.8 and the clock runs 0.3 s ahead of the reference time t0:
// t0 - clock_k = -(0.3 + 0.1 k).
TEST(ContouringProblem, ClockTermDrawsEachStageTowardsItsClockTime) {
  MpcSettings settings = smallSettings();
  settings.clock_weight = 0.8;
  constexpr double kClockAhead = 0.3;
  const Built built = inputs(-1);
  ContouringProblem clocked(settings, 4);
  clocked.update(built.initial, built.stages, built.tubes, -kInf, kInf, kT0 + kClockAhead);
  ContouringProblem unclocked(settings, 4);
  unclocked.update(built.initial, built.stages, built.tubes, -kInf, kInf);
  const OcpQp& with = clocked.qp();
  const OcpQp& without = unclocked.qp();
  std::mt19937_64 generator(5);
  std::uniform_real_distribution<double> uniform(-3.0, 3.0);
  for (int k = 1; k <= kHorizon; ++k) {
    const double lead = kClockAhead + kDt * k;  // clock_k - t0
    // Q(9,9) is 2 |g|^2 + 1.6 <= 4: a few ulp of 4; q(9) sums two terms of size ~10: 1e-13.
    EXPECT_NEAR(with.Q[k](9, 9) - without.Q[k](9, 9), 2.0 * 0.8, 1e-14) << "stage " << k;
    EXPECT_NEAR(with.q[k](9) - without.q[k](9), -2.0 * 0.8 * lead, 1e-13) << "stage " << k;
    Eigen::MatrixXd q_difference = with.Q[k] - without.Q[k];
    q_difference(9, 9) = 0.0;
    Eigen::VectorXd g_difference = with.q[k] - without.q[k];
    g_difference(9) = 0.0;
    EXPECT_TRUE(q_difference.isZero(0.0)) << "stage " << k;
    EXPECT_TRUE(g_difference.isZero(0.0)) << "stage " << k;
    // As a function of the stage vector: the added cost is 0.8 (tau - lead)^2 minus its
    // constant 0.8 lead^2, at any z.
    for (int trial = 0; trial < 5; ++trial) {
      Eigen::VectorXd z(12);
      for (int i = 0; i < 12; ++i) z(i) = uniform(generator);
      const double added = 0.5 * z.dot((with.Q[k] - without.Q[k]) * z) +
                           (with.q[k] - without.q[k]).dot(z) + 0.8 * lead * lead;
      EXPECT_NEAR(added, 0.8 * (z(9) - lead) * (z(9) - lead), 1e-12) << "stage " << k;
    }
  }
  // No clock time (NaN, the default) or a zero weight: no clock term.
  settings.clock_weight = 0.0;
  ContouringProblem weightless(settings, 4);
  weightless.update(built.initial, built.stages, built.tubes, -kInf, kInf, kT0 + kClockAhead);
  for (int k = 1; k <= kHorizon; ++k) {
    EXPECT_EQ(weightless.qp().Q[k], without.Q[k]) << "stage " << k;
    EXPECT_EQ(weightless.qp().q[k], without.q[k]) << "stage " << k;
  }
}

TEST(ContouringProblem, BoxBoundsInTheDocumentedOrderWithTheTerminalVelocityBound) {
  MpcSettings bounded = smallSettings();
  bounded.bound_time = true;
  ContouringProblem problem(bounded, 4);
  const Built built = inputs(-1);
  problem.update(built.initial, built.stages, built.tubes, kT0 - 0.1, kT0 + 7.0);
  const OcpQp& qp = problem.qp();
  for (int k = 1; k <= kHorizon; ++k) {
    // vx, ax, vy, ay, vz, az, tau, vt, at.
    EXPECT_EQ(qp.idxbx[k], (std::vector<int>{1, 2, 4, 5, 7, 8, 9, 10, 11}));
    Eigen::VectorXd lower(9), upper(9);
    lower << -1.0, -4.0, -2.0, -5.0, -3.0, -6.0, -0.1, -0.2, -3.0;
    upper << 1.0, 4.0, 2.0, 5.0, 3.0, 6.0, 7.0, 1.5, 3.0;
    EXPECT_LT((qp.lbx[k] - lower).cwiseAbs().maxCoeff(), 1e-12) << "stage " << k;
    EXPECT_LT((qp.ubx[k] - upper).cwiseAbs().maxCoeff(), 1e-12) << "stage " << k;
  }
  // The terminal velocity bound is three soft rows after the tube's at k = N:
  // |v_i| <= min(limit_i, |g_i(theta_N)| + margin), g = (0.8, -0.5, 0.5), margin 0.25:
  // x 1.0 (limit), y 0.75, z 0.75, each with the L1 weight 60.
  const Eigen::Vector3d limit(1.0, 0.75, 0.75);
  const int velocity[3] = {1, 4, 7};
  for (int i = 0; i < 3; ++i) {
    Eigen::VectorXd row = Eigen::VectorXd::Zero(12);
    row(velocity[i]) = 1.0;
    EXPECT_EQ(Eigen::VectorXd(qp.C[kHorizon].row(4 + i).transpose()), row) << i;
    EXPECT_NEAR(qp.lg[kHorizon](4 + i), -limit(i), 1e-12);
    EXPECT_NEAR(qp.ug[kHorizon](4 + i), limit(i), 1e-12);
    EXPECT_EQ(qp.idxs[kHorizon][4 + i], 4 + i);
    EXPECT_EQ(qp.zs[kHorizon](4 + i), 60.0);
  }
  // No time bounds given: tau is free.
  problem.update(built.initial, built.stages, built.tubes, -kInf, kInf);
  for (int k = 1; k <= kHorizon; ++k) {
    EXPECT_EQ(problem.qp().lbx[k](6), -kInf);
    EXPECT_EQ(problem.qp().ubx[k](6), kInf);
  }
  // By default (bound_time off) the given bounds are not used either: an open reference holds
  // its end point beyond its end.
  ContouringProblem unbounded(smallSettings(), 4);
  unbounded.update(built.initial, built.stages, built.tubes, kT0 - 0.1, kT0 + 7.0);
  for (int k = 1; k <= kHorizon; ++k) {
    EXPECT_EQ(unbounded.qp().lbx[k](6), -kInf);
    EXPECT_EQ(unbounded.qp().ubx[k](6), kInf);
  }
}

// A rectangle slice |x| <= 1, |y| <= half_height in the plane z = 0, with its vertices.
PolygonTube rectangleTube(double half_height) {
  PolygonTube tube;
  tube.status = TubeStatus::ok;
  tube.C.resize(4, 3);
  tube.b.resize(4);
  tube.C << 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0;
  tube.b << 1.0, 1.0, half_height, half_height;
  tube.vertices.resize(4, 3);
  tube.vertices << 1.0, half_height, 0.0, -1.0, half_height, 0.0, -1.0, -half_height, 0.0, 1.0,
      -half_height, 0.0;
  return tube;
}

TEST(ContouringProblem, TubeRowsKeepTheMarginAndTheMiddleOfANarrowSlice) {
  ContouringProblem problem(smallSettings(), 4);
  Built built = inputs(-1);
  for (int k = 1; k <= kHorizon; ++k) built.tubes[k] = rectangleTube(k == 2 ? 0.02 : 0.5);
  problem.update(built.initial, built.stages, built.tubes, -kInf, kInf);
  const OcpQp& qp = problem.qp();
  // Wide slice: every row moves in by the 0.05 m margin.
  EXPECT_DOUBLE_EQ(qp.ug[1](0), 0.95);
  EXPECT_DOUBLE_EQ(qp.ug[1](2), 0.45);
  // 4 cm tall slice: the margin is limited to the 2 cm from its centroid to the nearest edge, so
  // the plan is held on the middle line y = 0.
  EXPECT_DOUBLE_EQ(qp.ug[2](0), 0.98);
  EXPECT_DOUBLE_EQ(qp.ug[2](2), 0.0);
  EXPECT_DOUBLE_EQ(qp.ug[2](3), 0.0);
}

TEST(ContouringProblem, TubeRowsOnThePositionsPaddedWithInactiveRowsAndSoftened) {
  ContouringProblem problem(smallSettings(), 4);
  const int empty_stage = 3;
  const Built built = inputs(empty_stage);
  problem.update(built.initial, built.stages, built.tubes, -kInf, kInf);
  const OcpQp& qp = problem.qp();
  for (int k = 1; k <= kHorizon; ++k) {
    const PolygonTube expected = threeRowTube(k);
    for (int row = 0; row < 4; ++row) {
      const bool used = row < 3 && k != empty_stage;
      Eigen::VectorXd c = Eigen::VectorXd::Zero(12);
      if (used) {
        c(0) = expected.C(row, 0);
        c(3) = expected.C(row, 1);
        c(6) = expected.C(row, 2);
      }
      EXPECT_EQ(Eigen::VectorXd(qp.C[k].row(row).transpose()), c) << k << " " << row;
      EXPECT_TRUE(qp.D[k].row(row).isZero(0.0));
      EXPECT_EQ(qp.lg[k](row), -kInf);
      EXPECT_EQ(qp.ug[k](row), used ? expected.b(row) : kInf) << k << " " << row;
    }
    // Every tube row soft with the L1 weight only.
    for (int row = 0; row < 4; ++row) {
      EXPECT_EQ(qp.idxs[k][row], row);
      EXPECT_EQ(qp.zs[k](row), 40.0);
    }
    EXPECT_TRUE(qp.Zs[k].isZero(0.0));
  }
  // A tube with more rows than the capacity keeps the first `capacity` rows.
  ContouringProblem narrow(smallSettings(), 2);
  narrow.update(built.initial, built.stages, built.tubes, -kInf, kInf);
  EXPECT_EQ(narrow.qp().dims.ng[1], 2);
  EXPECT_EQ(narrow.qp().ug[1](1), threeRowTube(1).b(1));
}

TEST(ContouringProblem, HardOrNoTubeChangesOnlyTheRows) {
  MpcSettings hard = smallSettings();
  hard.soft_tube = false;
  ContouringProblem hard_problem(hard, 4);
  MpcSettings none = smallSettings();
  none.tube_constraints = false;
  ContouringProblem free_problem(none, 4);
  const Built built = inputs(-1);
  hard_problem.update(built.initial, built.stages, built.tubes, -kInf, kInf);
  free_problem.update(built.initial, built.stages, built.tubes, -kInf, kInf);
  for (int k = 1; k <= kHorizon; ++k) {
    // The terminal velocity rows (3 at k = N) stay soft whatever the tube.
    const int terminal = k == kHorizon ? 3 : 0;
    EXPECT_EQ(hard_problem.qp().dims.ng[k], 4 + terminal);
    EXPECT_EQ(hard_problem.qp().dims.ns[k], terminal);
    EXPECT_EQ(hard_problem.qp().ug[k](0), threeRowTube(k).b(0));
    EXPECT_EQ(free_problem.qp().dims.ng[k], terminal);
    EXPECT_EQ(free_problem.qp().dims.ns[k], terminal);
    EXPECT_EQ(hard_problem.qp().Q[k], free_problem.qp().Q[k]);
    EXPECT_EQ(hard_problem.qp().ubx[k], free_problem.qp().ubx[k]);
  }
}

// A solution of one update warm-starts the next: one stage on, and its tau, relative to the
// earlier t0, made relative to the new one, so the absolute re-timing is kept.
TEST(ContouringProblem, AWarmStartMovesTheReTimingToTheNewReferenceTime) {
  ContouringProblem problem(smallSettings(), 4);
  Built built = inputs(-1);
  problem.update(built.initial, built.stages, built.tubes, -kInf, kInf);
  OcpQpSolution solution(problem.qp().dims);
  for (int k = 0; k <= kHorizon; ++k) {
    solution.x[k].setConstant(0.5 * k);
    solution.x[k](kAxisT) = 0.1 * k;
  }
  constexpr double kLater = 0.3;
  built.initial(kAxisT) += kLater;
  problem.update(built.initial, built.stages, built.tubes, -kInf, kInf);
  problem.shiftWarmStart(solution);
  for (int k = 0; k < kHorizon; ++k) {
    EXPECT_EQ(solution.x[k](kAxisX), 0.5 * (k + 1)) << k;
    // 0.1 (k + 1) relative to kT0 is 0.1 (k + 1) - 0.3 relative to kT0 + 0.3. The new t0 is
    // rounded to the spacing of kT0, and the offset and the shift round once each: 4 ulp of kT0.
    const double tolerance = 4.0 * std::numeric_limits<double>::epsilon() * (std::abs(kT0) + 1.0);
    EXPECT_NEAR(solution.x[k](kAxisT), 0.1 * (k + 1) - kLater, tolerance) << k;
  }
}

// The shifted guess is a roll-out of its inputs: the last stage is the repeated last input
// rolled through the dynamics, not the repeated last state (which misses the last dynamics row
// by a step of velocity and acceleration). Values below 10 and A's entries below 1 in a sum of
// 16 terms: 1e-12 is a few hundred ulp of the largest value.
TEST(ContouringProblem, AShiftedWarmStartSatisfiesEveryDynamicsRow) {
  ContouringProblem problem(smallSettings(), 4);
  Built built = inputs(-1);
  problem.update(built.initial, built.stages, built.tubes, -kInf, kInf);
  const OcpQp& qp = problem.qp();
  OcpQpSolution solution(qp.dims);
  solution.x[0] = qp.x0;
  solution.x[0].head<9>() << 0.3, 2.0, -1.0, -0.2, 1.5, 0.5, 1.0, -0.4, 0.8;
  for (int k = 0; k < kHorizon; ++k) {
    solution.u[k] << 1.0 - 0.3 * k, 0.2 * k, -0.5, 0.1;
    solution.x[k + 1] = qp.A[k] * solution.x[k] + qp.B[k] * solution.u[k] + qp.b[k];
  }
  built.initial = solution.x[1];
  built.initial(kAxisT) += kT0;
  problem.update(built.initial, built.stages, built.tubes, -kInf, kInf);
  problem.shiftWarmStart(solution);
  for (int k = 0; k < kHorizon; ++k) {
    const Eigen::VectorXd residual =
        qp.A[k] * solution.x[k] + qp.B[k] * solution.u[k] + qp.b[k] - solution.x[k + 1];
    EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-12) << "stage " << k;
  }
  // The guess starts where the new problem does.
  EXPECT_LT((solution.x[0] - qp.x0).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ContouringProblem, InitialStateEntersWithTauZeroAndPlansGetT0Back) {
  ContouringProblem problem(smallSettings(), 4);
  const Built built = inputs(-1);
  problem.update(built.initial, built.stages, built.tubes, kT0 - 0.1, kT0 + 7.0);
  MpcState expected = built.initial;
  expected(9) = 0.0;
  EXPECT_EQ(Eigen::VectorXd(problem.qp().x0), Eigen::VectorXd(expected));
  EXPECT_EQ(problem.initialReferenceTime(), kT0);
  EXPECT_NO_THROW(problem.qp().validate());

  std::vector<Eigen::VectorXd> states(kHorizon + 1, Eigen::VectorXd::Zero(12));
  std::vector<Eigen::VectorXd> inputs_(kHorizon, Eigen::VectorXd::Zero(4));
  for (int k = 0; k <= kHorizon; ++k) {
    for (int i = 0; i < 12; ++i) states[k](i) = 0.01 * (12 * k + i);
  }
  for (int k = 0; k < kHorizon; ++k) inputs_[k] << k, -k, 0.5 * k, 2.0;
  TrajectoryPlan plan(kHorizon, kDt);
  problem.extractPlan(states, inputs_, plan);
  for (int k = 0; k <= kHorizon; ++k) {
    for (int i = 0; i < 12; ++i) {
      EXPECT_DOUBLE_EQ(plan.state(k)(i), states[k](i) + (i == 9 ? kT0 : 0.0)) << k << " " << i;
    }
  }
  for (int k = 0; k < kHorizon; ++k) {
    EXPECT_EQ(Eigen::VectorXd(plan.input(k)), inputs_[k]);
  }
}

TEST(ContouringProblem, RejectsATubeCapacityOutOfRange) {
  EXPECT_THROW(ContouringProblem(smallSettings(), -1), std::invalid_argument);
  EXPECT_THROW(ContouringProblem(smallSettings(), PolygonTube::kMaxFaces + 1),
               std::invalid_argument);
  MpcSettings bad = smallSettings();
  bad.horizon = 4;
  EXPECT_THROW(ContouringProblem(bad, 4), std::invalid_argument);
}

}  // namespace
}  // namespace cmpcc
