// The external-acceleration estimate: its update rule, its guards, and inside the controller on
// an exactly integrated point mass.

#include "cmpcc/mpc/disturbance_observer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "cmpcc/mpc/controller.hpp"
#include "test_track.hpp"

namespace cmpcc {
namespace {

TEST(DisturbanceObserver, OneUpdateAddsTheGainTimesTheMeanResidualAcceleration) {
  DisturbanceObserverSettings settings;
  settings.gain = 0.4;
  DisturbanceObserver observer(settings);
  // 0.1 m/s more than planned over 0.05 s is 2 m/s^2 of unplanned acceleration.
  ASSERT_TRUE(
      observer.update(Eigen::Vector3d(1.1, 0.0, -0.05), Eigen::Vector3d(1.0, 0.0, 0.0), 0.05));
  EXPECT_NEAR(observer.estimate().x(), 0.4 * 2.0, 1e-12);
  EXPECT_NEAR(observer.estimate().y(), 0.0, 1e-15);
  EXPECT_NEAR(observer.estimate().z(), 0.4 * -1.0, 1e-12);
}

TEST(DisturbanceObserver, ConvergesGeometricallyWhenTheResidualIsTheEstimateError) {
  // A perfect inner loop: the vehicle gains (d - estimate) * interval beyond the plan per step,
  // so the error shrinks by exactly (1 - gain) per update.
  DisturbanceObserverSettings settings;
  settings.gain = 0.5;
  DisturbanceObserver observer(settings);
  const Eigen::Vector3d disturbance(3.0, -4.0, 1.0);
  const double interval = 0.05;
  for (int k = 1; k <= 20; ++k) {
    const Eigen::Vector3d gained = (disturbance - observer.estimate()) * interval;
    ASSERT_TRUE(observer.update(gained, Eigen::Vector3d::Zero(), interval));
    EXPECT_NEAR((disturbance - observer.estimate()).norm(), std::pow(0.5, k) * disturbance.norm(),
                1e-12 * disturbance.norm());
  }
}

TEST(DisturbanceObserver, RejectsUnusableUpdatesAndKeepsTheEstimate) {
  DisturbanceObserver observer;
  ASSERT_TRUE(observer.update(Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d::Zero(), 0.05));
  const Eigen::Vector3d kept = observer.estimate();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(observer.update(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero(), 0.0));
  EXPECT_FALSE(observer.update(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero(), -0.05));
  EXPECT_FALSE(observer.update(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero(), 0.26));
  EXPECT_FALSE(observer.update(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero(), nan));
  EXPECT_FALSE(observer.update(Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d::Zero(), 0.05));
  EXPECT_FALSE(observer.update(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, inf, 0), 0.05));
  EXPECT_EQ(observer.estimate(), kept);
  observer.reset();
  EXPECT_EQ(observer.estimate(), Eigen::Vector3d::Zero());
}

TEST(DisturbanceObserver, DisabledNeverMoves) {
  DisturbanceObserverSettings settings;
  settings.enabled = false;
  DisturbanceObserver observer(settings);
  EXPECT_FALSE(observer.update(Eigen::Vector3d(5, 5, 5), Eigen::Vector3d::Zero(), 0.05));
  EXPECT_EQ(observer.estimate(), Eigen::Vector3d::Zero());
}

TEST(DisturbanceObserver, TheEstimateIsBoundedInNorm) {
  DisturbanceObserverSettings settings;
  settings.gain = 1.0;
  settings.max_acceleration = 6.0;
  DisturbanceObserver observer(settings);
  // 100 m/s^2 of residual along (3, 4, 0) / 5.
  ASSERT_TRUE(observer.update(Eigen::Vector3d(3.0, 4.0, 0.0), Eigen::Vector3d::Zero(), 0.05));
  EXPECT_NEAR(observer.estimate().norm(), 6.0, 1e-12);
  EXPECT_NEAR(observer.estimate().x() / observer.estimate().y(), 0.75, 1e-12);
}

TEST(DisturbanceObserver, InvalidSettingsNameTheField) {
  const auto expectRejected = [](DisturbanceObserverSettings settings, const std::string& field) {
    try {
      settings.validate();
      FAIL() << field << " accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  DisturbanceObserverSettings settings;
  settings.gain = 0.0;
  expectRejected(settings, "gain");
  settings.gain = 1.5;
  expectRejected(settings, "gain");
  settings.gain = nan;
  expectRejected(settings, "gain");
  settings = {};
  settings.max_acceleration = -1.0;
  expectRejected(settings, "max_acceleration");
  settings = {};
  settings.max_interval = 0.0;
  expectRejected(settings, "max_interval");
  ControllerSettings controller;
  controller.disturbance_observer.gain = 2.0;
  EXPECT_THROW(controller.validate(), std::invalid_argument);
}

// The vehicle as a point mass whose acceleration is the commanded feed-forward plus a constant
// external acceleration d (a perfect inner loop, integrated exactly over each step): the estimate
// converges to d at (1 - gain) per step and the plan's feed-forward cancels it.
TEST(DisturbanceObserver, InTheControllerTheEstimateConvergesAndTheDriftVanishes) {
  const Trajectory reference = scenario::figureEightReference();
  const Corridor corridor = scenario::figureEightCorridor();
  const Eigen::Vector3d disturbance(2.0, -3.0, 0.5);
  const auto flyThreeSeconds = [&](bool observer_on, double* final_distance) {
    ControllerSettings settings;
    settings.disturbance_observer.enabled = observer_on;
    CmpccController controller(reference, corridor, settings);
    const double dt = settings.mpc.dt;
    StateEstimate estimate{reference.position(0.0), reference.velocity(0.0)};
    double time = 0.0;
    for (int step = 0; step < 60; ++step) {
      const TrajectoryPlan& plan = controller.step(time, estimate);
      EXPECT_EQ(controller.lastStep().source, PlanSource::solved) << "step " << step;
      const Eigen::Vector3d unplanned = disturbance - plan.disturbanceAcceleration();
      const PlanSample next = plan.sample(time + dt);
      EXPECT_EQ(next.feedforward_acceleration, next.acceleration - plan.disturbanceAcceleration());
      time += dt;
      estimate.position = next.position + 0.5 * unplanned * dt * dt;
      estimate.velocity = next.velocity + unplanned * dt;
    }
    *final_distance = controller.lastStep().contouring_distance;
    return controller.disturbanceObserver().estimate();
  };
  double distance_with = 0.0;
  double distance_without = 0.0;
  const Eigen::Vector3d estimate = flyThreeSeconds(true, &distance_with);
  const Eigen::Vector3d none = flyThreeSeconds(false, &distance_without);
  // 58 updates at gain 0.5 (the first two steps have no solved plan to compare with): the error
  // is 0.5^58 of d, far below the 1e-6 the QP tolerance leaves in the plan itself.
  EXPECT_LT((estimate - disturbance).norm(), 1e-6 * disturbance.norm());
  EXPECT_EQ(none, Eigen::Vector3d::Zero());
  // Without the estimate the MPC alone fights 3.6 m/s^2 within its jerk bound of 8 m/s^3 and
  // stays decimetres off; with it the drift of the first steps (while the estimate converges) is
  // flown back and the plan is flown as planned.
  EXPECT_LT(distance_with, 1e-3) << distance_without;
  EXPECT_GT(distance_without, 5.0 * distance_with);
}

}  // namespace
}  // namespace cmpcc
