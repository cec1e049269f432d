// The obstacle study of issue 25: a Monte Carlo run's crossing ball (MonteCarloSettings::
// obstacle_speed, obstacle_crossing, obstacle_radius) and the two mechanisms of the local
// corridor that decide whether CMPCC dodges it, each flown on a draw of
// `cmpcc montecarlo --scenario forest-crossing --runs 200 --seed 1 --corridor-source 2`.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cmpcc/run/monte_carlo.hpp"
#include "cmpcc/run/monte_carlo_draw.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/sim/flight_metrics.hpp"
#include "cmpcc/sim/flight_run.hpp"
#include "support/build_kind.hpp"

namespace cmpcc::run {
namespace {

StudySpec crossingStudy(const scenario::Scenario& built) {
  StudySpec spec;
  spec.scenario_argument = built.name;
  spec.scenario_name = built.name;
  spec.seed = 1;
  spec.runs = 200;
  spec.ranges = built.montecarlo;
  return spec;
}

// Where an unmapped obstacle's centre is at flight time `time` (constant velocity).
Eigen::Vector3d ballCentre(const planning::UnmappedObstacle& ball, double time) {
  return ball.sphere.center + time * ball.motion.velocity;
}

// The drawn ball crosses the reference at right angles where a vehicle on time is at the drawn
// fraction of the reference, at that instant, with the drawn radius and speed; the map the
// corridor was planned on does not have it, and a study without obstacle ranges adds none.
TEST(ObstacleDraw, TheBallIsOnTheReferenceWhenAVehicleOnTimeIsThere) {
  const scenario::Scenario built = scenario::builtinScenario("forest-crossing");
  const StudySpec spec = crossingStudy(built);
  ASSERT_TRUE(built.world);
  const std::size_t mapped_unmapped = built.world->unmapped.size();
  for (std::uint64_t index = 0; index < 5; ++index) {
    const sim::FlightSettings before = studyFlightSettings(built, spec);
    const MonteCarloDraw draw =
        studyDraw(spec, index, nominalFlightDuration(built.reference, before));
    ASSERT_TRUE(draw.isApplied(DrawQuantity::obstacle_speed));
    const sim::FlightSettings settings = studyFlightSettings(built, spec, &draw);
    ASSERT_TRUE(settings.obstacles);
    const planning::World& world = settings.obstacles->world();
    ASSERT_EQ(world.unmapped.size(), mapped_unmapped + 1);
    const planning::UnmappedObstacle& ball = world.unmapped.back();
    ASSERT_EQ(ball.shape, planning::UnmappedObstacle::Shape::sphere);
    EXPECT_EQ(ball.sphere.radius, draw.obstacle_radius_m);
    // |velocity| is the drawn speed (its direction a unit vector: rounding of a few ulps).
    EXPECT_NEAR(ball.motion.velocity.norm(), draw.value(DrawQuantity::obstacle_speed), 1e-12);
    const double crossing_time = draw.obstacle_crossing * built.reference.duration();
    const Eigen::Vector3d on_reference =
        built.reference.position(built.reference.startTime() + crossing_time);
    // centre - v t + v t: a few ulps of coordinates of tens of metres.
    EXPECT_LT((ballCentre(ball, crossing_time) - on_reference).norm(), 1e-9) << index;
    const Eigen::Vector3d tangent =
        built.reference.velocity(built.reference.startTime() + crossing_time).normalized();
    EXPECT_LT(std::abs(ball.motion.velocity.dot(tangent)), 1e-9) << index;
    EXPECT_GE(draw.obstacle_crossing, spec.ranges.obstacle_crossing.min);
    EXPECT_LE(draw.obstacle_crossing, spec.ranges.obstacle_crossing.max);
    EXPECT_GE(draw.obstacle_radius_m, spec.ranges.obstacle_radius.min);
    EXPECT_LE(draw.obstacle_radius_m, spec.ranges.obstacle_radius.max);
  }
  // The corridor was not changed, and the default ranges (room) draw no ball.
  const scenario::Scenario room = scenario::builtinScenario("room-calm");
  StudySpec room_spec = crossingStudy(room);
  const sim::FlightSettings plain = studyFlightSettings(room, room_spec);
  const MonteCarloDraw draw = studyDraw(room_spec, 0, nominalFlightDuration(room.reference, plain));
  EXPECT_FALSE(draw.isApplied(DrawQuantity::obstacle_speed));
  const sim::FlightSettings drawn = studyFlightSettings(room, room_spec, &draw);
  ASSERT_TRUE(drawn.obstacles);
  EXPECT_TRUE(drawn.obstacles->world().unmapped.empty());
}

struct Crossing {
  sim::FlightMetrics metrics;
  double ball_speed = 0.0;
  double ball_radius = 0.0;
};

// CMPCC in intersected mode on run `index` of the crossing study with `change` applied to the
// defaults.
template <class Change>
Crossing flyCrossingWith(std::uint64_t index, Change change) {
  const scenario::Scenario built = scenario::builtinScenario("forest-crossing");
  StudySpec spec = crossingStudy(built);
  addSetting(spec.controller, parseSettingAssignment("corridor_source=2"));
  const sim::FlightSettings before = studyFlightSettings(built, spec);
  const MonteCarloDraw draw =
      studyDraw(spec, index, nominalFlightDuration(built.reference, before));
  sim::FlightSettings settings = studyFlightSettings(built, spec, &draw);
  settings.controller = sim::ControllerKind::cmpcc;
  change(settings);
  Crossing result;
  result.metrics = sim::computeMetrics(sim::runFlight(built.reference, built.corridor, settings));
  result.ball_speed = draw.value(DrawQuantity::obstacle_speed);
  result.ball_radius = draw.obstacle_radius_m;
  std::printf("run %d (ball %.2f m/s, radius %.2f m): %ld collisions, min distance %.3f m\n",
              static_cast<int>(index), result.ball_speed, result.ball_radius,
              static_cast<long>(result.metrics.collisions), result.metrics.min_obstacle_distance_m);
  return result;
}

// The same with both opt-in mechanisms (forward faces, steering within the allowance),
// `change` applied after them.
template <class Change>
Crossing flyCrossing(std::uint64_t index, Change change) {
  return flyCrossingWith(index, [&](sim::FlightSettings& settings) {
    settings.cmpcc.local_lead_faces = true;
    settings.local_cloud.steer_within_allowance = true;
    change(settings);
  });
}

// Run 11: a 0.48 m ball crossing at 1.98 m/s. Swept into the cloud along its path for 2 s (the
// default), it is a wall across the reference that blocks the cut where the vehicle is, and the
// vehicle, held at its stop, is hit (measured: -0.475 m). Handed over as a moving obstacle
// (local_cloud.moving_obstacles), each stage is kept clear of where the ball will be at that
// stage's time, and the vehicle passes (measured: 0.151 m, completed). Bounds: a third of
// those margins.
TEST(ObstacleStudyFlights, AMovingBallHandedOverIsPassedWhereItWillBe) {
  if (test::kSanitizedBuild) GTEST_SKIP() << "two 15 s flights; the rows are in Controller*";
  const Crossing with =
      flyCrossingWith(11, [](sim::FlightSettings& s) { s.local_cloud.moving_obstacles = true; });
  EXPECT_GT(with.ball_speed, 1.9);
  EXPECT_EQ(with.metrics.collisions, 0);
  EXPECT_GT(with.metrics.min_obstacle_distance_m, 0.05);
  EXPECT_TRUE(with.metrics.completed);
  const Crossing swept =
      flyCrossingWith(11, [](sim::FlightSettings& s) { s.local_cloud.moving_obstacles = false; });
  EXPECT_GE(swept.metrics.collisions, 1);
  EXPECT_LT(swept.metrics.min_obstacle_distance_m, -0.15);
}

// Run 0: a 0.42 m ball almost standing (0.12 m/s) on the reference. The tube's slice bounds a
// stage across the reference only; without the polyhedron's forward faces the plan, ahead of
// its reference point on the detour, ran into the ball (measured: -0.29 m, the vehicle 0.29 m
// into it); with them it passes 0.15 m clear. Both bounds are a third of those margins.
TEST(ObstacleStudyFlights, ForwardFacesKeepTheDetourOutOfTheBall) {
  if (test::kSanitizedBuild) GTEST_SKIP() << "two 15 s flights; the step's code is in Controller*";
  const Crossing with = flyCrossing(0, [](sim::FlightSettings&) {});
  EXPECT_EQ(with.metrics.collisions, 0);
  EXPECT_GT(with.metrics.min_obstacle_distance_m, 0.05);
  const Crossing without =
      flyCrossing(0, [](sim::FlightSettings& s) { s.cmpcc.local_lead_faces = false; });
  EXPECT_GE(without.metrics.collisions, 1);
  EXPECT_LT(without.metrics.min_obstacle_distance_m, -0.1);
}

// Run 30: a 0.25 m ball crossing at 1.16 m/s. Once the ball comes within the clearance's
// allowance for its motion, the vehicle holding position from speed braked blind into it
// (measured: -0.11 m); cutting again with the vehicle's own radius it steers round, by 16 mm
// (measured: 0.0156 m; the flight is the same bits on every run, so the bound is its sign).
// On the study the fallback is worth 1 run in 40 (docs/decisions.md, "Obstacle studies").
TEST(ObstacleStudyFlights, InsideTheAllowanceTheVehicleSteersInsteadOfHolding) {
  if (test::kSanitizedBuild) GTEST_SKIP() << "two 15 s flights; the cutter's code is in Local*";
  const Crossing with = flyCrossing(30, [](sim::FlightSettings&) {});
  EXPECT_EQ(with.metrics.collisions, 0);
  EXPECT_GT(with.metrics.min_obstacle_distance_m, 0.0);
  const Crossing without =
      flyCrossing(30, [](sim::FlightSettings& s) { s.local_cloud.steer_within_allowance = false; });
  EXPECT_GE(without.metrics.collisions, 1);
  EXPECT_LT(without.metrics.min_obstacle_distance_m, -0.05);
}

// Run 0 with neither of the two above. Sliced at the stages' reference points, the tube binds a
// plan that lags them (slowing for the detour) to polyhedra further along the detour than it can
// reach within the stages' time, and it bought tube slack towards the ball instead (measured:
// -0.37 m). Sliced where the previous plan is (local_slice_at_plan) it passes 0.15 m clear.
// Both bounds are a third of those margins.
TEST(ObstacleStudyFlights, SlicedWhereThePlanIsItsDetourIsReachable) {
  if (test::kSanitizedBuild) GTEST_SKIP() << "two 15 s flights; the step's code is in Controller*";
  const auto sliced = [](bool at_plan) {
    return [at_plan](sim::FlightSettings& s) {
      s.cmpcc.local_lead_faces = false;
      s.local_cloud.steer_within_allowance = false;
      s.cmpcc.local_slice_at_plan = at_plan;
    };
  };
  const Crossing with = flyCrossing(0, sliced(true));
  EXPECT_EQ(with.metrics.collisions, 0);
  EXPECT_GT(with.metrics.min_obstacle_distance_m, 0.05);
  const Crossing without = flyCrossing(0, sliced(false));
  EXPECT_GE(without.metrics.collisions, 1);
  EXPECT_LT(without.metrics.min_obstacle_distance_m, -0.1);
}

// forest-unmapped (a pillar on the reference, a ball crossing it at 1 m/s) with both: completed,
// no collision, no corridor exit (measured: 0.153 m from the nearest obstacle, 23.2 s for the
// 13.1 s reference: it waits in front of the pillar). With the defaults it passes without a
// collision but leaves the global corridor once beside the pillar
// (LocalCorridorFlights.ForestUnmappedIsFlownWithoutACollision).
TEST(ObstacleStudyFlights, WithBothForestUnmappedIsCompleted) {
  if (test::kSanitizedBuild) GTEST_SKIP() << "a 23 s flight; the step's code is in Controller*";
  const scenario::Scenario built = scenario::builtinScenario("forest-unmapped");
  StudySpec spec = crossingStudy(built);
  addSetting(spec.controller, parseSettingAssignment("corridor_source=2"));
  sim::FlightSettings settings = studyFlightSettings(built, spec);
  settings.controller = sim::ControllerKind::cmpcc;
  settings.cmpcc.local_lead_faces = true;
  settings.local_cloud.steer_within_allowance = true;
  const sim::FlightMetrics metrics =
      sim::computeMetrics(sim::runFlight(built.reference, built.corridor, settings));
  EXPECT_TRUE(metrics.completed);
  EXPECT_EQ(metrics.collisions, 0);
  EXPECT_EQ(metrics.corridor_exits, 0);
  EXPECT_GT(metrics.min_obstacle_distance_m, 0.05);
}

}  // namespace
}  // namespace cmpcc::run
