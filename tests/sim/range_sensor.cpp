// Range sensor: returns on the true surfaces (within the noise), occlusion, counts, range,
// determinism, rate and latency, on seeded random worlds.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "cmpcc/sim/range_sensor.hpp"

namespace {

using cmpcc::planning::Cylinder;
using cmpcc::planning::ObstacleMotion;
using cmpcc::planning::OrientedBox;
using cmpcc::planning::Sphere;
using cmpcc::planning::UnmappedObstacle;
using cmpcc::planning::World;
using cmpcc::sim::ObstacleField;
using cmpcc::sim::RangeScan;
using cmpcc::sim::RangeSensor;
using cmpcc::sim::RangeSensorSettings;

// Pillars, boxes and balls (some moving) around the origin, none within 1 m of the sensor at
// (0, 0, 1).
World randomWorld(unsigned seed) {
  std::mt19937 engine(seed);
  const auto uniform = [&engine](double low, double high) {
    return std::uniform_real_distribution<double>(low, high)(engine);
  };
  const auto away = [&]() {
    Eigen::Vector2d xy;
    do {
      xy = Eigen::Vector2d(uniform(-12.0, 12.0), uniform(-12.0, 12.0));
    } while (xy.norm() < 3.0);
    return xy;
  };
  World world;
  world.bounds_min = Eigen::Vector3d(-15.0, -15.0, 0.0);
  world.bounds_max = Eigen::Vector3d(15.0, 15.0, 4.0);
  for (int i = 0; i < 8; ++i) {
    Cylinder pillar;
    pillar.center = away();
    pillar.radius = uniform(0.2, 0.8);
    pillar.z_max = uniform(1.0, 4.0);
    world.cylinders.push_back(pillar);
    OrientedBox box;
    const Eigen::Vector2d xy = away();
    box.center = Eigen::Vector3d(xy.x(), xy.y(), uniform(0.5, 2.0));
    box.rotation = Eigen::AngleAxisd(uniform(-3.0, 3.0), Eigen::Vector3d::UnitZ()).matrix() *
                   Eigen::AngleAxisd(uniform(-0.5, 0.5), Eigen::Vector3d::UnitX()).matrix();
    box.half_extent = Eigen::Vector3d(uniform(0.2, 1.5), uniform(0.2, 1.5), uniform(0.2, 1.0));
    world.boxes.push_back(box);
    UnmappedObstacle ball;
    ball.shape = UnmappedObstacle::Shape::sphere;
    const Eigen::Vector2d at = away();
    ball.sphere = {Eigen::Vector3d(at.x(), at.y(), uniform(0.5, 2.5)), uniform(0.2, 1.0)};
    ball.motion.kind = ObstacleMotion::Kind::constant_velocity;
    ball.motion.velocity = Eigen::Vector3d(uniform(-0.5, 0.5), uniform(-0.5, 0.5), 0.0);
    world.unmapped.push_back(ball);
  }
  return world;
}

const Eigen::Vector3d kOrigin(0.0, 0.0, 1.0);

RangeSensorSettings exact() {
  RangeSensorSettings settings;
  settings.range_noise_std = 0.0;
  return settings;
}

TEST(RangeSensor, DefaultScanHasTheMid360LikeRayCount) {
  const RangeSensor sensor;
  // 360 / 0.5 = 720 azimuths (0 and 360 deg are one ray), (52 - -7) / 2 = 29.5 -> 30 rings.
  EXPECT_EQ(sensor.rays().cols(), 720 * 30);
  for (Eigen::Index k = 0; k < sensor.rays().cols(); ++k) {
    ASSERT_NEAR(sensor.rays().col(k).norm(), 1.0, 1e-15);
  }
  // A 90 deg field of view keeps both edges.
  RangeSensorSettings camera;
  camera.horizontal_fov = 90.0;
  camera.horizontal_resolution = 1.0;
  camera.vertical_min = -30.0;
  camera.vertical_max = 30.0;
  camera.vertical_resolution = 1.0;
  EXPECT_EQ(RangeSensor(camera).rays().cols(), 91 * 61);
}

TEST(RangeSensor, ExactReturnsLieOnTheTrueSurfacesAtTheScanTime) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const ObstacleField field(randomWorld(seed));
    const RangeSensor sensor(exact());
    const double time = 3.0 * seed;
    const RangeScan scan =
        sensor.scan(field, time, 0, kOrigin,
                    Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * seed, Eigen::Vector3d::UnitZ())));
    ASSERT_GT(scan.points.size(), 1000u);
    for (const Eigen::Vector3d& point : scan.points) {
      // A hit 40 m away is computed to ~1e-14 relative.
      ASSERT_NEAR(field.distance(point, time), 0.0, 1e-9) << seed;
      // Nothing in front of it: the ray up to it is free (first hit only).
      const Eigen::Vector3d ray = point - kOrigin;
      ASSERT_NEAR(field.castRay(kOrigin, ray.normalized(), time), ray.norm(), 1e-9);
      ASSERT_LE(ray.norm(), sensor.settings().max_range);
    }
  }
}

