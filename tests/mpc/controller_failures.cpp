// The controller fails safe: never NaN, falls back on its previous plan, re-initialises after
// repeated failures, stops when nothing works, and says why.

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "cmpcc/mpc/controller.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "mpc/test_track.hpp"

namespace cmpcc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Loop {
  explicit Loop(const ControllerSettings& settings = ControllerSettings())
      : reference(scenario::figureEightReference()),
        corridor(scenario::figureEightCorridor()),
        controller(reference, corridor, settings),
        estimate{reference.position(0.0), Eigen::Vector3d::Zero()} {}

  const TrajectoryPlan& step() {
    const TrajectoryPlan& plan = controller.step(time, estimate);
    time += controller.settings().mpc.dt;
    const PlanSample next = plan.sample(time);
    estimate = {next.position, next.velocity};
    return plan;
  }

  Trajectory reference;
  Corridor corridor;
  CmpccController controller;
  StateEstimate estimate;
  double time = 0.0;
};

TEST(ControllerFailures, AColdRetryReportsTheIterationsOfBothSolves) {
  // An iteration cap of 8 lets the first (cold, 7 iterations) and most warm-started solves of
  // this loop finish (5-8); a push every 1.25 s moves the optimum far from the shifted guess, so
  // some warm solves stop short: each of those is repeated from cold in the same step, and the step
  // reports the iterations of both solves.
  ControllerSettings settings;
  settings.solver.max_iterations = 8;
  settings.solver.inaccurate_tolerance_factor = 1.0;
  Loop loop(settings);
  int retried_steps = 0;
  for (int i = 0; i < 200; ++i) {
    const ControllerStatistics before = loop.controller.statistics();
    if (i % 25 == 24) loop.estimate.velocity += Eigen::Vector3d(0.0, 1.5, 0.5);
    loop.step();
    const ControllerStatistics& after = loop.controller.statistics();
    if (after.resets != before.resets) continue;  // a re-initialising solve reports itself only
    const StepReport& report = loop.controller.lastStep();
    EXPECT_EQ(report.solver.iterations, after.iterations - before.iterations) << "step " << i;
    if (after.cold_retries != before.cold_retries) {
      ++retried_steps;
      EXPECT_GT(report.solver.iterations, settings.solver.max_iterations) << "step " << i;
    }
  }
  EXPECT_GT(retried_steps, 0);
}

TEST(ControllerFailures, NonFiniteEstimateKeepsThePreviousPlanAndSaysWhy) {
  Loop loop;
  for (int i = 0; i < 20; ++i) loop.step();
  const PlanSample before = loop.controller.plan().sample(loop.time);
  const auto fallbacks_before = loop.controller.statistics().fallbacks;
  StateEstimate broken = loop.estimate;
  broken.velocity.y() = kNaN;
  const TrajectoryPlan& plan = loop.controller.step(loop.time, broken);
  const StepReport& report = loop.controller.lastStep();
  EXPECT_EQ(report.failure, FailureReason::invalid_estimate);
  EXPECT_EQ(report.source, PlanSource::previous_plan);
  EXPECT_TRUE(plan.isFinite());
  // The previous plan, continued in time: the same command as before the failure.
  EXPECT_LT((plan.sample(loop.time).position - before.position).norm(), 1e-12);
  EXPECT_EQ(loop.controller.statistics().fallbacks, fallbacks_before + 1);
}

