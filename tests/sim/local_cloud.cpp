// The cloud a local-corridor flight hands its controller (sim::LocalCloud) and the cutter's
// clearance rule. In intersected mode the returns on the known map (mapped solids, floor) are
// left out: exactly the points within the band of ObstacleField's exact distance to the mapped
// solids and floor, found by brute force, on seeded worlds of every kind.

#include "cmpcc/sim/local_cloud.hpp"

#include <gtest/gtest.h>

#include <cstdint>

#include "cmpcc/planning/random_world.hpp"
#include "cmpcc/sim/obstacle_field.hpp"
#include "cmpcc/sim/random.hpp"

namespace cmpcc::sim {
namespace {

planning::World mappedOnly(planning::World world) {
  world.unmapped.clear();
  world.points.clear();
  return world;
}

TEST(LocalCloud, LeavesOutExactlyTheReturnsWithinTheBandOfTheKnownMap) {
  for (const planning::WorldKind kind : {planning::WorldKind::forest, planning::WorldKind::room,
                                         planning::WorldKind::window, planning::WorldKind::lap}) {
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      const planning::World world = planning::randomWorld(seed, kind).world;
      const ObstacleField known(mappedOnly(world), true);
      LocalCloudSettings settings;
      const LocalCloud cloud(settings, &world, true);
      // Points anywhere in the bounds (a little beyond: the grid's edges) and points near the
      // surfaces, where the band decides: a solid's surface point moved by up to 2 bands.
      GaussianSampler sampler(seed * 31 + static_cast<std::uint64_t>(kind));
      const Eigen::Vector3d low = world.bounds_min - Eigen::Vector3d::Constant(1.0);
      const Eigen::Vector3d size =
          world.bounds_max - world.bounds_min + Eigen::Vector3d::Constant(2.0);
      long near = 0;
      long dropped = 0;
      for (int i = 0; i < 20000; ++i) {
        Eigen::Vector3d point(low.x() + size.x() * sampler.uniform(),
                              low.y() + size.y() * sampler.uniform(),
                              low.z() + size.z() * sampler.uniform());
        if (i % 2 == 1 && !world.cylinders.empty()) {
          // Onto a pillar's side, then off it radially by [-2, 2] bands.
          const planning::Cylinder& c =
              world.cylinders[static_cast<std::size_t>(i / 2) % world.cylinders.size()];
          const double angle = 6.283185307179586 * sampler.uniform();
          const double r = c.radius + settings.known_map_band * (4.0 * sampler.uniform() - 2.0);
          point.x() = c.center.x() + r * std::cos(angle);
          point.y() = c.center.y() + r * std::sin(angle);
        }
        const double distance = known.distance(point, 0.0);
        if (std::abs(distance - settings.known_map_band) < settings.known_map_band) ++near;
        const bool expected = distance <= settings.known_map_band;
        ASSERT_EQ(cloud.onKnownMap(point), expected)
            << planning::toString(kind) << " seed " << seed << " point " << point.transpose()
            << " distance " << distance;
        dropped += expected ? 1 : 0;
      }
      // The band's edge was probed, and both answers occur.
      EXPECT_GT(near, 100) << planning::toString(kind) << " seed " << seed;
      EXPECT_GT(dropped, 0);
      EXPECT_LT(dropped, 20000);
    }
  }
}

TEST(LocalCloud, KeepsEverythingOutsideIntersectedModeOrWithoutAMapOrBand) {
  planning::World world = planning::randomWorld(1, planning::WorldKind::forest).world;
  RangeScan scan;
  scan.points = {Eigen::Vector3d(5.0, 0.0, 0.0), Eigen::Vector3d(5.0, 0.0, 1.0)};
  for (const planning::Cylinder& c : world.cylinders) {
    scan.points.emplace_back(c.center.x() + c.radius, c.center.y(), 1.0);
  }
  LocalCloudSettings settings;
  LocalCloud local_mode(settings, &world, false);
  local_mode.take(scan);
  EXPECT_EQ(local_mode.points(), scan.points);
  EXPECT_EQ(local_mode.dropped(), 0);
  LocalCloud no_map(settings, nullptr, true);
  no_map.take(scan);
  EXPECT_EQ(no_map.points(), scan.points);
  settings.known_map_band = 0.0;
  LocalCloud no_band(settings, &world, true);
  no_band.take(scan);
  EXPECT_EQ(no_band.points(), scan.points);
  // With the band: the floor point and every pillar's surface point go; the point 1 m up in the
  // free air at x = 5 stays unless a pillar stands there.
  settings.known_map_band = 0.1;
  LocalCloud intersected(settings, &world, true);
  intersected.take(scan);
  EXPECT_EQ(intersected.dropped() + static_cast<long>(intersected.points().size()),
            static_cast<long>(scan.points.size()));
  const ObstacleField known(mappedOnly(world), true);
  for (const Eigen::Vector3d& kept : intersected.points()) {
    EXPECT_GT(known.distance(kept, 0.0), 0.1);
  }
  EXPECT_GE(intersected.dropped(), static_cast<long>(world.cylinders.size()) + 1);
  // A world without solids: only the floor is known.
  planning::World empty;
  LocalCloud floor_only(settings, &empty, true);
  EXPECT_TRUE(floor_only.onKnownMap(Eigen::Vector3d(0.0, 0.0, empty.bounds_min.z() + 0.1)));
  EXPECT_FALSE(floor_only.onKnownMap(Eigen::Vector3d(0.0, 0.0, empty.bounds_min.z() + 0.1001)));
  // An empty scan empties a cloud of one scan.
  settings.accumulated_scans = 1;
  LocalCloud latest(settings, &world, true);
  latest.take(scan);
  latest.take(RangeScan{});
  EXPECT_TRUE(latest.points().empty());
}

// Points on the half of a ball facing -x (what a sensor at -x sees), centre `center`.
std::vector<Eigen::Vector3d> ballFace(const Eigen::Vector3d& center, double radius) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 12; ++i) {
    for (int j = 0; j < 12; ++j) {
      const double azimuth = 3.141592653589793 * (0.5 + i / 11.0);
      const double elevation = 3.141592653589793 * (j / 11.0 - 0.5);
      points.push_back(center + radius * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                                         std::cos(elevation) * std::sin(azimuth),
                                                         std::sin(elevation)));
    }
  }
  return points;
}