TEST(RangeSensor, OccludedSurfaceGivesNoReturns) {
  // A ball 3 m ahead in front of a wall 8 m ahead: the wall's points behind the ball's shadow
  // cone (half angle asin(r / d)) are missing, and every wall point is outside it.
  World world;
  world.bounds_min.z() = -100.0;
  OrientedBox wall;
  wall.center = Eigen::Vector3d(8.0, 0.0, 1.0);
  wall.half_extent = Eigen::Vector3d(0.1, 10.0, 10.0);
  world.boxes.push_back(wall);
  UnmappedObstacle ball;
  ball.shape = UnmappedObstacle::Shape::sphere;
  ball.sphere = {Eigen::Vector3d(3.0, 0.0, 1.0), 1.0};
  world.unmapped.push_back(ball);
  const ObstacleField field(world);
  RangeSensorSettings settings = exact();
  settings.vertical_min = -30.0;
  settings.vertical_max = 30.0;
  const RangeScan scan =
      RangeSensor(settings).scan(field, 0.0, 0, kOrigin, Eigen::Quaterniond::Identity());
  const double half_angle = std::asin(1.0 / 3.0);
  int on_ball = 0;
  int on_wall = 0;
  for (const Eigen::Vector3d& point : scan.points) {
    const double angle = std::acos((point - kOrigin).normalized().x());
    if (std::abs(cmpcc::sim::signedDistance(ball.sphere, point)) < 1e-9) {
      ++on_ball;
      ASSERT_LE(angle, half_angle + 1e-9);
    } else {
      ++on_wall;
      ASSERT_NEAR(cmpcc::sim::signedDistance(wall, point), 0.0, 1e-9);
      ASSERT_GT(angle, half_angle - 1e-9) << "a wall point behind the ball";
    }
  }
  EXPECT_GT(on_ball, 100);
  EXPECT_GT(on_wall, 1000);
}

TEST(RangeSensor, ClosedRoomReturnsEveryRayAndRangeCutsTheRest) {
  // Six walls 5 m around the sensor: every ray returns.
  World room;
  room.bounds_min.z() = -4.0;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double side : {-1.0, 1.0}) {
      OrientedBox wall;
      wall.center = kOrigin;
      wall.center[axis] += side * 5.0;
      wall.half_extent = Eigen::Vector3d::Constant(6.0);
      wall.half_extent[axis] = 0.1;
      room.boxes.push_back(wall);
    }
  }
  const ObstacleField field(room);
  RangeSensorSettings settings;  // with the default noise: 2 cm does not reach the limits
  RangeSensor sensor(settings);
  const RangeScan scan = sensor.scan(field, 0.0, 0, kOrigin, Eigen::Quaterniond::Identity());
  EXPECT_EQ(static_cast<Eigen::Index>(scan.points.size()), sensor.rays().cols());
  // The nearest wall is 4.9 m away, the farthest corner sqrt(3) 4.9 = 8.5 m.
  settings.max_range = 4.8;
  EXPECT_TRUE(RangeSensor(settings)
                  .scan(field, 0.0, 0, kOrigin, Eigen::Quaterniond::Identity())
                  .points.empty());
  settings.max_range = 6.0;
  const RangeScan cut =
      RangeSensor(settings).scan(field, 0.0, 0, kOrigin, Eigen::Quaterniond::Identity());
  EXPECT_GT(cut.points.size(), 0u);
  EXPECT_LT(cut.points.size(), scan.points.size());
  for (const Eigen::Vector3d& point : cut.points) ASSERT_LE((point - kOrigin).norm(), 6.0);
  // Inside a solid (the blind zone covers the hit at 0): nothing.
  EXPECT_TRUE(
      RangeSensor(settings)
          .scan(field, 0.0, 0, Eigen::Vector3d(5.0, 0.0, 1.0), Eigen::Quaterniond::Identity())
          .points.empty());
}

TEST(RangeSensor, NoiseIsGaussianAlongTheRayAndSeeded) {
  const ObstacleField field(randomWorld(7));
  RangeSensorSettings settings;
  settings.range_noise_std = 0.05;
  const RangeSensor noisy(settings);
  const RangeScan scan = noisy.scan(field, 1.0, 4, kOrigin, Eigen::Quaterniond::Identity());
  double sum = 0.0;
  double squares = 0.0;
  for (const Eigen::Vector3d& point : scan.points) {
    const Eigen::Vector3d direction = (point - kOrigin).normalized();
    const double error = (point - kOrigin).norm() - field.castRay(kOrigin, direction, 1.0);
    // 6 sigma: P ~ 2e-9 a point, 1e-4 for the scan.
    ASSERT_LT(std::abs(error), 6.0 * settings.range_noise_std);
    // The distance to the surface is at most the range error.
    ASSERT_LE(std::abs(field.distance(point, 1.0)), std::abs(error) + 1e-9);
    sum += error;
    squares += error * error;
  }
  const double n = static_cast<double>(scan.points.size());
  ASSERT_GT(n, 3000.0);  // the rays going up miss
  // Five standard errors: of the mean sigma / sqrt(n), of the standard deviation
  // sigma / sqrt(2 n) (< 0.9 and 0.65 mm).
  EXPECT_NEAR(sum / n, 0.0, 5.0 * settings.range_noise_std / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(squares / n), settings.range_noise_std,
              5.0 * settings.range_noise_std / std::sqrt(2.0 * n));

  const RangeScan again =
      RangeSensor(settings).scan(field, 1.0, 4, kOrigin, Eigen::Quaterniond::Identity());
  ASSERT_EQ(again.points.size(), scan.points.size());
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    ASSERT_EQ(again.points[i], scan.points[i]) << "same seed and index, same bits";
  }
  const RangeScan next = noisy.scan(field, 1.0, 5, kOrigin, Eigen::Quaterniond::Identity());
  settings.seed = 2;
  const RangeScan reseeded =
      RangeSensor(settings).scan(field, 1.0, 4, kOrigin, Eigen::Quaterniond::Identity());
  EXPECT_NE(next.points.front(), scan.points.front());
  EXPECT_NE(reseeded.points.front(), scan.points.front());
}