TEST(ControllerFailures, StaleAndFrozenStampedEstimatesAreNotUsed) {
  Loop loop;
  for (int i = 0; i < 20; ++i) loop.step();
  const double dt = loop.controller.settings().mpc.dt;
  StateEstimate stamped = loop.estimate;
  stamped.stamp = loop.time;
  loop.controller.step(loop.time, stamped);
  EXPECT_EQ(loop.controller.lastStep().source, PlanSource::solved);
  const auto rejected = [&](const StateEstimate& estimate) {
    loop.time += dt;
    loop.controller.step(loop.time, estimate);
    return loop.controller.lastStep().failure;
  };
  // The same sample again (a dropout: no new measurement).
  EXPECT_EQ(rejected(stamped), FailureReason::stale_estimate);
  EXPECT_EQ(loop.controller.lastStep().source, PlanSource::previous_plan);
  // A new sample, but measured 0.149 s before its step: older than max_estimate_age (0.1 s).
  StateEstimate old = stamped;
  old.stamp = stamped.stamp + 1e-3;
  old.position.x() += 1e-3;
  loop.time += dt;
  EXPECT_EQ(rejected(old), FailureReason::stale_estimate);
  // A fresh stamp on the same position while the velocity says the vehicle moved: frozen.
  StateEstimate frozen = stamped;
  frozen.stamp = loop.time + dt;
  EXPECT_EQ(rejected(frozen), FailureReason::frozen_estimate);
  EXPECT_EQ(loop.controller.statistics().rejected_estimates, 3);
  EXPECT_TRUE(loop.controller.plan().isFinite());
  // A fresh, moving sample is used again.
  const PlanSample now = loop.controller.plan().sample(loop.time + dt);
  StateEstimate fresh{now.position, now.velocity, loop.time + dt};
  EXPECT_EQ(rejected(fresh), FailureReason::none);
  EXPECT_EQ(loop.controller.lastStep().source, PlanSource::solved);
}

TEST(ControllerFailures, HardTubeFarOutsideTheCorridorFallsBackThenStopsWithoutNaN) {
  ControllerSettings settings;
  settings.mpc.soft_tube = false;
  Loop loop(settings);
  for (int i = 0; i < 10; ++i) loop.step();
  // Teleport 3 m sideways and upwards at speed: no plan can satisfy the hard tube of the stages.
  StateEstimate thrown = loop.estimate;
  thrown.position += Eigen::Vector3d(0.0, 0.0, 3.0);
  thrown.velocity += Eigen::Vector3d(0.0, 0.0, 6.0);
  int previous_plan = 0;
  int reinitialized_or_stopped = 0;
  for (int i = 0; i < 8; ++i) {
    const TrajectoryPlan& plan = loop.controller.step(loop.time, thrown);
    loop.time += settings.mpc.dt;
    ASSERT_TRUE(plan.isFinite());
    const StepReport& report = loop.controller.lastStep();
    EXPECT_NE(report.failure, FailureReason::none);
    if (report.source == PlanSource::previous_plan) ++previous_plan;
    if (report.source == PlanSource::reinitialized || report.source == PlanSource::stop) {
      ++reinitialized_or_stopped;
    }
  }
  // Three failures use the previous plan; the fourth re-initialises (and, still infeasible,
  // stops), as ControllerSettings::max_consecutive_failures = 3 says.
  EXPECT_EQ(previous_plan, 3);
  EXPECT_GE(reinitialized_or_stopped, 1);
  EXPECT_GE(loop.controller.statistics().resets, 1);
}

