// The collision metric of a flight log: contact episodes, the least obstacle distance, the time
// in contact; and the per-tick distance (and a scan's ray casts) allocate nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "cmpcc/sim/flight_metrics.hpp"
#include "cmpcc/sim/obstacle_field.hpp"
#include "support/allocation_counter.hpp"

namespace {

using cmpcc::sim::computeMetrics;
using cmpcc::sim::FlightLog;
using cmpcc::sim::FlightTick;

FlightLog logOf(const std::vector<double>& distances) {
  FlightLog log;
  log.has_obstacles = true;
  for (std::size_t i = 0; i < distances.size(); ++i) {
    FlightTick tick;
    tick.time = 0.01 * static_cast<double>(i);
    tick.clearance = 0.5;
    tick.obstacle_distance = distances[i];
    log.ticks.push_back(tick);
  }
  return log;
}

TEST(CollisionMetric, CountsContactEpisodes) {
  // Two episodes (3 and 1 ticks); touching (0) is not contact.
  const auto metrics = computeMetrics(logOf({0.4, -0.1, -0.3, -0.2, 0.0, 0.2, -0.05, 0.1}));
  EXPECT_TRUE(metrics.has_obstacles);
  EXPECT_EQ(metrics.collisions, 2);
  EXPECT_DOUBLE_EQ(metrics.min_obstacle_distance_m, -0.3);
  // Ticks 1-3 and 6 are in contact: the intervals ending at them, 4 x 10 ms.
  EXPECT_NEAR(metrics.time_in_contact_s, 0.04, 1e-12);
  EXPECT_EQ(metrics.corridor_exits, 0) << "a collision is not a corridor exit";
}

TEST(CollisionMetric, ContactFromTheFirstTickIsOneEpisode) {
  const auto metrics = computeMetrics(logOf({-0.1, -0.1, 0.3}));
  EXPECT_EQ(metrics.collisions, 1);
  EXPECT_NEAR(metrics.time_in_contact_s, 0.01, 1e-12);
}

TEST(CollisionMetric, NoObstaclesNoCollisions) {
  FlightLog log =
      logOf({std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()});
  log.has_obstacles = false;
  const auto metrics = computeMetrics(log);
  EXPECT_FALSE(metrics.has_obstacles);
  EXPECT_EQ(metrics.collisions, 0);
  EXPECT_EQ(metrics.min_obstacle_distance_m, std::numeric_limits<double>::infinity());
}

// runFlight measures the distance at every command tick: no heap allocation there, nor in the
// ray casts of a scan, nor in refilling a snapshot whose vectors are already large enough.
TEST(CollisionMetric, DistanceAndRayCastsDoNotAllocate) {
  cmpcc::planning::World world;
  world.boxes.resize(5);
  world.cylinders.resize(5);
  cmpcc::planning::UnmappedObstacle ball;
  ball.shape = cmpcc::planning::UnmappedObstacle::Shape::sphere;
  ball.motion.kind = cmpcc::planning::ObstacleMotion::Kind::waypoints;
  ball.motion.times = {0.0, 1.0};
  ball.motion.offsets = {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()};
  world.unmapped = {ball, ball};
  const cmpcc::sim::ObstacleField field(world);
  cmpcc::sim::ObstacleField::Snapshot solids;
  field.snapshot(0.0, solids);
  double sum = 0.0;
  const long before = gAllocations.load();
  for (int i = 0; i < 1000; ++i) {
    const double t = 1e-3 * i;
    const Eigen::Vector3d point(std::cos(t), std::sin(t), 1.0 + t);
    sum += field.distance(point, t);
    field.snapshot(t, solids);
    sum += std::min(1e3, cmpcc::sim::castRay(solids, point, Eigen::Vector3d::UnitX(), 40.0));
  }
  EXPECT_EQ(gAllocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
