// The controller's local corridor mode in perfect-tracking closed loops (the next estimate is the
// plan one step on) on planner-made tracks, with the world's obstacles sampled into the point
// cloud: an obstacle the global corridor does not know is flown around, a filled passage is
// stopped short of, and undisturbed tracks keep their pace.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "cmpcc/mpc/controller.hpp"
#include "cmpcc/mpc/settings_description.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "mpc/local_corridor_world.hpp"
#include "support/build_kind.hpp"
#include "support/planner_tracks.hpp"

namespace cmpcc {
namespace {

using test::leastDistance;
using test::worldCloud;

// The planner inflates the obstacles by 0.2 m, so its references keep 0.2 m from them, and the
// plans 0.15 m (the tube margin): the cutter's clearance (radius + min_overlap = 0.15 m) leaves
// such a seed free.
constexpr double kRadius = 0.12;
constexpr double kOverlap = 0.03;
constexpr double kSpacing = 0.1;

ControllerSettings localSettings(CorridorSource source, int horizon = 20) {
  ControllerSettings settings;
  settings.mpc.horizon = horizon;
  settings.corridor_source = static_cast<int>(source);
  settings.local_corridor.robot_radius = kRadius;
  settings.local_corridor.min_overlap = kOverlap;
  return settings;
}

struct Flight {
  /// The flown path: the plan sampled 5 times a step.
  std::vector<Eigen::Vector3d> path;
  /// Flight time (s) at which the re-timing first reached the reference's end (NaN: never).
  double completion_time = std::numeric_limits<double>::quiet_NaN();
  double final_speed = 0.0;
  Eigen::Vector3d final_position = Eigen::Vector3d::Zero();
  StepReport last;
  ControllerStatistics statistics;
  int unsolved_steps = 0;
  int blocked_steps = 0;
  bool finite = true;
};

Flight fly(const Trajectory& reference, const Corridor& corridor,
           const ControllerSettings& settings, const std::vector<Eigen::Vector3d>& cloud,
           double flight_time) {
  CmpccController controller(reference, corridor, settings);
  controller.setPointCloud(cloud, 0.0);
  const double dt = controller.settings().mpc.dt;
  StateEstimate estimate{reference.position(reference.startTime()), Eigen::Vector3d::Zero()};
  Flight flight;
  const int steps = static_cast<int>(std::ceil(flight_time / dt));
  double time = 0.0;
  for (int step = 0; step < steps; ++step) {
    const TrajectoryPlan& plan = controller.step(time, estimate);
    const StepReport& report = controller.lastStep();
    flight.finite = flight.finite && plan.isFinite();
    if (report.source != PlanSource::solved) ++flight.unsolved_steps;
    if (report.local.status == local::LocalCorridorStatus::blocked) ++flight.blocked_steps;
    if (std::isnan(flight.completion_time) &&
        report.reference_time >= reference.startTime() + reference.duration()) {
      flight.completion_time = time;
    }
    for (int i = 0; i < 5; ++i) flight.path.push_back(plan.sample(time + 0.2 * i * dt).position);
    time += dt;
    const PlanSample next = plan.sample(time);
    estimate = {next.position, next.velocity};
    flight.last = report;
  }
  flight.final_speed = estimate.velocity.norm();
  flight.final_position = estimate.position;
  flight.statistics = controller.statistics();
  return flight;
}

// Where along the middle of the reference the world leaves the most room (reference time, s).
double roomiestTime(const Trajectory& reference, const std::vector<Eigen::Vector3d>& cloud,
                    double* room) {
  double best_time = reference.startTime() + 0.5 * reference.duration();
  *room = -1.0;
  for (double fraction = 0.35; fraction <= 0.65; fraction += 0.01) {
    const double t = reference.startTime() + fraction * reference.duration();
    const double clearance = leastDistance({reference.position(t)}, cloud);
    if (clearance > *room) {
      *room = clearance;
      best_time = t;
    }
  }
  return best_time;
}

bool insideBox(const planning::OrientedBox& box, const Eigen::Vector3d& point) {
  const Eigen::Vector3d local = box.rotation.transpose() * (point - box.center);
  return (local.cwiseAbs() - box.half_extent).maxCoeff() < 0.0;
}

// The obstacle tests' horizon (stages of 0.05 s): the cutter sees an obstacle when the seed
// (the plan over the horizon) reaches it, and a side step of 0.6 m under the jerk bound of
// 8 m/s^3 takes 0.77 s (j t^3 / 6) plus the braking that a detour found late needs: 1 s at up
// to 4 m/s is too short (room seed 1 then ends within the clearance of the column), 2 s is not.
constexpr int kLookAhead = 40;

// The planner tracks the obstacle tests run on: forests and rooms, seeds 1 to 3 (a sanitizer
// build: seed 1 only).
const std::vector<std::size_t> kObstacleTracks = test::kSanitizedBuild
                                                     ? std::vector<std::size_t>{0, 1}
                                                     : std::vector<std::size_t>{0, 1, 4, 5, 8, 9};

// (1) A column on the reference that the global corridor does not know: the global corridor
// flies through it, the local corridor around it, keeping the radius from every cloud point, and
// completes the track.
TEST(ControllerLocalCorridor, FliesAroundAnObstacleTheGlobalCorridorDoesNotKnow) {
  int tracks_flown = 0;
  for (const std::size_t index : kObstacleTracks) {
    const test::PlannerTrack& track = test::plannerTrack(index);
    SCOPED_TRACE(track.name());
    std::vector<Eigen::Vector3d> cloud = worldCloud(track.world.world, kSpacing);
    double room = 0.0;
    const double t_obstacle = roomiestTime(track.reference, cloud, &room);
    // A detour needs the column's half diagonal, its clearance and the tube margin on one side.
    if (room < 1.2) continue;
    ++tracks_flown;
    planning::OrientedBox column;
    column.center = track.reference.position(t_obstacle);
    column.center.z() = 0.5 * (track.world.world.bounds_min.z() + track.world.world.bounds_max.z());
    column.half_extent = Eigen::Vector3d(
        0.25, 0.25, 0.5 * (track.world.world.bounds_max.z() - track.world.world.bounds_min.z()));
    std::vector<Eigen::Vector3d> column_points;
    test::sampleOrientedBox(column, kSpacing, column_points);
    cloud.insert(cloud.end(), column_points.begin(), column_points.end());
    const double flight_time = track.reference.duration() + 4.0;

    const Flight global =
        fly(track.reference, track.corridor, localSettings(CorridorSource::global, kLookAhead),
            cloud, flight_time);
    int global_inside = 0;
    for (const Eigen::Vector3d& p : global.path) global_inside += insideBox(column, p) ? 1 : 0;
    EXPECT_GT(global_inside, 0) << "the global corridor's flight should cross the column";

    const Flight local = fly(track.reference, track.corridor,
                             localSettings(CorridorSource::local, kLookAhead), cloud, flight_time);
    EXPECT_TRUE(local.finite);
    for (const Eigen::Vector3d& p : local.path) ASSERT_FALSE(insideBox(column, p));
    EXPECT_GE(leastDistance(local.path, cloud), kRadius);
    EXPECT_GT(local.statistics.local_detoured_steps, 0);
    EXPECT_EQ(local.statistics.local_corridor_failures, 0);
    EXPECT_FALSE(std::isnan(local.completion_time)) << "the local flight did not complete";
    EXPECT_LT((local.final_position -
               track.reference.position(track.reference.startTime() + track.reference.duration()))
                  .norm(),
              0.1);
  }
  EXPECT_GE(tracks_flown, static_cast<int>(test::repetitions(3, 1)))
      << "too few tracks with room for the column";
}

// (2) A wall across the whole passage (floor to ceiling, wall to wall): the local corridor is
// blocked, the vehicle slows down along the reference and stops short of the wall, never closer
// than the radius to a point, and the step reports why.
TEST(ControllerLocalCorridor, StopsShortOfAFilledPassageAndSaysWhy) {
  for (const std::size_t index : kObstacleTracks) {
    const test::PlannerTrack& track = test::plannerTrack(index);
    SCOPED_TRACE(track.name());
    std::vector<Eigen::Vector3d> cloud = worldCloud(track.world.world, kSpacing);
    const double t_wall = track.reference.startTime() + 0.5 * track.reference.duration();
    Eigen::Vector3d across = track.reference.velocity(t_wall);
    across.z() = 0.0;
    ASSERT_GT(across.norm(), 0.1);
    across.normalize();
    planning::OrientedBox wall;
    wall.center = track.reference.position(t_wall);
    wall.center.z() = 0.5 * (track.world.world.bounds_min.z() + track.world.world.bounds_max.z());
    wall.rotation.col(0) = across;
    wall.rotation.col(1) = Eigen::Vector3d::UnitZ().cross(across);
    wall.rotation.col(2) = Eigen::Vector3d::UnitZ();
    // Wider than the world's diagonal, as high as the world: nothing passes.
    wall.half_extent = Eigen::Vector3d(
        0.1, 16.0, 0.5 * (track.world.world.bounds_max.z() - track.world.world.bounds_min.z()));
    std::vector<Eigen::Vector3d> wall_points;
    test::sampleOrientedBox(wall, 0.15, wall_points);
    cloud.insert(cloud.end(), wall_points.begin(), wall_points.end());

    // Far past the time the reference reaches the wall: the stop must hold.
    const double flight_time = 0.5 * track.reference.duration() + 6.0;
    const Flight local = fly(track.reference, track.corridor, localSettings(CorridorSource::local),
                             cloud, flight_time);
    EXPECT_TRUE(local.finite);
    const double least = leastDistance(local.path, cloud);
    EXPECT_GE(least, kRadius);
    // The wall divides the world: the path stays on the side it starts on (a curved reference
    // may meet the wall before its middle).
    const double start_side = (local.path.front() - wall.center).dot(across);
    for (const Eigen::Vector3d& p : local.path) {
      ASSERT_GT((p - wall.center).dot(across) * start_side, 0.0)
          << "passed the wall at " << p.transpose();
    }
    // At rest (the perfect tracking's state is the plan's: 1 cm/s is the solver's tolerance on a
    // plan at rest) and short of the wall: no farther than where the seed first comes within the
    // clearance plus the stop distance, with 0.3 m for the tube margin and the braking's
    // last metres.
    EXPECT_LT(local.final_speed, 0.01);
    const double to_wall = leastDistance({local.final_position}, wall_points);
    EXPECT_GE(to_wall, kRadius + kOverlap);
    EXPECT_LE(to_wall,
              kRadius + kOverlap + localSettings(CorridorSource::local).local_stop_distance + 0.3);
    EXPECT_EQ(local.last.local.status, local::LocalCorridorStatus::blocked);
    EXPECT_NE(local.last.local.cause, local::BlockCause::none);
    EXPECT_TRUE(std::isfinite(local.last.local.stop_time));
    EXPECT_LT(local.last.local.stop_time, t_wall);
    EXPECT_GT(local.statistics.local_blocked_steps, 0);
    EXPECT_EQ(local.statistics.local_blocked_steps, local.blocked_steps);
    EXPECT_TRUE(std::isnan(local.completion_time));
  }
}

// (3) Undisturbed planner tracks (every kind, seeds 1 and 2; a sanitizer build: seed 1) with
// the world as the cloud: the
// local corridor keeps the radius from every point and the flight the reference's pace (within
// 2 % of its duration; the global corridor's flights complete on the reference's clock).
TEST(ControllerLocalCorridor, UndisturbedPlannerTracksKeepTheRadiusAndThePace) {
  // The sanitizer build flies a forest and a room (a minute there).
  for (std::size_t index = 0; index < test::repetitions(8, 2); ++index) {
    const test::PlannerTrack& track = test::plannerTrack(index);
    SCOPED_TRACE(track.name());
    const std::vector<Eigen::Vector3d> cloud = worldCloud(track.world.world, kSpacing);
    const double duration = track.reference.duration();
    for (const CorridorSource source : {CorridorSource::local, CorridorSource::intersected}) {
      SCOPED_TRACE(toString(source));
      const Flight flight =
          fly(track.reference, track.corridor, localSettings(source), cloud, duration + 3.0);
      EXPECT_TRUE(flight.finite);
      EXPECT_EQ(flight.unsolved_steps, 0);
      EXPECT_EQ(flight.statistics.local_corridor_failures, 0);
      EXPECT_GE(leastDistance(flight.path, cloud), kRadius);
      ASSERT_FALSE(std::isnan(flight.completion_time));
      EXPECT_LE(flight.completion_time, 1.02 * duration);
    }
  }
}

// Intersected: every stage's tube is the intersection of the local polyhedron's slice and the
// global corridor's at the same point: its vertices satisfy both slices' rows (1e-9 m: the
// clipping's rounding) and its area is at most either's (where no global row is left the
// global slice was redundant or disjoint), and the global rows do cut the local slices.
TEST(ControllerLocalCorridor, IntersectedTubesAreBothSlices) {
  const Trajectory reference = scenario::figureEightReference();
  const Corridor corridor = scenario::figureEightCorridor();
  ControllerSettings settings = localSettings(CorridorSource::intersected);
  planning::OrientedBox column;
  // Beside the track (the figure-eight's corridor leaves no room to go around an obstacle on
  // it): the local polyhedra are then cut by it and by the map, and the global corridor's
  // narrower boxes cut them.
  column.center = reference.position(6.0) + Eigen::Vector3d(0.0, 0.0, 2.5);
  column.half_extent = Eigen::Vector3d(1.0, 1.0, 0.5);
  std::vector<Eigen::Vector3d> cloud;
  test::sampleOrientedBox(column, kSpacing, cloud);
  CmpccController controller(reference, corridor, settings);
  controller.setPointCloud(cloud, 0.0);
  StateEstimate estimate{reference.position(0.0), Eigen::Vector3d::Zero()};
  double time = 0.0;
  int global_rows = 0;
  for (int step = 0; step < 200; ++step) {
    const TrajectoryPlan& plan = controller.step(time, estimate);
    ASSERT_EQ(controller.lastStep().failure, FailureReason::none) << "step " << step;
    const local::LocalCorridorCutter& cutter = *controller.localCutter();
    for (int k = 1; k <= settings.mpc.horizon; ++k) {
      const PolygonTube& tube = controller.tube(k);
      ASSERT_TRUE(tube.hasRows()) << "step " << step << " stage " << k;
      const auto inside = [&](const PolygonTube& slice) {
        for (int v = 0; v < tube.vertexCount(); ++v) {
          for (int r = 0; r < slice.rowCount(); ++r) {
            if (slice.C.row(r).dot(tube.vertices.row(v).transpose()) > slice.b(r) + 1e-9) {
              return false;
            }
          }
        }
        return slice.hasRows() && tube.area <= slice.area + 1e-9;
      };
      PolygonTube slice;
      buildTube(cutter.polyhedron(tube.polyhedron), tube.point, tube.tangent, slice);
      ASSERT_TRUE(inside(slice)) << "step " << step << " stage " << k;
      // The global polyhedron is the controller's search's (with its hint): one of them.
      bool has_global = false;
      for (int r = 0; r < tube.rowCount(); ++r) has_global = has_global || tube.faces(r) <= -2;
      bool in_global = false;
      for (std::size_t j = 0; j < corridor.size() && has_global && !in_global; ++j) {
        buildTube(corridor.polyhedron(j), tube.point, tube.tangent, slice);
        in_global = inside(slice);
      }
      ASSERT_TRUE(in_global || !has_global) << "step " << step << " stage " << k;
      for (int r = 0; r < tube.rowCount(); ++r) global_rows += tube.faces(r) <= -2 ? 1 : 0;
    }
    time += settings.mpc.dt;
    const PlanSample next = plan.sample(time);
    estimate = {next.position, next.velocity};
  }
  EXPECT_GT(global_rows, 0);
}

// A post 0.1 m beside the vehicle, inside the cutter's 0.15 m clearance: no corridor holds the
// vehicle. It moves away from the post (horizontally, at most local_escape_speed), re-planned
// each step, until a corridor holds it again: with 1.5 m/s and the acceleration limit of
// 10 m/s^2 the 5 cm take 0.1 s, so a few steps. With the speed 0 it holds still beside the post
// (the stop), however long.
TEST(ControllerLocalCorridor, InsideTheClearanceTheVehicleMovesAwayFromThePoints) {
  const test::PlannerTrack& track = test::plannerTrack(0);
  const Eigen::Vector3d start = track.reference.position(track.reference.startTime());
  std::vector<Eigen::Vector3d> post;
  for (int i = -5; i <= 5; ++i) post.push_back(start + Eigen::Vector3d(0.0, 0.1, 0.05 * i));
  const auto postDistance = [&](const Eigen::Vector3d& p) {
    double least = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& q : post) least = std::min(least, (p - q).norm());
    return least;
  };
  for (const double speed : {1.5, 0.0}) {
    SCOPED_TRACE(speed);
    ControllerSettings settings = localSettings(CorridorSource::local);
    settings.local_escape_speed = speed;
    CmpccController controller(track.reference, track.corridor, settings);
    controller.setPointCloud(post, 0.0);
    StateEstimate estimate{start, Eigen::Vector3d::Zero()};
    double time = 0.0;
    int first_solved = -1;
    double least = postDistance(start);
    for (int step = 0; step < 20 && first_solved < 0; ++step) {
      const TrajectoryPlan& plan = controller.step(time, estimate);
      ASSERT_TRUE(plan.isFinite());
      const StepReport& report = controller.lastStep();
      if (report.source == PlanSource::solved) {
        first_solved = step;
        break;
      }
      EXPECT_EQ(report.failure, FailureReason::no_local_corridor);
      EXPECT_EQ(report.source, speed > 0.0 ? PlanSource::escape : PlanSource::stop);
      for (int j = 1; j <= 10; ++j) {
        const PlanSample sample = plan.sample(time + 0.01 * j);
        EXPECT_LE(sample.velocity.head<2>().norm(), speed + 1e-9);
        EXPECT_LE(sample.velocity.y(), 1e-12) << "towards the post";
        least = std::min(least, postDistance(sample.position));
      }
      time += settings.mpc.dt;
      const PlanSample next = plan.sample(time);
      estimate = {next.position, next.velocity};
    }
    if (speed > 0.0) {
      EXPECT_GE(first_solved, 1);
      EXPECT_LE(first_solved, 6) << "still inside the clearance";
      EXPECT_GT(controller.statistics().local_escape_steps, 0);
      EXPECT_GE(least, postDistance(start) - 1e-12) << "closer to the post";
    } else {
      EXPECT_EQ(first_solved, -1);
      EXPECT_EQ(controller.statistics().local_escape_steps, 0);
      EXPECT_LT((estimate.position - start).norm(), 1e-12);
    }
  }
}

// No cloud yet, or more points than the cutter holds: no corridor, a stop at once, the reason
// reported and counted; never a NaN.
// The closest a perfect-tracking flight of the figure-eight (intersected mode, an empty cloud)
// comes to the surface of a 0.3 m ball crossing the reference at 1 m/s exactly when the vehicle,
// on time, is there (s after the 5th step), sampled 5 times a step; with or without the ball
// handed over as a moving obstacle.
double closestToACrossingBall(bool handed_over, double crossing_after) {
  const Trajectory reference = scenario::figureEightReference();
  const Corridor corridor = scenario::figureEightCorridor();
  const ControllerSettings settings = localSettings(CorridorSource::intersected);
  CmpccController controller(reference, corridor, settings);
  const std::vector<Eigen::Vector3d> empty;
  controller.setPointCloud(empty, 0.0);
  const double dt = settings.mpc.dt;
  StateEstimate estimate{reference.position(reference.startTime()), Eigen::Vector3d::Zero()};
  double time = 0.0;
  local::MovingObstacle ball;
  ball.radius = 0.3;
  double closest = std::numeric_limits<double>::infinity();
  for (int step = 0; step < 100; ++step) {
    const TrajectoryPlan& plan = controller.step(time, estimate);
    EXPECT_TRUE(plan.isFinite());
    if (step == 4) {
      const double crossing = controller.lastStep().reference_time + crossing_after;
      const Eigen::Vector3d side =
          Eigen::Vector3d::UnitZ().cross(reference.velocity(crossing)).normalized();
      ball.velocity = side;
      ball.center = reference.position(crossing) - crossing_after * side;
      ball.stamp = time;
      if (handed_over) controller.setMovingObstacles({ball});
    }
    if (step > 4) {
      for (int i = 0; i < 5; ++i) {
        const double at = time + 0.2 * i * dt;
        closest =
            std::min(closest, (plan.sample(at).position - ball.centerAt(at)).norm() - ball.radius);
      }
    }
    time += dt;
    const PlanSample next = plan.sample(time);
    estimate = {next.position, next.velocity};
  }
  return closest;
}

// A ball handed over as a moving obstacle: each stage is kept robot_radius (0.12 m) beyond where
// the ball will be at the stage's time, plus the tube margin, on the side the previous plan
// passes it. Measured: 0.120-0.143 m from its surface for crossings 1-2 s ahead (the rows bind
// at the stages; the path between them is sampled too), where the flight without them runs
// 0.21-0.29 m into the ball. The bound is the robot radius less 10 %, for the soft tube and the
// path between stages; without, any point inside the ball.
TEST(ControllerLocalCorridor, AMovingObstacleIsPassedWhereItWillBe) {
  for (const double ahead : {1.0, 1.5, 2.0}) {
    SCOPED_TRACE(ahead);
    const double with = closestToACrossingBall(true, ahead);
    const double without = closestToACrossingBall(false, ahead);
    std::printf("crossing %.1f s ahead: %.3f m with the rows, %.3f m without\n", ahead, with,
                without);
    EXPECT_GT(with, 0.9 * kRadius);
    EXPECT_LT(without, 0.0);
  }
}

TEST(ControllerLocalCorridor, NoCorridorStopsAndSaysWhy) {
  const test::PlannerTrack& track = test::plannerTrack(0);
  ControllerSettings settings = localSettings(CorridorSource::local);
  settings.local_corridor.max_points = 1000;
  CmpccController controller(track.reference, track.corridor, settings);
  const StateEstimate estimate{track.reference.position(track.reference.startTime()),
                               Eigen::Vector3d::Zero()};
  const TrajectoryPlan& first = controller.step(0.0, estimate);
  EXPECT_TRUE(first.isFinite());
  EXPECT_EQ(controller.lastStep().failure, FailureReason::no_local_corridor);
  EXPECT_TRUE(controller.lastStep().local.no_cloud);
  EXPECT_EQ(controller.lastStep().source, PlanSource::stop);

  const std::vector<Eigen::Vector3d> cloud(1001, Eigen::Vector3d(50.0, 50.0, 50.0));
  controller.setPointCloud(cloud, 0.05);
  const TrajectoryPlan& second = controller.step(0.05, estimate);
  EXPECT_TRUE(second.isFinite());
  EXPECT_EQ(controller.lastStep().failure, FailureReason::no_local_corridor);
  EXPECT_EQ(controller.lastStep().local.status, local::LocalCorridorStatus::too_many_points);
  EXPECT_EQ(controller.lastStep().local.cloud_stamp, 0.05);
  EXPECT_EQ(controller.lastStep().source, PlanSource::stop);
  EXPECT_EQ(controller.statistics().local_corridor_failures, 2);
  EXPECT_EQ(controller.statistics().failed_solves, 0);

  // A cloud the cutter can hold: the controller plans again.
  const std::vector<Eigen::Vector3d> few(10, Eigen::Vector3d(50.0, 50.0, 50.0));
  controller.setPointCloud(few, 0.1);
  controller.step(0.1, estimate);
  EXPECT_EQ(controller.lastStep().failure, FailureReason::none);
  EXPECT_EQ(controller.lastStep().local.status, local::LocalCorridorStatus::ok);
}

// The settings reach the table: `--set`, Python and ROS see them; the cutter is validated with
// the controller.
TEST(ControllerLocalCorridor, SettingsAreInTheTable) {
  ControllerSettings settings;
  setSetting(settings, "corridor_source", {2.0});
  setSetting(settings, "local_corridor.robot_radius", {0.25});
  setSetting(settings, "local_stop_distance", {0.5});
  EXPECT_EQ(settings.corridorSource(), CorridorSource::intersected);
  EXPECT_EQ(settings.local_corridor.robot_radius, 0.25);
  EXPECT_EQ(settings.local_stop_distance, 0.5);
  EXPECT_THROW(setSetting(settings, "corridor_source", {3.0}), std::invalid_argument);
  settings.local_corridor.min_overlap = 3.0;  // not below max_half_size (2 m)
  EXPECT_THROW(settings.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace cmpcc