// A ball moving at 1 m/s across is swept over prediction_time along its velocity; a static
// ball and a wall (longer than 2 m: its visible part moves with the viewpoint) are not; the
// cloud holds the last accumulated_scans scans.
TEST(LocalCloud, SweepsAClusterThatMovesAndAccumulatesScans) {
  planning::World world;  // no solids: only the floor at 0 is known
  LocalCloudSettings settings;
  ASSERT_FALSE(settings.moving_obstacles);
  settings.accumulated_scans = 10;
  LocalCloud cloud(settings, &world, true);
  const Eigen::Vector3d velocity(0.0, 1.0, 0.0);
  const Eigen::Vector3d still(6.0, -3.0, 1.5);
  const auto scanAt = [&](double time) {
    RangeScan scan;
    scan.time = time;
    scan.points = ballFace(Eigen::Vector3d(5.0, 0.0, 1.5) + velocity * time, 0.4);
    for (const Eigen::Vector3d& p : ballFace(still, 0.3)) scan.points.push_back(p);
    for (int k = 0; k <= 40; ++k) scan.points.emplace_back(9.0, -4.0 + 0.1 * k, 2.0);
    return scan;
  };
  cloud.take(scanAt(0.0));
  EXPECT_EQ(cloud.clusters(), 3);
  EXPECT_EQ(cloud.movingClusters(), 0) << "no velocity before a second scan";
  const std::size_t one_scan = scanAt(0.0).points.size();
  EXPECT_EQ(cloud.points().size(), one_scan);
  cloud.take(scanAt(0.1));
  ASSERT_EQ(cloud.clusters(), 3);
  EXPECT_EQ(cloud.movingClusters(), 1);
  bool found = false;
  for (const Eigen::Vector3d& v : cloud.clusterVelocities()) {
    // The same face shifted: the centroid moves exactly with the ball.
    if (v.norm() > 0.5) {
      EXPECT_LT((v - velocity).norm(), 1e-9) << v.transpose();
      found = true;
    } else {
      EXPECT_LT(v.norm(), 1e-9);
    }
  }
  EXPECT_TRUE(found);
  // Two scans' returns, and the moving ball's 144 points in 20 copies (2 m at 0.1 m).
  EXPECT_EQ(cloud.points().size(), 2 * one_scan + 144 * 20);
  // The sweep reaches the ball's leading side 2 s ahead of where the scan saw it.
  double reach = -1e9;
  for (const Eigen::Vector3d& p : cloud.points()) reach = std::max(reach, p.y());
  double face = -1e9;
  for (const Eigen::Vector3d& p : ballFace(Eigen::Vector3d(5.0, 0.1, 1.5), 0.4)) {
    face = std::max(face, p.y());
  }
  EXPECT_NEAR(reach, face + 2.0, 1e-9);
  settings.prediction_time = 0.0;
  settings.accumulated_scans = 1;
  LocalCloud plain(settings, &world, true);
  plain.take(scanAt(0.0));
  plain.take(scanAt(0.1));
  EXPECT_EQ(plain.points().size(), one_scan);
}

