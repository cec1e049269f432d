// The controller's per-step path does not touch the heap after set-up: operator new (and malloc,
// where it can be interposed) are counted, and steps after the first few must not call them.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <functional>
#include <limits>
#include <new>
#include <vector>

#include "cmpcc/mpc/controller.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "mpc/local_corridor_world.hpp"
#include "support/allocation_counter.hpp"
#include "support/face_corridors.hpp"

namespace cmpcc {
namespace {

long allocationsDuring(const std::function<void()>& work) {
  const long before = test::allocationCount();
  work();
  return test::allocationCount() - before;
}

TEST(ControllerAllocation, TheCounterSeesVectorsAndEigenBuffers) {
  EXPECT_GE(allocationsDuring([] {
              std::vector<double> values(100, 1.0);
              ASSERT_EQ(values.size(), 100u);
            }),
            1);
  if (test::countsMalloc()) {
    // Eigen's dynamic matrices allocate through malloc, not operator new.
    EXPECT_GE(allocationsDuring([] {
                Eigen::MatrixXd matrix = Eigen::MatrixXd::Identity(30, 30);
                ASSERT_DOUBLE_EQ(matrix.trace(), 30.0);
              }),
              1);
  }
}

// `steps` controller steps in a perfect-tracking loop (the vehicle is where the plan says one
// step later), calling `after_step` after each.
template <class AfterStep>
void flyOnThePlan(CmpccController& controller, double& time, StateEstimate& estimate, int steps,
                  AfterStep&& after_step) {
  const double dt = controller.settings().mpc.dt;
  for (int step = 0; step < steps; ++step) {
    const TrajectoryPlan& plan = controller.step(time, estimate);
    after_step();
    time += dt;
    const PlanSample next = plan.sample(time);
    estimate = {next.position, next.velocity};
  }
}
void flyOnThePlan(CmpccController& controller, double& time, StateEstimate& estimate, int steps) {
  flyOnThePlan(controller, time, estimate, steps, [] {});
}

TEST(ControllerAllocation, StepsAfterSetUpDoNotAllocate) {
  const Trajectory reference = scenario::figureEightReference();
  const Corridor corridor = scenario::figureEightCorridor();
  CmpccController controller(reference, corridor);
  StateEstimate estimate{reference.position(0.0), Eigen::Vector3d::Zero()};
  double time = 0.0;
  const auto fly = [&](int steps) { flyOnThePlan(controller, time, estimate, steps); };
  fly(5);
  EXPECT_EQ(allocationsDuring([&] { fly(200); }), 0);
  // Failure paths too: a non-finite estimate, then a reset.
  EXPECT_EQ(allocationsDuring([&] {
              StateEstimate broken = estimate;
              broken.position.x() = std::numeric_limits<double>::quiet_NaN();
              controller.step(time, broken);
              controller.reset();
              fly(3);
            }),
            0);
}

// The observer at odometry rate: samples between the steps (pushed off the plan, so every one
// updates the estimate), a non-finite one, a repeated one, and the steps that rebase on them.
TEST(ControllerAllocation, OdometryRateSamplesBetweenStepsDoNotAllocate) {
  const Trajectory reference = scenario::figureEightReference();
  const Corridor corridor = scenario::figureEightCorridor();
  ControllerSettings settings;
  settings.disturbance_observer.odometry_rate = true;
  settings.acceleration_lag = Eigen::Vector3d::Constant(0.04);
  CmpccController controller(reference, corridor, settings);
  StateEstimate estimate{reference.position(0.0), Eigen::Vector3d::Zero(), 0.0};
  double time = 0.0;
  int updates = 0;
  const double dt = settings.mpc.dt;
  const auto fly = [&](int steps) {
    for (int step = 0; step < steps; ++step) {
      controller.step(time, estimate);
      for (int sample = 1; sample <= 20; ++sample) {
        const double at = time + sample * dt / 20.0;
        const PlanSample planned = controller.plan().sample(at);
        estimate = {planned.position, planned.velocity + Eigen::Vector3d(1e-3 * sample, 0, 0), at};
        updates += controller.observe(at, estimate);
        StateEstimate broken = estimate;
        broken.velocity.z() = std::numeric_limits<double>::quiet_NaN();
        updates += controller.observe(at, broken);
        updates += controller.observe(at, estimate);
      }
      time += dt;
    }
  };
  fly(5);
  EXPECT_EQ(allocationsDuring([&] { fly(100); }), 0);
  EXPECT_EQ(updates, 105 * 20);
  EXPECT_TRUE(controller.disturbanceObserver().estimate().allFinite());
}

// The position loop's cut modelled in the observer (envelope off, model_vehicle_cut on) under a
// 3 degree cone that the figure-eight's commands leave in the turns, per step and at odometry
// rate.
TEST(ControllerAllocation, ModellingThePositionLoopsCutDoesNotAllocate) {
  const Trajectory reference = scenario::figureEightReference();
  const Corridor corridor = scenario::figureEightCorridor();
  for (const bool odometry_rate : {false, true}) {
    ControllerSettings settings;
    settings.envelope.model_vehicle_cut = true;
    settings.envelope.max_tilt = 3.0 * 3.14159265358979323846 / 180.0;
    settings.envelope.max_thrust_acceleration = 44.9;
    settings.disturbance_observer.odometry_rate = odometry_rate;
    settings.acceleration_lag = Eigen::Vector3d::Constant(0.04);
    CmpccController controller(reference, corridor, settings);
    StateEstimate estimate{reference.position(0.0), Eigen::Vector3d::Zero(), 0.0};
    double time = 0.0;
    const double dt = settings.mpc.dt;
    const auto fly = [&](int steps) {
      for (int step = 0; step < steps; ++step) {
        controller.step(time, estimate);
        for (int sample = 1; sample <= 20 && odometry_rate; ++sample) {
          const double at = time + sample * dt / 20.0;
          const PlanSample planned = controller.plan().sample(at);
          estimate = {planned.position, planned.velocity, at};
          controller.observe(at, estimate);
        }
        const PlanSample next = controller.plan().sample(time + dt);
        time += dt;
        estimate = {next.position, next.velocity, time};
      }
    };
    fly(5);
    EXPECT_EQ(allocationsDuring([&] { fly(100); }), 0) << "odometry rate " << odometry_rate;
    EXPECT_TRUE(controller.disturbanceObserver().estimate().allFinite());
  }
}

// A corridor whose polyhedra only touch: the stages near the shared faces slice the bridges.
TEST(ControllerAllocation, StepsOnFaceOnlyHandOversDoNotAllocate) {
  const test::FaceTrack track = test::faceTrack(2, false);
  CmpccController controller(track.reference, track.corridor);
  ASSERT_FALSE(controller.faceHandovers().empty());
  StateEstimate estimate{track.reference.position(0.0), Eigen::Vector3d::Zero()};
  double time = 0.0;
  int bridged = 0;
  const auto fly = [&](int steps) {
    flyOnThePlan(controller, time, estimate, steps, [&] {
      for (int k = 1; k <= controller.settings().mpc.horizon; ++k) {
        bridged += controller.tube(k).handover >= 0;
      }
    });
  };
  fly(5);
  EXPECT_EQ(allocationsDuring([&] { fly(80); }), 0);
  EXPECT_GT(bridged, 0);
}

// The local corridor modes: the cut, the local tubes (intersected: with the global corridor's),
// a detour around a column on the reference, a stop in front of a wall, and a cloud too large.
TEST(ControllerAllocation, LocalCorridorStepsAfterSetUpDoNotAllocate) {
  const Trajectory reference = scenario::figureEightReference();
  const Corridor corridor = scenario::figureEightCorridor();
  for (const CorridorSource source : {CorridorSource::local, CorridorSource::intersected}) {
    SCOPED_TRACE(toString(source));
    ControllerSettings settings;
    settings.corridor_source = static_cast<int>(source);
    settings.local_corridor.max_points = 20000;
    planning::OrientedBox column;
    column.center = reference.position(3.0);
    column.half_extent = Eigen::Vector3d(0.2, 0.2, 2.0);
    std::vector<Eigen::Vector3d> detour_cloud;
    test::sampleOrientedBox(column, 0.1, detour_cloud);
    planning::OrientedBox wall;
    wall.center = reference.position(7.0);
    const Eigen::Vector3d across = reference.velocity(7.0).normalized();
    wall.rotation.col(0) = across;
    wall.rotation.col(1) = Eigen::Vector3d::UnitZ().cross(across).normalized();
    wall.rotation.col(2) = across.cross(wall.rotation.col(1));
    wall.half_extent = Eigen::Vector3d(0.1, 8.0, 4.0);
    std::vector<Eigen::Vector3d> wall_cloud;
    test::sampleOrientedBox(wall, 0.15, wall_cloud);
    const std::vector<Eigen::Vector3d> too_many(20001, Eigen::Vector3d::Zero());

    CmpccController controller(reference, corridor, settings);
    controller.setPointCloud(detour_cloud, 0.0);
    StateEstimate estimate{reference.position(0.0), Eigen::Vector3d::Zero()};
    double time = 0.0;
    const auto fly = [&](int steps) { flyOnThePlan(controller, time, estimate, steps); };
    fly(5);
    // A ball that will cross the reference 1.2 s ahead (before the column), handed over as a
    // moving obstacle: its rows are appended to the tubes' fixed capacity.
    const double crossing = controller.lastStep().reference_time + 1.2;
    const Eigen::Vector3d side =
        Eigen::Vector3d::UnitZ().cross(reference.velocity(crossing)).normalized();
    std::vector<local::MovingObstacle> ball(1);
    ball[0].velocity = side;
    ball[0].center = reference.position(crossing) - 1.2 * side;
    ball[0].radius = 0.3;
    ball[0].stamp = time;
    int most_rows = 0;
    EXPECT_EQ(allocationsDuring([&] {
                controller.setMovingObstacles(ball);
                flyOnThePlan(controller, time, estimate, 100, [&] {
                  most_rows = std::max(most_rows, controller.lastStep().local.moving_obstacle_rows);
                });
              }),
              0);
    EXPECT_GT(most_rows, 0);
    EXPECT_GT(controller.statistics().local_detoured_steps, 0);
    ball.clear();
    controller.setMovingObstacles(ball);
    EXPECT_EQ(allocationsDuring([&] {
                controller.setPointCloud(wall_cloud, time);
                fly(100);
              }),
              0);
    EXPECT_GT(controller.statistics().local_blocked_steps, 0);
    EXPECT_EQ(allocationsDuring([&] {
                controller.setPointCloud(too_many, time);
                fly(3);
              }),
              0);
    EXPECT_GT(controller.statistics().local_corridor_failures, 0);
  }
}

}  // namespace
}  // namespace cmpcc
