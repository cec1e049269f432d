// Obstacles not in the global map: the planner does not see them, the collision metric does.
// On planner-made tracks of seeded random worlds, a pillar standing on the reference and a ball
// crossing it at 1 m/s are hit by both controllers flying the global corridor, and the flight
// fails on the collision (a corridor exit is counted separately).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "cmpcc/mpc/controller_settings.hpp"
#include "cmpcc/planning/random_world.hpp"
#include "cmpcc/run/failure_cause.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/scenario/scenario_file.hpp"
#include "cmpcc/scenario/scenario_flight.hpp"
#include "cmpcc/sim/flight_metrics.hpp"
#include "cmpcc/sim/flight_run.hpp"

namespace cmpcc::scenario {
namespace {

Scenario randomScenario(std::uint64_t seed, planning::WorldKind kind) {
  const planning::PlannerSettings settings;
  std::optional<planning::PlannedTrack> track;
  const planning::RandomWorld random =
      planning::randomWorld(seed, kind, settings.vehicle_radius, &track);
  Scenario scenario = plannedTrackScenario("random", "", std::move(*track));
  scenario.world = random.world;
  scenario.path = random.path;
  scenario.planner = settings;
  return scenario;
}

// The least distance (m) of the vehicle's ball to one obstacle over a flight.
double closestApproach(const sim::FlightLog& log, const planning::World& world,
                       const planning::UnmappedObstacle& obstacle, double radius) {
  planning::World alone;
  alone.bounds_min = world.bounds_min;
  alone.unmapped = {obstacle};
  const sim::ObstacleField field(alone, false);
  double closest = std::numeric_limits<double>::infinity();
  for (const sim::FlightTick& tick : log.ticks) {
    closest = std::min(closest, field.distance(tick.position, tick.time) - radius);
  }
  return closest;
}

void expectBothHitBoth(const Scenario& scenario, const std::string& name) {
  for (const sim::ControllerKind kind :
       {sim::ControllerKind::cmpcc, sim::ControllerKind::tracking}) {
    const sim::FlightSettings settings = flightSettings(scenario, kind);
    ASSERT_TRUE(settings.obstacles);
    const sim::FlightLog log = sim::runFlight(scenario.reference, scenario.corridor, settings);
    const sim::FlightMetrics metrics = sim::computeMetrics(log);
    const std::string what = name + " " + sim::toString(kind);
    EXPECT_TRUE(metrics.has_obstacles);
    EXPECT_TRUE(metrics.reached_end) << what;
    EXPECT_FALSE(metrics.completed) << what << ": a collision fails the flight";
    EXPECT_GE(metrics.collisions, 2) << what;
    // Both obstacles reach into the vehicle's ball: the pillar's axis is on the reference, so
    // the tracking error (cm) leaves it at most 0.3 + 0.2 m - error deep.
    EXPECT_LT(metrics.min_obstacle_distance_m, -0.2) << what;
    for (const planning::UnmappedObstacle& obstacle : scenario.world->unmapped) {
      EXPECT_LT(closestApproach(log, *scenario.world, obstacle, settings.vehicle_radius), -0.1)
          << what;
    }
    if (metrics.corridor_exits == 0) {
      EXPECT_EQ(run::classifyFailure(log, metrics, settings, scenario.reference, scenario.corridor),
                run::FailureCause::collision)
          << what;
    }
  }
}

TEST(UnmappedObstacles, BothControllersHitThemOnSeededForestTracks) {
  for (const std::uint64_t seed : {2u, 3u}) {
    Scenario scenario = randomScenario(seed, planning::WorldKind::forest);
    // The same flight without them: no collision, the metric is measured and positive.
    const sim::FlightSettings clean = flightSettings(scenario);
    const sim::FlightMetrics before =
        sim::computeMetrics(sim::runFlight(scenario.reference, scenario.corridor, clean));
    EXPECT_EQ(before.collisions, 0) << seed;
    EXPECT_GT(before.min_obstacle_distance_m, 0.0) << seed;
    EXPECT_TRUE(before.completed) << seed;
    addUnmappedObstacles(scenario);
    expectBothHitBoth(scenario, "forest seed " + std::to_string(seed));
  }
}

TEST(UnmappedObstacles, BuiltinScenarioCollidesWithTheGlobalCorridor) {
  const Scenario scenario = builtinScenario("forest-unmapped");
  const Scenario forest = builtinScenario("forest");
  ASSERT_TRUE(scenario.world);
  ASSERT_EQ(scenario.world->unmapped.size(), 2u);
  // The planner did not see them: the same corridor and reference as "forest".
  ASSERT_EQ(scenario.corridor.size(), forest.corridor.size());
  for (std::size_t i = 0; i < forest.corridor.size(); ++i) {
    EXPECT_EQ(scenario.corridor.polyhedron(i).normals(), forest.corridor.polyhedron(i).normals());
  }
  EXPECT_EQ(scenario.reference.position(scenario.reference.startTime() + 1.0),
            forest.reference.position(forest.reference.startTime() + 1.0));
  // The ball is on the reference at 70 % of its duration (flight time 0.7 T).
  const planning::UnmappedObstacle& ball = scenario.world->unmapped[1];
  const double crossing = 0.7 * scenario.reference.duration();
  const Eigen::Vector3d at = ball.sphere.center + sim::obstacleOffset(ball.motion, crossing);
  EXPECT_LT((at - scenario.reference.position(scenario.reference.startTime() + crossing)).norm(),
            1e-9);
  EXPECT_NEAR(ball.motion.velocity.norm(), 1.0, 1e-12);
  expectBothHitBoth(scenario, "forest-unmapped");
}

// `cmpcc scenario random --kind crossing`: the file plans the forest's track (the ball is not
// in the map), the ball is on the reference at its drawn time, and both controllers hit it.
TEST(UnmappedObstacles, RandomCrossingScenariosAreHitAtTheDrawnTime) {
  for (const std::uint64_t seed : {1u, 4u}) {
    const std::string text = randomCrossingScenarioYaml(seed);
    EXPECT_EQ(text, randomCrossingScenarioYaml(seed)) << "same seed, same bytes";
    const Scenario scenario =
        planScenarioFile(parseScenarioFile(text, "crossing.yaml", ""), "crossing.yaml");
    ASSERT_TRUE(scenario.world);
    ASSERT_EQ(scenario.world->unmapped.size(), 1u);
    const planning::UnmappedObstacle& ball = scenario.world->unmapped[0];
    const double speed = ball.motion.velocity.norm();
    EXPECT_GE(speed, kCrossingSpeeds[0]);
    EXPECT_LE(speed, kCrossingSpeeds[1]);
    // The crossing time: where the ball's path is nearest the reference's point, it is on it.
    const Trajectory& reference = scenario.reference;
    double best = std::numeric_limits<double>::infinity();
    double fraction = 0.0;
    for (double f = 0.0; f <= 1.0; f += 1e-4) {
      const double t = f * reference.duration();
      const double gap = (ball.sphere.center + sim::obstacleOffset(ball.motion, t) -
                          reference.position(reference.startTime() + t))
                             .norm();
      if (gap < best) {
        best = gap;
        fraction = f;
      }
    }
    // Within the 1e-4 grid: the vehicle's 4 m/s and the ball's 2 m/s at most over 1e-4 T.
    EXPECT_LT(best, 6.0 * 1e-4 * reference.duration()) << seed;
    EXPECT_GE(fraction, kCrossingFractions[0] - 1e-3);
    EXPECT_LE(fraction, kCrossingFractions[1] + 1e-3);
    for (const sim::ControllerKind kind :
         {sim::ControllerKind::cmpcc, sim::ControllerKind::tracking}) {
      const sim::FlightMetrics metrics = sim::computeMetrics(
          sim::runFlight(scenario.reference, scenario.corridor, flightSettings(scenario, kind)));
      EXPECT_GE(metrics.collisions, 1) << seed << " " << sim::toString(kind);
      EXPECT_FALSE(metrics.completed);
    }
  }
}

// The range sensor flown on the vehicle: scans at its rate, each delivered a latency after its
// instant, every return on a true surface at that instant (the ball where it then was), and
// the flight itself unchanged by it.
TEST(UnmappedObstacles, RangeSensorInAFlightSeesThemWhereTheyAre) {
  const Scenario scenario = builtinScenario("forest-unmapped");
  sim::FlightSettings settings = flightSettings(scenario, sim::ControllerKind::tracking);
  const sim::FlightLog plain = sim::runFlight(scenario.reference, scenario.corridor, settings);
  settings.range_sensor_enabled = true;
  settings.range_sensor.rate = 10.0;
  settings.range_sensor.range_noise_std = 0.0;
  settings.range_sensor.horizontal_resolution = 4.0;
  std::vector<sim::RangeScan> scans;
  settings.range_scans = [&scans](const sim::RangeScan& scan) { scans.push_back(scan); };
  const sim::FlightLog log = sim::runFlight(scenario.reference, scenario.corridor, settings);
  ASSERT_EQ(log.ticks.size(), plain.ticks.size());
  for (std::size_t i = 0; i < log.ticks.size(); ++i) {
    ASSERT_EQ(log.ticks[i].position, plain.ticks[i].position) << "the sensor changed the flight";
  }
  ASSERT_EQ(log.range_scans, static_cast<long>(scans.size()));
  // Scans k / 10 delivered by the last step before the end (flight_time): about
  // (flight_time - latency) x rate of them, in order.
  EXPECT_NEAR(static_cast<double>(scans.size()),
              (log.flight_time - settings.range_sensor.latency) * settings.range_sensor.rate, 1.5);
  planning::World ball_only;
  ball_only.unmapped = {scenario.world->unmapped[1]};
  const sim::ObstacleField ball(ball_only, false);
  long on_ball = 0;
  long points = 0;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const sim::RangeScan& scan = scans[k];
    ASSERT_EQ(scan.index, static_cast<long>(k));
    ASSERT_DOUBLE_EQ(scan.time, static_cast<double>(k) / settings.range_sensor.rate);
    ASSERT_LE(scan.available_at, log.flight_time + 1e-9);
    for (const Eigen::Vector3d& point : scan.points) {
      ASSERT_NEAR(settings.obstacles->distance(point, scan.time), 0.0, 1e-9);
      if (std::abs(ball.distance(point, scan.time)) < 1e-9) ++on_ball;
    }
    points += static_cast<long>(scan.points.size());
  }
  EXPECT_EQ(log.range_points, points);
  EXPECT_GT(on_ball, 20) << "the crossing ball is seen";
}

TEST(UnmappedObstacles, NeedAWorld) {
  Scenario scenario = builtinScenario("figure-eight-calm");
  EXPECT_THROW(addUnmappedObstacles(scenario), std::invalid_argument);
}

// A controller whose tubes come from the local corridor gets the range sensor's clouds in the
// flight (the sensor is on for it): steps after the first delivered scan have a corridor. Without
// a cloud every local step has none (FailureReason::no_local_corridor) and the vehicle holds.
TEST(UnmappedObstacles, ALocalCorridorControllerIsFedTheRangeSensorsClouds) {
  const Scenario scenario = builtinScenario("forest-unmapped");
  sim::FlightSettings settings = flightSettings(scenario, sim::ControllerKind::cmpcc);
  settings.cmpcc.corridor_source = static_cast<int>(CorridorSource::local);
  ASSERT_FALSE(settings.range_sensor_enabled);
  settings.duration = 2.0;
  const sim::FlightLog log = sim::runFlight(scenario.reference, scenario.corridor, settings);
  // 10 Hz, delivered 50 ms after each instant: scans at 0.05, 0.15, ... within 2 s.
  EXPECT_GE(log.range_scans, 19);
  const ControllerStatistics& statistics = log.statistics;
  ASSERT_GT(statistics.steps, 30);
  // The first step (t = 0) precedes the first scan; later steps are cut from a cloud.
  EXPECT_LT(statistics.local_corridor_failures, statistics.steps / 2);
  for (const sim::FlightTick& tick : log.ticks) {
    ASSERT_TRUE(tick.command_position.allFinite() && tick.command_velocity.allFinite() &&
                tick.command_acceleration.allFinite())
        << tick.time;
  }
}

}  // namespace
}  // namespace cmpcc::scenario