// The phases of ControllerPhase and the transitions its documentation lists, one by one.
TEST(ControllerFailures, PhasesFollowTheDocumentedTransitions) {
  ControllerSettings settings;
  settings.mpc.soft_tube = false;
  Loop loop(settings);
  CmpccController& controller = loop.controller;
  EXPECT_EQ(controller.phase(), ControllerPhase::waiting_for_estimate);
  EXPECT_FALSE(controller.initialized());
  // A rejected estimate while waiting: a stop at the plan's start, still waiting.
  StateEstimate broken = loop.estimate;
  broken.position.x() = kNaN;
  controller.step(loop.time, broken);
  EXPECT_EQ(controller.lastStep().source, PlanSource::stop);
  EXPECT_EQ(controller.phase(), ControllerPhase::waiting_for_estimate);
  for (int i = 0; i < 10; ++i) loop.step();
  EXPECT_EQ(controller.phase(), ControllerPhase::solved);
  EXPECT_EQ(controller.lastStep().consecutive_failures, 0);
  // Far outside the hard tube: three failures follow the previous plan, the fourth
  // re-initialises, fails too and stops; later failures stay stopped on the same point.
  StateEstimate thrown = loop.estimate;
  thrown.position += Eigen::Vector3d(0.0, 0.0, 3.0);
  thrown.velocity += Eigen::Vector3d(0.0, 0.0, 6.0);
  const double dt = settings.mpc.dt;
  for (int failure = 1; failure <= settings.max_consecutive_failures; ++failure) {
    controller.step(loop.time, thrown);
    loop.time += dt;
    EXPECT_EQ(controller.phase(), ControllerPhase::following_previous_plan) << failure;
    EXPECT_EQ(controller.lastStep().consecutive_failures, failure);
  }
  controller.step(loop.time, thrown);
  loop.time += dt;
  EXPECT_EQ(controller.lastStep().source, PlanSource::stop);
  EXPECT_EQ(controller.phase(), ControllerPhase::stopped);
  const Eigen::Vector3d stop_point = controller.plan().sample(loop.time).position;
  EXPECT_LT((stop_point - thrown.position).norm(), 1e-12);
  StateEstimate drifted = thrown;
  drifted.position.x() += 0.5;
  controller.step(loop.time, drifted);
  EXPECT_EQ(controller.phase(), ControllerPhase::stopped);
  EXPECT_LT((controller.plan().sample(loop.time).position - stop_point).norm(), 1e-12);
  // Back on the track: a used solve leaves the stop.
  loop.time += dt;
  controller.step(loop.time, {loop.reference.position(loop.time), Eigen::Vector3d::Zero()});
  EXPECT_EQ(controller.phase(), ControllerPhase::solved);
  controller.reset();
  EXPECT_EQ(controller.phase(), ControllerPhase::waiting_for_estimate);
  EXPECT_FALSE(controller.initialized());
}

TEST(ControllerFailures, SoftTubeKeepsSolvingOutsideTheCorridorAndReportsTheSlack) {
  Loop loop;
  for (int i = 0; i < 10; ++i) loop.step();
  StateEstimate thrown = loop.estimate;
  thrown.position += Eigen::Vector3d(0.0, 0.0, 1.0);
  loop.controller.step(loop.time, thrown);
  const StepReport& report = loop.controller.lastStep();
  EXPECT_EQ(report.source, PlanSource::solved) << toString(report.solver.status);
  // 1 m up from a box 0.35 m half-height: the first stages must be outside by ~0.6 m.
  EXPECT_GT(report.max_tube_slack, 0.3);
  EXPECT_TRUE(loop.controller.plan().isFinite());
}

TEST(ControllerFailures, ReplacingTheReferenceKeepsTheReTimingContinuous) {
  Loop loop;
  for (int i = 0; i < 60; ++i) loop.step();
  const double before = loop.controller.lastStep().reference_time;
  // The same lap from a finer fit: projections agree to the fit error, so t must not jump.
  loop.controller.replaceReference(scenario::figureEightReference(160));
  loop.step();
  const double after = loop.controller.lastStep().reference_time;
  EXPECT_EQ(loop.controller.lastStep().source, PlanSource::solved);
  EXPECT_NEAR(after, before + loop.controller.settings().mpc.dt, 0.03);
}

TEST(ControllerFailures, ConstructionRejectsAnEmptyCorridorAndBadSettings) {
  const Trajectory reference = scenario::figureEightReference();
  EXPECT_THROW(CmpccController(reference, Corridor{}), std::invalid_argument);
  ControllerSettings settings;
  settings.max_consecutive_failures = 0;
  EXPECT_THROW(CmpccController(reference, scenario::figureEightCorridor(), settings),
               std::invalid_argument);
}

}  // namespace
}  // namespace cmpcc
