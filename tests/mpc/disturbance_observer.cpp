// The external-acceleration estimate: its update rule, its guards, and inside the controller on
// an exactly integrated point mass.

#include "cmpcc/mpc/disturbance_observer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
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

TEST(DisturbanceObserver, PerSampleErrorDecaysWithTheDocumentedTimeConstantWhateverTheSpacing) {
  // The residual of each sample is d - estimate (a perfect inner loop): with the gain per sample
  // 1 - (1 - g)^(interval / period) the error after t seconds is exactly (1 - g)^(t / period) =
  // exp(-t / tau) of d, for any spacing of the samples (here 1-20 ms, drawn from seeds).
  const double period = 0.05;
  const Eigen::Vector3d disturbance(3.0, -4.0, 1.0);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    DisturbanceObserverSettings settings;
    settings.gain = 0.3 + 0.1 * seed;
    DisturbanceObserver observer(settings);
    const double tau = observer.timeConstant(period);
    ASSERT_NEAR(tau, -period / std::log(1.0 - settings.gain), 1e-15);
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> spacing(0.001, 0.02);
    double time = 0.0;
    while (time < 0.5) {
      const double interval = spacing(random);
      const Eigen::Vector3d gained = (disturbance - observer.estimate()) * interval;
      ASSERT_TRUE(observer.updateSample(gained, interval, period));
      time += interval;
      // Each sample's factor is rounded once: the relative error grows by ~1e-16 per sample.
      EXPECT_NEAR((disturbance - observer.estimate()).norm(),
                  std::exp(-time / tau) * disturbance.norm(), 1e-12 * disturbance.norm())
          << "seed " << seed << " t " << time;
    }
  }
  DisturbanceObserverSettings settings;
  EXPECT_NEAR(DisturbanceObserver(settings).timeConstant(period), period / std::log(2.0), 1e-15);
  settings.gain = 1.0;
  EXPECT_EQ(DisturbanceObserver(settings).timeConstant(period), 0.0);
}

TEST(DisturbanceObserver, OneSampleOverOnePeriodIsThePerStepUpdate) {
  DisturbanceObserver per_step;
  DisturbanceObserver per_sample;
  const Eigen::Vector3d gained(0.1, -0.2, 0.03);
  ASSERT_TRUE(per_step.update(gained, Eigen::Vector3d::Zero(), 0.05));
  ASSERT_TRUE(per_sample.updateSample(gained, 0.05, 0.05));
  EXPECT_LT((per_step.estimate() - per_sample.estimate()).norm(), 1e-15);
}

TEST(DisturbanceObserver, PerSampleRejectsUnusableInputsAndKeepsTheEstimate) {
  DisturbanceObserver observer;
  ASSERT_TRUE(observer.updateSample(Eigen::Vector3d(0.01, 0, 0), 0.0025, 0.05));
  const Eigen::Vector3d kept = observer.estimate();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(observer.updateSample(Eigen::Vector3d(nan, 0, 0), 0.0025, 0.05));
  EXPECT_FALSE(observer.updateSample(Eigen::Vector3d(0, inf, 0), 0.0025, 0.05));
  EXPECT_FALSE(observer.updateSample(Eigen::Vector3d(0.01, 0, 0), nan, 0.05));
  EXPECT_FALSE(observer.updateSample(Eigen::Vector3d(0.01, 0, 0), 0.0, 0.05));
  EXPECT_FALSE(observer.updateSample(Eigen::Vector3d(0.01, 0, 0), 0.3, 0.05));
  EXPECT_FALSE(observer.updateSample(Eigen::Vector3d(0.01, 0, 0), 0.0025, 0.0));
  EXPECT_FALSE(observer.updateSample(Eigen::Vector3d(0.01, 0, 0), 0.0025, nan));
  EXPECT_FALSE(observer.updateSample(Eigen::Vector3d(0.01, 0, 0), 0.0025, inf));
  EXPECT_EQ(observer.estimate(), kept);
  DisturbanceObserverSettings off;
  off.enabled = false;
  DisturbanceObserver disabled(off);
  EXPECT_FALSE(disabled.updateSample(Eigen::Vector3d(1, 0, 0), 0.0025, 0.05));
  EXPECT_EQ(disabled.estimate(), Eigen::Vector3d::Zero());
}

// A point mass whose thrust-side acceleration follows the command through a first-order lag T
// (the controller's acceleration_lag, so the lead a + T j makes it follow the plan's a exactly
// while the estimate holds), plus a constant external acceleration d, integrated in closed form
// between 400 Hz odometry samples that are handed to observe(). After a step of the estimate by
// D the vehicle's thrust reaches it as D (1 - exp(-s / T)): the residual of every sample is
// d - estimate exactly when the controller models that lag, and the error decays as
// exp(-t / tau) from the first sample on.
struct LaggedPointMass {
  double lag = 0.04;
  Eigen::Vector3d disturbance = Eigen::Vector3d::Zero();
  Eigen::Vector3d position_offset = Eigen::Vector3d::Zero();  // vehicle minus plan
  Eigen::Vector3d velocity_offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d thrust_error = Eigen::Vector3d::Zero();  // thrust side minus (a - estimate)

  void advance(double interval, const Eigen::Vector3d& estimate) {
    const Eigen::Vector3d unplanned = disturbance - estimate;
    const double decay = std::exp(-interval / lag);
    const double gained = lag * (1.0 - decay);
    position_offset += velocity_offset * interval + 0.5 * unplanned * interval * interval +
                       thrust_error * lag * (interval - gained);
    velocity_offset += unplanned * interval + thrust_error * gained;
    thrust_error *= decay;
  }
};

