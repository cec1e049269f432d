// The ROS-free logic of the flight-stack node: hover before the plan, the flags, the swaps,
// rejected odometry, and no allocation per step after set-up.

#include "cmpcc/node/controller_node.hpp"
#include "cmpcc/node/face_corridor.hpp"
#include "cmpcc/node/path_reference.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "mpc/test_track.hpp"
#include "support/allocation_counter.hpp"

namespace cmpcc::node {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Flies the node in the perfect-tracking loop: the vehicle is where the command says, sampled at
// the command rate, and every fifth command tick is a planner step (20 Hz and 100 Hz).
struct PerfectLoop {
  ControllerNode& node;
  double time = 0.0;
  Eigen::Vector3d position;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  long tick = 0;
  std::function<void(const FlightCommand&)> on_command = nullptr;

  void run(int ticks) {
    for (int i = 0; i < ticks; ++i, ++tick) {
      time = 0.01 * static_cast<double>(tick);
      node.onOdometry({position, velocity, time}, 0.0);
      if (tick % 5 == 0) node.plan(time);
      const std::optional<FlightCommand> command = node.command(time);
      ASSERT_TRUE(command.has_value());
      if (on_command) on_command(*command);
      position = command->position;
      velocity = command->velocity;
    }
  }
};

TEST(ControllerNode, NoCommandBeforeOdometryThenHoverWhereTheVehicleIs) {
  ControllerNode node(NodeSettings{});
  EXPECT_FALSE(node.command(0.0).has_value());
  EXPECT_EQ(node.status().state, NodeState::waiting);
  EXPECT_STREQ(node.status().waiting_for, "reference");
  const Eigen::Vector3d where(1.0, -2.0, 0.7);
  node.onOdometry({where, Eigen::Vector3d(0.2, 0.0, 0.0), 0.0}, 0.4);
  EXPECT_FALSE(node.plan(0.0));  // no reference, no corridor: nothing to plan
  const std::optional<FlightCommand> hover = node.command(0.05);
  ASSERT_TRUE(hover.has_value());
  EXPECT_EQ(hover->flag, TrajectoryFlag::empty);
  EXPECT_EQ(hover->position, where);
  EXPECT_EQ(hover->velocity, Eigen::Vector3d::Zero());
  EXPECT_EQ(hover->acceleration, Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(hover->yaw, 0.4);
  EXPECT_EQ(node.status().state, NodeState::hovering);
  // The hover point is the first measurement, not the latest (the vehicle is held, not chased).
  node.onOdometry({where + Eigen::Vector3d(0.3, 0.0, 0.0), Eigen::Vector3d::Zero(), 0.01}, 0.4);
  EXPECT_EQ(node.command(0.06)->position, where);
}

TEST(ControllerNode, NotReadyUntilTheFirstPlanThenFliesInsideTheCorridor) {
  const Trajectory reference = scenario::figureEightReference();
  const Corridor corridor = scenario::figureEightCorridor();
  ControllerNode node(NodeSettings{});
  node.setCorridor(corridor);
  EXPECT_STREQ(node.status().waiting_for, "reference");
  node.setReference(reference);
  EXPECT_STREQ(node.status().waiting_for, "odometry");
  // A flying start, as in the paper's experiments: the re-timing then keeps the reference's pace.
  PerfectLoop loop{node, 0.0, reference.position(0.0), reference.velocity(0.0)};
  int ready = 0;
  double worst_clearance = 1e9;
  loop.on_command = [&](const FlightCommand& command) {
    ASSERT_TRUE(command.position.allFinite() && command.velocity.allFinite() &&
                command.acceleration.allFinite() && std::isfinite(command.yaw));
    if (command.flag == TrajectoryFlag::ready) ++ready;
    worst_clearance =
        std::min(worst_clearance, test::corridorClearance(corridor, command.position));
  };
  loop.run(1);
  EXPECT_EQ(node.status().steps, 1);
  EXPECT_EQ(ready, 1);  // the first tick plans before it commands: ready at once
  loop.run(600);        // 6 s of the 20 s lap
  EXPECT_EQ(ready, 601);
  EXPECT_EQ(node.status().state, NodeState::flying);
  EXPECT_EQ(node.status().controller.fallbacks, 0);
  // The tube keeps the plan its 5 cm margin inside (minus the solver's tolerance).
  EXPECT_GT(worst_clearance, node.settings().controller.mpc.tube_margin - 1e-3);
  // 6 s on the lap: the re-timing advanced by about the flight time (measured: 0.68 s behind,
  // the jerk bound of 8 m/s^3 holds the plan back in the turns).
  EXPECT_NEAR(node.status().last_step.reference_time, 5.95, 1.0);
}

TEST(ControllerNode, StepsAndCommandsDoNotAllocateAfterSetUp) {
  ControllerNode node(NodeSettings{});
  const Trajectory reference = scenario::figureEightReference();
  node.setReference(reference);
  node.setCorridor(scenario::figureEightCorridor());
  PerfectLoop loop{node, 0.0, reference.position(0.0)};
  loop.run(20);
  const long before = test::allocationCount();
  loop.run(400);
  EXPECT_EQ(test::allocationCount() - before, 0);
  // Rejected odometry too (NaN, then a repeat: stale).
  const long before_faults = test::allocationCount();
  node.onOdometry({Eigen::Vector3d::Constant(kNaN), Eigen::Vector3d::Zero(), loop.time}, 0.0);
  node.plan(loop.time + 0.05);
  node.command(loop.time + 0.05);
  node.plan(loop.time + 0.1);
  node.command(loop.time + 0.1);
  node.rejectOdometry("wrong frame");
  EXPECT_EQ(test::allocationCount() - before_faults, 0);
}

// disturbance_observer.odometry_rate: a message between two plans updates the estimate the
// next command subtracts (without it the command waits for the next plan), without allocating.
TEST(ControllerNode, AtOdometryRateEachMessageMovesTheCommandsFeedForward) {
  const Trajectory reference = scenario::figureEightReference();
  for (const bool odometry_rate : {true, false}) {
    SCOPED_TRACE(odometry_rate ? "odometry rate" : "per step");
    NodeSettings settings;
    settings.controller.disturbance_observer.odometry_rate = odometry_rate;
    ControllerNode node(settings);
    node.setReference(reference);
    node.setCorridor(scenario::figureEightCorridor());
    PerfectLoop loop{node, 0.0, reference.position(0.0)};
    loop.run(22);
    const double time = loop.time + 0.005;
    const FlightCommand before = *node.command(time);
    const long allocations = test::allocationCount();
    // 0.1 m/s faster along x than the plan, between two planner steps.
    node.onOdometry({before.position, before.velocity + Eigen::Vector3d(0.1, 0.0, 0.0), time}, 0.0);
    const FlightCommand after = *node.command(time);
    EXPECT_EQ(test::allocationCount() - allocations, 0);
    ASSERT_TRUE(after.acceleration.allFinite());
    if (odometry_rate) {
      // 0.1 m/s in 5 ms beyond the plan is 20 m/s^2 of residual along x, at the gain per
      // sample 1 - 0.5^(0.005 / 0.05) = 0.067: the estimate rises by about 1.3 m/s^2. The loop's
      // previous message lags the plan by one tick (-0.01 a), which moves that by 0.13 a at most.
      EXPECT_LT(after.acceleration.x(), before.acceleration.x() - 0.5);
    } else {
      EXPECT_EQ(after.acceleration, before.acceleration);
    }
  }
}

TEST(ControllerNode, BadOdometryIsReportedAndTheCommandStaysFinite) {
  const Trajectory reference = scenario::figureEightReference();
  ControllerNode node(NodeSettings{});
  node.setReference(reference);
  node.setCorridor(scenario::figureEightCorridor());
  PerfectLoop loop{node, 0.0, reference.position(0.0)};
  loop.run(100);
  node.plan(loop.time);  // uses the latest odometry
  const double time = loop.time + 0.05;
  // No new odometry for the next step: the last one again, stamp and all (a dropout).
  node.plan(time);
  EXPECT_EQ(node.status().last_step.failure, FailureReason::stale_estimate);
  EXPECT_EQ(node.status().state, NodeState::fallback);
  EXPECT_STREQ(node.status().reason, toString(FailureReason::stale_estimate));
  EXPECT_TRUE(node.command(time)->position.allFinite());
  node.onOdometry({Eigen::Vector3d(kNaN, 0.0, 0.0), Eigen::Vector3d::Zero(), time + 0.05}, 0.0);
  node.plan(time + 0.05);
  EXPECT_EQ(node.status().last_step.failure, FailureReason::invalid_estimate);
  EXPECT_STREQ(node.status().reason, toString(FailureReason::invalid_estimate));
  EXPECT_TRUE(node.command(time + 0.05)->position.allFinite());
  EXPECT_EQ(node.status().controller.rejected_estimates, 2);
  // Odometry resumes: the node flies its own solves again.
  loop.tick += 10;
  loop.run(50);
  EXPECT_EQ(node.status().state, NodeState::flying);
  EXPECT_STREQ(node.status().reason, "");
}

TEST(ControllerNode, AReferenceSwapMidFlightDoesNotJumpTheCommand) {
  const Trajectory reference = scenario::figureEightReference();
  ControllerNode node(NodeSettings{});
  node.setReference(reference);
  node.setCorridor(scenario::figureEightCorridor());
  PerfectLoop loop{node, 0.0, reference.position(0.0)};
  double largest_step = 0.0;
  Eigen::Vector3d previous = loop.position;
  loop.on_command = [&](const FlightCommand& command) {
    largest_step = std::max(largest_step, (command.position - previous).norm());
    previous = command.position;
  };
  loop.run(300);
  const double before_swap = largest_step;
  // The same lap, split into more pieces: a replan of the global planner.
  node.setReference(scenario::figureEightReference(120));
  EXPECT_EQ(node.status().references_received, 2);
  loop.run(300);
  // One command tick moves the command by speed x 10 ms; the lap's peak speed is below 4 m/s, so
  // a swap that jumped would show a step above 4 cm.
  EXPECT_LT(before_swap, 0.04);
  EXPECT_LT(largest_step, 0.04);
  EXPECT_EQ(node.status().state, NodeState::flying);
}

TEST(ControllerNode, AnOpenReferenceEndsCompleted) {
  // 2 m along x in 4 s, rest to rest, inside a box.
  StampedPath path;
  for (int i = 0; i <= 8; ++i) {
    const double s = i / 8.0;
    path.times.push_back(4.0 * s);
    path.positions.emplace_back(2.0 * s * s * (3.0 - 2.0 * s), 0.0, 1.0);
  }
  const Trajectory reference = referenceFromPath(path);
  Polyhedron::Normals normals(6, 3);
  normals << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  Eigen::VectorXd offsets(6);
  offsets << 3.0, 1.0, 1.0, 1.0, 2.0, 0.0;
  ControllerNode node(NodeSettings{});
  node.setReference(reference);
  node.setCorridor(Corridor({Polyhedron(normals, offsets)}));
  PerfectLoop loop{node, 0.0, reference.position(0.0)};
  loop.run(300);
  EXPECT_NE(node.status().flag, TrajectoryFlag::completed);  // 3 s of a 4 s track
  loop.run(400);
  EXPECT_EQ(node.status().flag, TrajectoryFlag::completed);
  EXPECT_EQ(node.status().state, NodeState::completed);
  EXPECT_LT((loop.position - Eigen::Vector3d(2.0, 0.0, 1.0)).norm(), 0.05);
  // A new reference from there (back to the start) is flown: ready again, not completed.
  StampedPath back = path;
  std::reverse(back.positions.begin(), back.positions.end());
  node.setReference(referenceFromPath(back));
  loop.run(100);
  EXPECT_EQ(node.status().flag, TrajectoryFlag::ready);
  EXPECT_LT(loop.position.x(), 1.9);
}

TEST(PathReference, ReproducesACubicAndRefusesBadPaths) {
  // A cubic through 6 stamped poses: the not-a-knot spline is that cubic.
  const auto cubic = [](double t) {
    return Eigen::Vector3d(1.0 + t - 0.5 * t * t + 0.1 * t * t * t, 2.0 * t, 0.3 * t * t);
  };
  StampedPath path;
  for (int i = 0; i < 6; ++i) {
    const double t = 0.4 * i + (i % 2) * 0.05;  // uneven stamps
    path.times.push_back(100.0 + t);            // absolute stamps: the fit starts at 0
    path.positions.push_back(cubic(t));
  }
  const Trajectory reference = referenceFromPath(path);
  EXPECT_DOUBLE_EQ(reference.startTime(), 0.0);
  EXPECT_FALSE(reference.isClosed());
  for (double t = 0.0; t <= reference.endTime(); t += 0.07) {
    EXPECT_LT((reference.position(t) - cubic(t)).norm(), 1e-9) << t;
  }
  StampedPath short_path = path;
  short_path.times.resize(3);
  short_path.positions.resize(3);
  EXPECT_THROW(
      {
        try {
          referenceFromPath(short_path);
        } catch (const std::invalid_argument& error) {
          EXPECT_NE(std::string(error.what()).find("3 poses"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
  StampedPath backwards = path;
  backwards.times[4] = backwards.times[3];
  try {
    referenceFromPath(backwards);
    ADD_FAILURE() << "a repeated stamp was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("pose 4"), std::string::npos) << error.what();
  }
  StampedPath broken = path;
  broken.positions[2].y() = kNaN;
  EXPECT_THROW(referenceFromPath(broken), std::invalid_argument);
  EXPECT_THROW(referenceFromPath(StampedPath{}), std::invalid_argument);
}

TEST(PathReference, APathThatReturnsToItsStartIsALap) {
  StampedPath path;
  for (int i = 0; i <= 12; ++i) {
    const double angle = 2.0 * M_PI * i / 12.0;
    path.times.push_back(0.5 * i);
    path.positions.emplace_back(std::cos(angle), std::sin(angle), 1.0);
  }
  path.positions.back() = path.positions.front();
  const Trajectory lap = referenceFromPath(path);
  EXPECT_TRUE(lap.isClosed());
  EXPECT_LT((lap.velocity(0.0) - lap.velocity(lap.endTime())).norm(), 1e-9);
}

TEST(FaceCorridor, PointsAndNormalsOfTheAuthorsMessage) {
  // The box [0, 2] x [-1, 1] x [0, 1], normals not unit length, one face given twice.
  FacePolyhedron box;
  box.points = {{2, 0, 0}, {0, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, 0}, {2, 5, 7}};
  box.normals = {{3, 0, 0}, {-1, 0, 0}, {0, 2, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -4}, {1, 0, 0}};
  const Corridor corridor = corridorFromFaces({box});
  ASSERT_EQ(corridor.size(), 1u);
  EXPECT_EQ(corridor.polyhedron(0).faceCount(), 6);  // the duplicate dropped
  EXPECT_NEAR(corridor.polyhedron(0).signedDistance({1.0, 0.0, 0.5}), -0.5, 1e-12);
  EXPECT_TRUE(corridor.polyhedron(0).contains({1.99, 0.99, 0.99}));
  EXPECT_FALSE(corridor.polyhedron(0).contains({2.01, 0.0, 0.5}));

  FacePolyhedron zero = box;
  zero.normals[2].setZero();
  EXPECT_THROW(corridorFromFaces({box, zero}), std::invalid_argument);
  FacePolyhedron open = box;  // without its top: unbounded
  open.points.erase(open.points.begin() + 4);
  open.normals.erase(open.normals.begin() + 4);
  try {
    corridorFromFaces({box, open});
    ADD_FAILURE() << "an unbounded polyhedron was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("polyhedron 1"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("unbounded"), std::string::npos) << error.what();
  }
  FacePolyhedron mismatched = box;
  mismatched.normals.pop_back();
  EXPECT_THROW(corridorFromFaces({mismatched}), std::invalid_argument);
  EXPECT_THROW(corridorFromFaces({}), std::invalid_argument);
}

TEST(YawMode, VelocityYawAndItsRate) {
  double yaw = 7.0;
  double rate = 7.0;
  EXPECT_FALSE(velocityYaw({0.1, 0.0, 3.0}, {0, 1, 0}, 0.3, yaw, rate));
  EXPECT_EQ(yaw, 7.0);
  // On a circle of radius r at speed v: yaw = heading, rate = v / r.
  ASSERT_TRUE(velocityYaw({0.0, 2.0, 0.0}, {-4.0 / 1.5, 0.0, 0.0}, 0.3, yaw, rate));
  EXPECT_NEAR(yaw, M_PI / 2.0, 1e-15);
  EXPECT_NEAR(rate, 2.0 / 1.5, 1e-12);
  EXPECT_NEAR(yawOf(std::cos(0.35), 0.0, 0.0, std::sin(0.35)), 0.7, 1e-12);
  EXPECT_EQ(parseYawMode("velocity"), YawMode::velocity);
  EXPECT_THROW(parseYawMode("north"), std::invalid_argument);
}

}  // namespace
}  // namespace cmpcc::node