Eigen::Vector3d centroid(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) sum += p;
  return sum / static_cast<double>(points.size());
}

// With moving_obstacles, a ball moving at 1 m/s is handed over as a moving obstacle once
// tracked for kMinTrackAge (0.25 s): its visible side's centroid, the velocity (the same face
// shifted: exactly the ball's) and the ball around the centroid holding the returns. Its returns
// are in the latest scan's cloud only (never accumulated, never swept). A static ball and a wall
// are accumulated once tracked as static (the wall, longer than 2 m, at once).
// Unseen, the ball is kept, moving on, for prediction_time; seen again where it would be, it is
// the same moving obstacle at once.
TEST(LocalCloud, HandsAMovingBallOverAndKeepsItWhileUnseen) {
  planning::World world;  // no solids: only the floor at 0 is known
  LocalCloudSettings settings;
  settings.moving_obstacles = true;
  settings.accumulated_scans = 10;
  LocalCloud cloud(settings, &world, true);
  const Eigen::Vector3d velocity(0.0, 1.0, 0.0);
  const Eigen::Vector3d start(5.0, 0.0, 1.5);
  const Eigen::Vector3d still(6.0, -3.0, 1.5);
  const auto ballAt = [&](double time) { return ballFace(start + velocity * time, 0.4); };
  std::vector<Eigen::Vector3d> wall;
  for (int k = 0; k <= 40; ++k) wall.emplace_back(9.0, -4.0 + 0.1 * k, 2.0);
  const auto scanAt = [&](double time, bool with_ball) {
    RangeScan scan;
    scan.time = time;
    if (with_ball) scan.points = ballAt(time);
    for (const Eigen::Vector3d& p : ballFace(still, 0.3)) scan.points.push_back(p);
    scan.points.insert(scan.points.end(), wall.begin(), wall.end());
    return scan;
  };
  const std::size_t ball = ballAt(0.0).size();
  const std::size_t still_ball = ballFace(still, 0.3).size();
  for (int k = 0; k <= 2; ++k) {
    cloud.take(scanAt(0.1 * k, true));
    EXPECT_TRUE(cloud.movingObstacles().empty()) << "tracked for less than 0.25 s";
    // The wall (longer than 2 m) is static at once and accumulates; both balls are the latest
    // scan's only.
    EXPECT_EQ(cloud.points().size(), wall.size() * (k + 1) + ball + still_ball) << k;
  }
  cloud.take(scanAt(0.3, true));
  ASSERT_EQ(cloud.movingObstacles().size(), 1u);
  const local::MovingObstacle& seen = cloud.movingObstacles()[0];
  EXPECT_LT((seen.velocity - velocity).norm(), 1e-9) << seen.velocity.transpose();
  const std::vector<Eigen::Vector3d> face = ballAt(0.3);
  const Eigen::Vector3d middle = centroid(face);
  EXPECT_LT((seen.center - middle).norm(), 1e-12);
  double reach = 0.0;
  for (const Eigen::Vector3d& p : face) reach = std::max(reach, (p - middle).norm());
  EXPECT_NEAR(seen.radius, reach, 1e-12);
  EXPECT_EQ(seen.stamp, 0.3);
  // The moving ball's latest returns only, not swept; the still ball is static now and joins
  // the wall's scans.
  EXPECT_EQ(cloud.points().size(), wall.size() * 4 + still_ball + ball);
  // Unseen (below the sensor's lowest ray): kept as it was, moving on, until prediction_time
  // after it was last seen.
  cloud.take(scanAt(0.4, false));
  cloud.take(scanAt(0.5, false));
  ASSERT_EQ(cloud.movingObstacles().size(), 1u);
  EXPECT_EQ(cloud.movingObstacles()[0].stamp, 0.3);
  EXPECT_LT((cloud.movingObstacles()[0].centerAt(0.5) - centroid(ballAt(0.5))).norm(), 1e-9);
  // Seen again where it would be: the same obstacle, handed over at once.
  cloud.take(scanAt(0.6, true));
  ASSERT_EQ(cloud.movingObstacles().size(), 1u);
  EXPECT_EQ(cloud.movingObstacles()[0].stamp, 0.6);
  EXPECT_LT((cloud.movingObstacles()[0].velocity - velocity).norm(), 1e-9);
  int on_the_ball = 0;
  for (const Eigen::Vector3d& p : cloud.points()) on_the_ball += p.x() < 5.5 ? 1 : 0;
  EXPECT_EQ(on_the_ball, static_cast<int>(ball)) << "the latest scan's returns of the ball";
  // Unseen for longer than prediction_time (2 s) after it was last seen (0.6 s): dropped.
  cloud.take(scanAt(2.5, false));
  EXPECT_EQ(cloud.movingObstacles().size(), 1u);
  cloud.take(scanAt(2.7, false));
  EXPECT_TRUE(cloud.movingObstacles().empty());
}

