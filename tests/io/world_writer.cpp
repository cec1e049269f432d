// The world writer (worldYaml, saveWorld), inline points, and worlds inline in another file
// (loadInlineWorld).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <string>

#include "cmpcc/io/load_error.hpp"
#include "cmpcc/io/world_file.hpp"

namespace cmpcc::io {
namespace {

std::filesystem::path testDirectory() {
  const auto dir = std::filesystem::path(CMPCC_BINARY_DIR) / "test-scratch" / "world_writer" /
                   ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(WorldWriter, ASavedWorldLoadsBackTheSame) {
  planning::World world;
  world.bounds_min = Eigen::Vector3d(-1.25, -0.1, 0);
  world.bounds_max = Eigen::Vector3d(20, 12.000000000000002, 3);
  planning::OrientedBox plain;
  plain.center = Eigen::Vector3d(1.0 / 3.0, 2, 0.5);
  plain.half_extent = Eigen::Vector3d(0.25, 0.1, 1e-3);
  planning::OrientedBox turned = plain;
  turned.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  planning::OrientedBox tilted = plain;
  tilted.rotation =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  world.boxes = {plain, turned, tilted};
  planning::Cylinder cylinder;
  cylinder.center = Eigen::Vector2d(-0.5, 7.1);
  cylinder.radius = 0.3;
  cylinder.z_min = 0.2;
  cylinder.z_max = 2.5;
  world.cylinders = {cylinder};
  world.points = {Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(-4e-7, 1e5, 2)};
  const auto path = (testDirectory() / "w.yaml").string();
  saveWorld(path, world, "a test world: with a colon");
  const planning::World loaded = loadWorld(path);
  EXPECT_EQ(loaded.bounds_min, world.bounds_min);
  EXPECT_EQ(loaded.bounds_max, world.bounds_max);
  ASSERT_EQ(loaded.boxes.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(loaded.boxes[i].center, world.boxes[i].center);
    EXPECT_EQ(loaded.boxes[i].half_extent, world.boxes[i].half_extent);
    // Yaw and quaternion read back through atan2 / normalisation: a few ulps of 1.
    EXPECT_LT((loaded.boxes[i].rotation - world.boxes[i].rotation).cwiseAbs().maxCoeff(), 1e-15)
        << i;
  }
  EXPECT_EQ(loaded.boxes[0].rotation, Eigen::Matrix3d::Identity());
  ASSERT_EQ(loaded.cylinders.size(), 1u);
  EXPECT_EQ(loaded.cylinders[0].center, cylinder.center);
  EXPECT_EQ(loaded.cylinders[0].z_min, 0.2);
  EXPECT_EQ(loaded.cylinders[0].z_max, 2.5);
  EXPECT_EQ(loaded.points, world.points);
  // Writing the loaded world again gives the same text (axis-aligned and yaw boxes exactly).
  EXPECT_EQ(worldYaml(loadWorld(path)).substr(0, 200), worldYaml(world).substr(0, 200));
}

// Unmapped obstacles of each shape and motion read back exactly, and a world without them
// writes no `unmapped` (the files of existing worlds do not change).
TEST(WorldWriter, UnmappedObstaclesLoadBackTheSame) {
  planning::World world;
  planning::UnmappedObstacle box;
  box.box.center = Eigen::Vector3d(1.0 / 3.0, 2, 0.5);
  box.box.half_extent = Eigen::Vector3d(0.25, 0.1, 0.7);
  box.box.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  planning::UnmappedObstacle pillar;
  pillar.shape = planning::UnmappedObstacle::Shape::cylinder;
  pillar.cylinder.center = Eigen::Vector2d(-0.5, 7.1);
  pillar.cylinder.radius = 0.3;
  pillar.cylinder.z_min = 0.0;
  pillar.cylinder.z_max = 2.5;
  pillar.motion.kind = planning::ObstacleMotion::Kind::constant_velocity;
  pillar.motion.velocity = Eigen::Vector3d(0.1, -1.0, 0.0);
  planning::UnmappedObstacle ball;
  ball.shape = planning::UnmappedObstacle::Shape::sphere;
  ball.sphere.center = Eigen::Vector3d(3, 0.1, 1.5);
  ball.sphere.radius = 0.45;
  ball.motion.kind = planning::ObstacleMotion::Kind::waypoints;
  ball.motion.times = {0.5, 2.0, 3.25};
  ball.motion.offsets = {Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0),
                         Eigen::Vector3d(1, 1.0 / 3.0, 0)};
  world.unmapped = {box, pillar, ball};
  const auto path = (testDirectory() / "w.yaml").string();
  saveWorld(path, world);
  const planning::World loaded = loadWorld(path);
  ASSERT_EQ(loaded.unmapped.size(), 3u);
  const auto& b = loaded.unmapped[0];
  EXPECT_EQ(b.shape, planning::UnmappedObstacle::Shape::box);
  EXPECT_EQ(b.box.center, box.box.center);
  EXPECT_EQ(b.box.half_extent, box.box.half_extent);
  EXPECT_LT((b.box.rotation - box.box.rotation).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(b.motion.kind, planning::ObstacleMotion::Kind::fixed);
  const auto& c = loaded.unmapped[1];
  EXPECT_EQ(c.shape, planning::UnmappedObstacle::Shape::cylinder);
  EXPECT_EQ(c.cylinder.center, pillar.cylinder.center);
  EXPECT_EQ(c.cylinder.radius, 0.3);
  EXPECT_EQ(c.cylinder.z_max, 2.5);
  EXPECT_EQ(c.motion.kind, planning::ObstacleMotion::Kind::constant_velocity);
  EXPECT_EQ(c.motion.velocity, pillar.motion.velocity);
  const auto& s = loaded.unmapped[2];
  EXPECT_EQ(s.shape, planning::UnmappedObstacle::Shape::sphere);
  EXPECT_EQ(s.sphere.center, ball.sphere.center);
  EXPECT_EQ(s.sphere.radius, 0.45);
  EXPECT_EQ(s.motion.kind, planning::ObstacleMotion::Kind::waypoints);
  EXPECT_EQ(s.motion.times, ball.motion.times);
  EXPECT_EQ(s.motion.offsets, ball.motion.offsets);
  EXPECT_EQ(worldYaml(loaded), worldYaml(world));
  EXPECT_EQ(worldYaml(planning::World()).find("unmapped"), std::string::npos);
}

TEST(WorldWriter, InlinePointsAndInlineWorldsNameTheirFields) {
  const auto dir = testDirectory();
  const auto bad = (dir / "points.yaml").string();
  std::ofstream(bad) << "format: cmpcc-world\nversion: 1\nbounds: {min: [0, 0, 0], max: [1, 1, "
                        "1]}\npoints:\n  - [0, 0, 0]\n  - [1, x, 0]\n";
  try {
    loadWorld(bad);
    FAIL();
  } catch (const LoadError& error) {
    EXPECT_NE(std::string(error.what()).find("line 6, points[1][1]"), std::string::npos)
        << error.what();
  }
  const auto host = (dir / "host.yaml").string();
  std::ofstream(host) << "other: 1\nworld:\n  bounds: {min: [0, 0, 0], max: [1, 1, 1]}\n  "
                         "cylinders:\n    - {center: [0.5, 0.5], radius: -1}\n";
  try {
    loadInlineWorld(host, "world");
    FAIL();
  } catch (const LoadError& error) {
    EXPECT_EQ(std::string(error.what()),
              host + ": line 5, world.cylinders[0].radius: must be positive (value: '-1')");
  }
  std::ofstream(host) << "world:\n  bounds: {min: [0, 0, 0], max: [1, 1, 1]}\n  points: [[0.5, "
                         "0.5, 0.5]]\n";
  const planning::World world = loadInlineWorld(host, "world");
  EXPECT_EQ(world.points.size(), 1u);
}

}  // namespace
}  // namespace cmpcc::io
