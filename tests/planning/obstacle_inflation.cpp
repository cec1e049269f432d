// Obstacle inflation and the exact free-space checks: GJK against closed forms, boxes and
// polyhedra against boxes (axis-aligned and rotated), cylinders and points, the world bounds as
// walls, and the world's validation messages.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "cmpcc/planning/convex_distance.hpp"
#include "cmpcc/planning/obstacle_inflation.hpp"
#include "planning/planning_test_support.hpp"

namespace cmpcc::planning {
namespace {

Eigen::Matrix3d yaw(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Eigen::Matrix3d randomRotation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);  // test-only: values need not be portable
  Eigen::Quaterniond q(unit(rng), unit(rng), unit(rng), unit(rng));
  return q.normalized().toRotationMatrix();
}

World emptyWorld() {
  World world;
  world.bounds_min = {-10.0, -10.0, 0.0};
  world.bounds_max = {10.0, 10.0, 3.0};
  return world;
}

TEST(ConvexDistance, MatchesBruteForceForRandomBoxPairs) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coordinate(-2.0, 2.0), size(0.1, 1.0);
  int separated = 0;
  for (int trial = 0; trial < 500; ++trial) {
    AxisBox box;
    box.lower = {coordinate(rng), coordinate(rng), coordinate(rng)};
    box.upper = box.lower + Eigen::Vector3d(size(rng), size(rng), size(rng));
    OrientedBox obstacle;
    obstacle.center = {coordinate(rng), coordinate(rng), coordinate(rng)};
    obstacle.rotation = randomRotation(rng);
    obstacle.half_extent = {size(rng), size(rng), size(rng)};
    const double exact = test::axisBoxOrientedBoxDistance(box, obstacle);
    const DistanceBounds bounds =
        convexDistance(BoxShape{box.center(), Eigen::Matrix3d::Identity(), box.halfExtent()},
                       BoxShape{obstacle.center, obstacle.rotation, obstacle.half_extent},
                       std::numeric_limits<double>::infinity(), 1e-12);
    // Certified bounds: lower <= exact <= upper, and tight for polytopes (GJK terminates on the
    // exact face): 1e-9 m is rounding over a few simplex solves on metre-sized data.
    EXPECT_LE(bounds.lower, exact + 1e-9) << trial;
    EXPECT_GE(bounds.upper, exact - 1e-9) << trial;
    EXPECT_NEAR(bounds.upper, exact, 1e-9) << trial;
    separated += exact > 0.0;
  }
  EXPECT_GT(separated, 100);  // both cases are exercised
}

TEST(ConvexDistance, CylinderAgainstClosedForm) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coordinate(-2.0, 2.0), size(0.1, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    AxisBox box;
    box.lower = {coordinate(rng), coordinate(rng), coordinate(rng)};
    box.upper = box.lower + Eigen::Vector3d(size(rng), size(rng), size(rng));
    Cylinder cylinder{{coordinate(rng), coordinate(rng)}, size(rng), coordinate(rng), 0.0};
    cylinder.z_max = cylinder.z_min + 2.0 * size(rng);
    const double exact = test::axisBoxCylinderDistance(box, cylinder);
    const DistanceBounds bounds = convexDistance(
        BoxShape{box.center(), Eigen::Matrix3d::Identity(), box.halfExtent()},
        CylinderShape{cylinder.center, cylinder.radius, cylinder.z_min, cylinder.z_max},
        std::numeric_limits<double>::infinity(), 1e-10);
    EXPECT_LE(bounds.lower, exact + 1e-9) << trial;
    EXPECT_GE(bounds.upper, exact - 1e-9) << trial;
    // The disc is round: GJK converges, not terminates; it stops within the asked gap or at its
    // iteration cap (64), which on these shapes leaves at most ~1e-6 m.
    EXPECT_LE(bounds.upper - bounds.lower, 1e-6) << trial;
  }
}

