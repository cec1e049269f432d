#include "cmpcc/mpc/trajectory_plan.hpp"

#include <gtest/gtest.h>

#include <random>

#include "cmpcc/mpc/triple_integrator.hpp"

namespace cmpcc {
namespace {

// A plan whose states are the exact discrete propagation of random jerks.
TrajectoryPlan randomPlan(int horizon, double dt, std::uint64_t seed) {
  TrajectoryPlan plan(horizon, dt);
  plan.setStartTime(3.0);
  std::mt19937_64 generator(seed);
  std::uniform_real_distribution<double> uniform(-2.0, 2.0);
  for (int i = 0; i < 12; ++i) plan.state(0)(i) = uniform(generator);
  const Eigen::Matrix3d a = TripleIntegrator::transition(dt);
  const Eigen::Vector3d b = TripleIntegrator::input(dt);
  for (int k = 0; k < horizon; ++k) {
    for (int axis = 0; axis < 4; ++axis) plan.input(k)(axis) = uniform(generator);
    for (int axis = 0; axis < 4; ++axis) {
      plan.state(k + 1).segment<3>(3 * axis) =
          a * plan.state(k).segment<3>(3 * axis) + b * plan.input(k)(axis);
    }
  }
  return plan;
}

TEST(TrajectoryPlan, SampleAtStageTimesReturnsThePredictedStates) {
  const TrajectoryPlan plan = randomPlan(20, 0.05, 1);
  for (int k = 0; k <= 20; ++k) {
    const MpcState state = plan.stateAt(plan.startTime() + k * 0.05);
    // Floor of (k dt)/dt may land on stage k-1 with offset dt: the same point to rounding.
    EXPECT_LT((state - plan.state(k)).cwiseAbs().maxCoeff(), 1e-12) << "stage " << k;
  }
}

TEST(TrajectoryPlan, SampleBetweenStagesIsTheExactCubicUnderConstantJerk) {
  const TrajectoryPlan plan = randomPlan(10, 0.05, 2);
  // Stage 4 in closed form with its jerk held: position, velocity and acceleration of every
  // axis (x, y, z and the re-timing t), from the stage state alone.
  const int stage = 4;
  const double s = 0.0123;
  const MpcState start = plan.state(stage);
  const PlanSample sample = plan.sample(plan.startTime() + stage * 0.05 + s);
  const MpcState state = plan.stateAt(plan.startTime() + stage * 0.05 + s);
  for (int axis = 0; axis < 4; ++axis) {
    const double p = start(3 * axis), v = start(3 * axis + 1), a = start(3 * axis + 2);
    const double j = plan.input(stage)(axis);
    const double position = p + v * s + 0.5 * a * s * s + j * s * s * s / 6.0;
    const double velocity = v + a * s + 0.5 * j * s * s;
    const double acceleration = a + j * s;
    EXPECT_NEAR(state(3 * axis), position, 1e-13) << "axis " << axis;
    EXPECT_NEAR(state(3 * axis + 1), velocity, 1e-13) << "axis " << axis;
    EXPECT_NEAR(state(3 * axis + 2), acceleration, 1e-13) << "axis " << axis;
    if (axis < 3) {
      EXPECT_NEAR(sample.position(axis), position, 1e-13);
      EXPECT_NEAR(sample.velocity(axis), velocity, 1e-13);
      EXPECT_NEAR(sample.acceleration(axis), acceleration, 1e-13);
      EXPECT_DOUBLE_EQ(sample.jerk(axis), j);
    }
  }
  EXPECT_NEAR(sample.reference_time, state(kAxisT), 1e-15);
  EXPECT_NEAR(sample.progress_rate, state(kAxisT + 1), 1e-15);
}

TEST(TrajectoryPlan, MotionIsContinuousAcrossStageBoundaries) {
  const TrajectoryPlan plan = randomPlan(20, 0.05, 3);
  for (int k = 1; k < 20; ++k) {
    const double boundary = plan.startTime() + k * 0.05;
    const MpcState before = plan.stateAt(boundary - 1e-9);
    const MpcState after = plan.stateAt(boundary + 1e-9);
    // Over 2e-9 s the state moves by at most (|v| + |a| + |j|) * 2e-9 with values below ~10.
    EXPECT_LT((before - after).cwiseAbs().maxCoeff(), 1e-7) << "boundary " << k;
    // Position, velocity and acceleration of every axis, one by one (a velocity jump of the
    // sampled command is what the inner loop would feel).
    const PlanSample left = plan.sample(boundary - 1e-9);
    const PlanSample right = plan.sample(boundary + 1e-9);
    EXPECT_LT((left.position - right.position).cwiseAbs().maxCoeff(), 1e-7) << "boundary " << k;
    EXPECT_LT((left.velocity - right.velocity).cwiseAbs().maxCoeff(), 1e-7) << "boundary " << k;
    EXPECT_LT((left.acceleration - right.acceleration).cwiseAbs().maxCoeff(), 1e-7)
        << "boundary " << k;
  }
}

TEST(TrajectoryPlan, OutsideTheHorizonHoldsOrExtrapolatesWithZeroJerk) {
  const TrajectoryPlan plan = randomPlan(5, 0.1, 4);
  EXPECT_EQ(plan.stateAt(plan.startTime() - 1.0), plan.state(0));
  const double beyond = 0.3;
  const MpcState last = plan.state(5);
  const MpcState state = plan.stateAt(plan.endTime() + beyond);
  EXPECT_NEAR(state(1), last(1) + last(2) * beyond, 1e-12);
  EXPECT_DOUBLE_EQ(state(2), last(2));
  EXPECT_DOUBLE_EQ(plan.sample(plan.endTime() + beyond).jerk.x(), 0.0);
}

TEST(TrajectoryPlan, RejectsInvalidSizes) {
  EXPECT_THROW(TrajectoryPlan(0, 0.05), std::invalid_argument);
  EXPECT_THROW(TrajectoryPlan(10, 0.0), std::invalid_argument);
}

TEST(TrajectoryPlan, DetectsNonFiniteValues) {
  TrajectoryPlan plan = randomPlan(5, 0.05, 5);
  EXPECT_TRUE(plan.isFinite());
  plan.input(2)(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(plan.isFinite());
}

}  // namespace
}  // namespace cmpcc