TEST(RangeSensor, ScansAtItsRateAndDeliversAfterTheLatency) {
  const ObstacleField field(randomWorld(3));
  for (const double rate : {10.0, 20.0, 100.0}) {
    RangeSensorSettings settings = exact();
    settings.rate = rate;
    settings.latency = 0.0235;  // not on the 1 ms grid
    settings.horizontal_resolution = 10.0;
    RangeSensor sensor(settings);
    std::vector<RangeScan> delivered;
    for (int step = 0; step <= 2000; ++step) {
      const double time = step * 1e-3;
      sensor.update(field, time, kOrigin, Eigen::Quaterniond::Identity());
      for (RangeScan& scan : sensor.takeDelivered(time)) {
        ASSERT_GE(time, scan.available_at - 1e-12);
        ASSERT_LT(time, scan.available_at + 1e-3) << "delivered at the first step after";
        ASSERT_DOUBLE_EQ(scan.available_at, scan.time + settings.latency);
        delivered.push_back(std::move(scan));
      }
    }
    // Scans k / rate for k / rate + latency <= 2 s.
    const auto expected = static_cast<std::size_t>(std::floor((2.0 - 0.0235) * rate)) + 1;
    ASSERT_EQ(delivered.size(), expected) << rate;
    for (std::size_t k = 0; k < delivered.size(); ++k) {
      EXPECT_EQ(delivered[k].index, static_cast<long>(k));
      EXPECT_DOUBLE_EQ(delivered[k].time, static_cast<double>(k) / rate);
    }
  }
}

TEST(RangeSensor, SnapshotCullingGivesTheBruteForceHit) {
  // castRay skips solids by their bounding balls: the same hit as testing every solid.
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const World world = randomWorld(seed);
    const ObstacleField field(world);
    ObstacleField::Snapshot solids;
    field.snapshot(2.0, solids);
    const RangeSensor sensor(exact());
    for (Eigen::Index k = 0; k < sensor.rays().cols(); k += 7) {
      const Eigen::Vector3d direction = sensor.rays().col(k);
      double brute = std::numeric_limits<double>::infinity();
      if (direction.z() < 0.0) brute = (solids.floor_z - kOrigin.z()) / direction.z();
      for (const auto& box : solids.boxes) {
        brute = std::min(brute, cmpcc::sim::rayHit(box, kOrigin, direction));
      }
      for (const auto& cylinder : solids.cylinders) {
        brute = std::min(brute, cmpcc::sim::rayHit(cylinder, kOrigin, direction));
      }
      for (const auto& sphere : solids.spheres) {
        brute = std::min(brute, cmpcc::sim::rayHit(sphere, kOrigin, direction));
      }
      if (brute > 40.0) brute = std::numeric_limits<double>::infinity();
      ASSERT_EQ(cmpcc::sim::castRay(solids, kOrigin, direction, 40.0), brute) << k;
    }
  }
}

TEST(RangeSensor, InvalidSettingsNameTheField) {
  RangeSensorSettings settings;
  settings.rate = 0.0;
  EXPECT_THROW(
      {
        try {
          settings.validate();
        } catch (const std::invalid_argument& error) {
          EXPECT_NE(std::string(error.what()).find("RangeSensorSettings.rate"), std::string::npos)
              << error.what();
          throw;
        }
      },
      std::invalid_argument);
  settings = RangeSensorSettings();
  settings.min_range = 50.0;
  EXPECT_THROW(settings.validate(), std::invalid_argument);
  settings = RangeSensorSettings();
  settings.vertical_min = 10.0;
  settings.vertical_max = 0.0;
  EXPECT_THROW(settings.validate(), std::invalid_argument);
  settings = RangeSensorSettings();
  settings.horizontal_resolution = 0.01;
  settings.vertical_min = -90.0;
  settings.vertical_max = 90.0;
  settings.vertical_resolution = 0.01;  // 36000 x 18001 rays
  EXPECT_THROW(RangeSensor{settings}, std::invalid_argument);
}

}  // namespace