TEST(InflatedObstacles, BoxCheckIsExactAtTheInflationRadius) {
  // A rotated box, a cylinder, a point and an axis-aligned box (the check's own fast path), each
  // probed by boxes 1e-7 m inside and outside the inflation radius along random directions.
  World world = emptyWorld();
  world.boxes.push_back({Eigen::Vector3d(0.0, 0.0, 1.5), yaw(0.5), Eigen::Vector3d(0.5, 0.3, 0.4)});
  world.boxes.push_back({Eigen::Vector3d(0.0, 4.0, 1.5), Eigen::Matrix3d::Identity(),
                         Eigen::Vector3d(0.4, 0.3, 0.5)});
  world.cylinders.push_back({Eigen::Vector2d(4.0, 0.0), 0.4, 0.5, 2.0});
  world.points.push_back(Eigen::Vector3d(-4.0, 0.0, 1.5));
  const double radius = 0.2;
  const InflatedObstacles obstacles(world, radius);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), size(0.05, 0.3);
  int tested = 0;
  for (int trial = 0; trial < 4000 && tested < 800; ++trial) {
    const int which = trial % 4;
    const Eigen::Vector3d anchor = which == 0   ? world.boxes[0].center
                                   : which == 1 ? Eigen::Vector3d(4.0, 0.0, 1.25)
                                   : which == 2 ? world.points[0]
                                                : world.boxes[1].center;
    AxisBox probe;
    const Eigen::Vector3d half(size(rng), size(rng), size(rng));
    const Eigen::Vector3d direction = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
    // Move the probe along the direction until its exact distance crosses the radius.
    const auto distance = [&](double offset) {
      probe.lower = anchor + offset * direction - half;
      probe.upper = anchor + offset * direction + half;
      if (which == 0) return test::axisBoxOrientedBoxDistance(probe, world.boxes[0]);
      if (which == 1) return test::axisBoxCylinderDistance(probe, world.cylinders[0]);
      if (which == 2) return test::pointAxisBoxDistance(world.points[0], probe);
      return test::axisBoxOrientedBoxDistance(probe, world.boxes[1]);
    };
    double inside = 0.0, outside = 4.0;
    if (distance(outside) < radius + 1e-6) continue;
    for (int i = 0; i < 80; ++i) {
      const double middle = 0.5 * (inside + outside);
      (distance(middle) < radius ? inside : outside) = middle;
    }
    double offset = outside;
    // 1e-7 m either side of the crossing (the bisection is exact to ~1e-15 m): exact checks
    // must tell them apart.
    while (distance(offset) < radius + 1e-7) offset += 1e-8;
    const AxisBox clear = probe;
    offset = inside;
    while (distance(offset) > radius - 1e-7) offset -= 1e-8;
    const AxisBox blocked = probe;
    if (!obstacles.freeBounds().contains(clear.lower) ||
        !obstacles.freeBounds().contains(clear.upper))
      continue;
    EXPECT_TRUE(obstacles.isBoxFree(clear)) << "trial " << trial << " obstacle " << which;
    EXPECT_FALSE(obstacles.isBoxFree(blocked)) << "trial " << trial << " obstacle " << which;
    EXPECT_TRUE(obstacles.isPolyhedronFree(clear.toPolyhedron()))
        << "trial " << trial << " obstacle " << which;
    EXPECT_FALSE(obstacles.isPolyhedronFree(blocked.toPolyhedron()))
        << "trial " << trial << " obstacle " << which;
    ++tested;
  }
  EXPECT_EQ(tested, 800);
}

TEST(InflatedObstacles, RotatedPolyhedronAgainstPoints) {
  // A tilted cube (a general polyhedron) near a point: free iff the point is >= radius away.
  World world = emptyWorld();
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, 0.5).normalized()).toRotationMatrix();
  Polyhedron::Normals normals(6, 3);
  Eigen::VectorXd offsets(6);
  const Eigen::Vector3d center(0.0, 0.0, 1.5);
  for (int axis = 0; axis < 3; ++axis) {
    normals.row(2 * axis) = rotation.col(axis).transpose();
    normals.row(2 * axis + 1) = -rotation.col(axis).transpose();
    offsets(2 * axis) = rotation.col(axis).dot(center) + 0.5;
    offsets(2 * axis + 1) = -rotation.col(axis).dot(center) + 0.5;
  }
  const Polyhedron cube(normals, offsets);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d direction = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
    const Eigen::Vector3d point = center + (0.5 + 1.0 * (unit(rng) + 1.0)) * direction;
    const double exact =
        test::pointOrientedBoxDistance(point, center, rotation, Eigen::Vector3d::Constant(0.5));
    if (std::abs(exact - 0.3) < 1e-7) continue;
    World probe = world;
    probe.points = {point};
    const InflatedObstacles obstacles(probe, 0.3);
    EXPECT_EQ(obstacles.isPolyhedronFree(cube), exact >= 0.3) << trial << " distance " << exact;
  }
}