ControllerSettings odometryRateSettings(double lag) {
  ControllerSettings settings;
  settings.disturbance_observer.odometry_rate = true;
  settings.acceleration_lag = Eigen::Vector3d::Constant(lag);
  return settings;
}

TEST(DisturbanceObserver, AtOdometryRateInTheControllerTheErrorDecaysWithTheTimeConstant) {
  const Trajectory reference = scenario::figureEightReference();
  const Corridor corridor = scenario::figureEightCorridor();
  LaggedPointMass vehicle;
  vehicle.disturbance = Eigen::Vector3d(2.0, -3.0, 0.5);
  CmpccController controller(reference, corridor, odometryRateSettings(vehicle.lag));
  const double dt = controller.settings().mpc.dt;
  const double tau = controller.disturbanceObserver().timeConstant(dt);
  const double sample_interval = 0.0025;
  const int samples_per_step = 20;
  double time = 0.0;
  StateEstimate estimate{reference.position(0.0), reference.velocity(0.0), time};
  controller.step(time, estimate);
  double worst_relative_deviation = 0.0;
  for (int sample = 1; sample <= 120; ++sample) {
    const TrajectoryPlan& plan = controller.plan();
    vehicle.advance(sample_interval, plan.disturbanceAcceleration());
    time = sample * sample_interval;
    const PlanSample planned = plan.sample(time);
    estimate = {planned.position + vehicle.position_offset,
                planned.velocity + vehicle.velocity_offset, time};
    const Eigen::Vector3d before = plan.disturbanceAcceleration();
    ASSERT_TRUE(controller.observe(time, estimate)) << "sample " << sample;
    const Eigen::Vector3d after = controller.disturbanceObserver().estimate();
    ASSERT_EQ(controller.plan().disturbanceAcceleration(), after);
    vehicle.thrust_error += after - before;
    const double expected = std::exp(-time / tau) * vehicle.disturbance.norm();
    const double error = (vehicle.disturbance - after).norm();
    worst_relative_deviation =
        std::max(worst_relative_deviation, std::abs(error - expected) / vehicle.disturbance.norm());
    if (sample % samples_per_step == 0) {
      // The sample is the step's estimate too: it is used once, and the new plan starts there.
      controller.step(time, estimate);
      ASSERT_EQ(controller.lastStep().source, PlanSource::solved) << "t " << time;
      EXPECT_TRUE(controller.lastStep().disturbance_updated);
      EXPECT_EQ(controller.disturbanceObserver().estimate(), after);
      vehicle.position_offset.setZero();
      vehicle.velocity_offset.setZero();
    }
  }
  // Rounding only: the plan's velocities are exact cubics of its states.
  EXPECT_LT(worst_relative_deviation, 1e-9);
  // 0.3 s = 4.2 tau: 1.6 % of d left.
  EXPECT_LT((vehicle.disturbance - controller.disturbanceObserver().estimate()).norm(),
            0.02 * vehicle.disturbance.norm());
}

TEST(DisturbanceObserver, AtOdometryRateBadSamplesAreIgnoredAndOffObserveDoesNothing) {
  const Trajectory reference = scenario::figureEightReference();
  const Corridor corridor = scenario::figureEightCorridor();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const bool odometry_rate : {true, false}) {
    ControllerSettings settings = odometryRateSettings(0.04);
    settings.disturbance_observer.odometry_rate = odometry_rate;
    CmpccController controller(reference, corridor, settings);
    StateEstimate estimate{reference.position(0.0), reference.velocity(0.0), 0.0};
    // Before any plan nothing predicts the motion.
    EXPECT_FALSE(controller.observe(0.0, estimate));
    controller.step(0.0, estimate);
    const PlanSample planned = controller.plan().sample(0.01);
    StateEstimate pushed{planned.position, planned.velocity + Eigen::Vector3d(0.02, 0, 0), 0.01};
    EXPECT_EQ(controller.observe(0.01, pushed), odometry_rate);
    const Eigen::Vector3d kept = controller.disturbanceObserver().estimate();
    EXPECT_EQ(kept.x() > 0.0, odometry_rate);
    StateEstimate broken = pushed;
    broken.stamp = 0.02;
    broken.velocity.y() = nan;
    EXPECT_FALSE(controller.observe(0.02, broken));
    broken = pushed;
    broken.stamp = 0.02;
    broken.position.z() = inf;
    EXPECT_FALSE(controller.observe(0.02, broken));
    broken = pushed;
    broken.stamp = inf;
    EXPECT_FALSE(controller.observe(0.02, broken));
    // No stamp and no clock; the same stamp again (a dropout); the same position under a new
    // stamp although the vehicle moves (a frozen estimator).
    broken = pushed;
    broken.stamp = nan;
    EXPECT_FALSE(controller.observe(nan, broken));
    EXPECT_FALSE(controller.observe(0.02, pushed));
    broken = pushed;
    broken.stamp = 0.02;
    EXPECT_FALSE(controller.observe(0.02, broken));
    EXPECT_EQ(controller.disturbanceObserver().estimate(), kept);
    ASSERT_TRUE(controller.disturbanceObserver().estimate().allFinite());
    // The next good sample is compared with the last good one.
    const PlanSample later = controller.plan().sample(0.0125);
    const StateEstimate good{later.position, later.velocity + Eigen::Vector3d(0.02, 0, 0), 0.0125};
    EXPECT_EQ(controller.observe(0.0125, good), odometry_rate);
    EXPECT_TRUE(controller.disturbanceObserver().estimate().allFinite());
    // The command carries the new estimate.
    const PlanSample command = controller.plan().sample(0.015);
    EXPECT_EQ(command.feedforward_acceleration,
              command.acceleration + settings.acceleration_lag.cwiseProduct(command.jerk) -
                  controller.disturbanceObserver().estimate());
  }
}

}  // namespace
}  // namespace cmpcc