TEST(LocalCloud, ClearanceCoversTheMotionUntilTheNextScanIsDelivered) {
  RangeSensorSettings sensor;
  // 1 m/s for one period (0.1 s at 10 Hz) plus the 50 ms latency.
  EXPECT_NEAR(scanAgeReach(sensor, 1.0), 0.15, 1e-15);
  sensor.rate = 20.0;
  sensor.latency = 0.0;
  EXPECT_NEAR(scanAgeReach(sensor, 2.0), 0.1, 1e-15);
  EXPECT_EQ(scanAgeReach(sensor, 0.0), 0.0);
  sensor = RangeSensorSettings{};
  ControllerSettings controller;
  LocalCloudSettings cloud;
  // Global mode: nothing changes (its controller is today's, bit for bit).
  EXPECT_EQ(
      localFlightControllerSettings(controller, cloud, sensor, 0.2).local_corridor.robot_radius,
      controller.local_corridor.robot_radius);
  controller.corridor_source = static_cast<int>(CorridorSource::intersected);
  EXPECT_NEAR(
      localFlightControllerSettings(controller, cloud, sensor, 0.2).local_corridor.robot_radius,
      0.35, 1e-15);
  cloud.match_robot_radius = false;
  EXPECT_EQ(
      localFlightControllerSettings(controller, cloud, sensor, 0.2).local_corridor.robot_radius,
      controller.local_corridor.robot_radius);
}

TEST(LocalCloud, BadSettingsNameTheField) {
  LocalCloudSettings settings;
  settings.known_map_band = -0.1;
  try {
    settings.validate();
    FAIL() << "accepted a negative band";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("known_map_band"), std::string::npos) << error.what();
  }
  settings = LocalCloudSettings{};
  settings.obstacle_speed = std::nan("");
  EXPECT_THROW(settings.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace cmpcc::sim