TEST(InflatedObstacles, BoundsAreWallsInflatedByTheRadius) {
  const World world = emptyWorld();
  const InflatedObstacles obstacles(world, 0.25);
  EXPECT_TRUE(obstacles.isBoxFree(
      {Eigen::Vector3d(-9.75, -9.75, 0.25), Eigen::Vector3d(9.75, 9.75, 2.75)}));
  EXPECT_FALSE(
      obstacles.isBoxFree({Eigen::Vector3d(-9.75, -9.75, 0.2499), Eigen::Vector3d(0.0, 0.0, 1.0)}));
  EXPECT_FALSE(obstacles.isPointFree(Eigen::Vector3d(0.0, 0.0, 2.76)));
  EXPECT_NEAR(obstacles.clearance(Eigen::Vector3d(0.0, 0.0, 1.0)), 0.75, 1e-12);
}

TEST(InflatedObstacles, ClearanceAndNearestObstacle) {
  World world = emptyWorld();
  world.cylinders.push_back({Eigen::Vector2d(1.5, 0.0), 0.5, 0.0, 3.0});
  for (int i = 0; i < 1000; ++i)
    world.points.push_back(Eigen::Vector3d(-5.0, -5.0 + 0.01 * i, 1.5));
  const InflatedObstacles obstacles(world, 0.2);
  // Nearest: the cylinder 1.0 m away (floor and ceiling 1.5 m).
  EXPECT_NEAR(obstacles.clearance(Eigen::Vector3d(0.0, 0.0, 1.5)), 1.0 - 0.2, 1e-12);
  EXPECT_EQ(obstacles.nearestObstacle(Eigen::Vector3d(0.0, 0.0, 1.5)), "world.cylinders[0]");
  EXPECT_NEAR(obstacles.clearance(Eigen::Vector3d(-4.0, 0.0, 1.5)), 1.0 - 0.2, 1e-12);
  EXPECT_EQ(obstacles.nearestObstacle(Eigen::Vector3d(-4.0, 0.0, 1.5)), "world.points[500]");
}

TEST(ValidateWorld, NamesTheField) {
  const auto message = [](const World& world) {
    try {
      validateWorld(world);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  World world = emptyWorld();
  world.bounds_max.z() = -1.0;
  EXPECT_NE(message(world).find("world.bounds_max"), std::string::npos) << message(world);
  world = emptyWorld();
  world.boxes.resize(2);
  world.boxes[1].half_extent.y() = 0.0;
  EXPECT_NE(message(world).find("world.boxes[1].half_extent"), std::string::npos) << message(world);
  world = emptyWorld();
  world.boxes.resize(1);
  world.boxes[0].rotation(0, 1) = 0.3;
  EXPECT_NE(message(world).find("world.boxes[0].rotation"), std::string::npos) << message(world);
  world = emptyWorld();
  world.cylinders.resize(1);
  world.cylinders[0].z_max = world.cylinders[0].z_min;
  EXPECT_NE(message(world).find("world.cylinders[0].z_max"), std::string::npos) << message(world);
  world = emptyWorld();
  world.points.push_back(Eigen::Vector3d(0.0, std::nan(""), 0.0));
  EXPECT_NE(message(world).find("world.points[0]"), std::string::npos) << message(world);
  EXPECT_THROW(InflatedObstacles(emptyWorld(), 1.6),
               std::invalid_argument);  // no room in 3 m height
}

}  // namespace
}  // namespace cmpcc::planning
