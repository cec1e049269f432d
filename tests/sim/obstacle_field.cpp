// Obstacle field: exact signed distances and first ray hits of boxes, cylinders and spheres,
// the floor, and unmapped obstacles moved by their motion.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "cmpcc/sim/obstacle_field.hpp"

namespace {

using cmpcc::planning::Cylinder;
using cmpcc::planning::ObstacleMotion;
using cmpcc::planning::OrientedBox;
using cmpcc::planning::Sphere;
using cmpcc::planning::UnmappedObstacle;
using cmpcc::planning::World;
using cmpcc::sim::ObstacleField;
using cmpcc::sim::obstacleOffset;
using cmpcc::sim::rayHit;
using cmpcc::sim::signedDistance;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct Draw {
  explicit Draw(unsigned seed) : engine(seed) {}
  double uniform(double low, double high) {
    return std::uniform_real_distribution<double>(low, high)(engine);
  }
  Eigen::Vector3d vector(double low, double high) {
    return {uniform(low, high), uniform(low, high), uniform(low, high)};
  }
  Eigen::Vector3d unit() {
    Eigen::Vector3d v;
    do {
      v = vector(-1.0, 1.0);
    } while (v.norm() < 0.1 || v.norm() > 1.0);
    return v.normalized();
  }
  OrientedBox box() {
    OrientedBox box;
    box.center = vector(-2.0, 2.0);
    box.rotation = Eigen::Quaterniond(Eigen::Vector4d(vector(-1.0, 1.0).homogeneous()).normalized())
                       .toRotationMatrix();
    box.half_extent = vector(0.1, 1.0);
    return box;
  }
  Cylinder cylinder() {
    Cylinder cylinder;
    cylinder.center = vector(-2.0, 2.0).head<2>();
    cylinder.radius = uniform(0.1, 1.0);
    cylinder.z_min = uniform(-1.0, 0.5);
    cylinder.z_max = cylinder.z_min + uniform(0.2, 2.0);
    return cylinder;
  }
  Sphere sphere() { return {vector(-2.0, 2.0), uniform(0.1, 1.0)}; }
  std::mt19937 engine;
};

// Distances measured in the box's own frame against the definition: outside, the length of the
// excess over the half extents; inside, minus the nearest face's distance.
TEST(ObstacleField, BoxSignedDistanceIsExact) {
  Draw draw(1);
  for (int trial = 0; trial < 2000; ++trial) {
    const OrientedBox box = draw.box();
    const Eigen::Vector3d local = draw.vector(-2.5, 2.5);
    const Eigen::Vector3d point = box.center + box.rotation * local;
    const Eigen::Vector3d excess = local.cwiseAbs() - box.half_extent;
    double expected = 0.0;
    if ((excess.array() > 0.0).any()) {
      expected = excess.cwiseMax(0.0).norm();
    } else {
      expected = excess.maxCoeff();
    }
    // The rotation's round trip costs a few ulps of the 2.5 m coordinates.
    ASSERT_NEAR(signedDistance(box, point), expected, 1e-12) << trial;
  }
}

TEST(ObstacleField, CylinderSignedDistanceAtTheRimIsTheDistanceToTheEdge) {
  Draw draw(2);
  for (int trial = 0; trial < 2000; ++trial) {
    const Cylinder cylinder = draw.cylinder();
    const double angle = draw.uniform(-3.14, 3.14);
    const Eigen::Vector2d radial(std::cos(angle), std::sin(angle));
    const double rho = draw.uniform(0.0, 2.0);
    const double z = draw.uniform(cylinder.z_min - 1.0, cylinder.z_max + 1.0);
    const Eigen::Vector3d point((cylinder.center + rho * radial).x(),
                                (cylinder.center + rho * radial).y(), z);
    const double out_radial = rho - cylinder.radius;
    const double out_axial = std::max(cylinder.z_min - z, z - cylinder.z_max);
    double expected = 0.0;
    if (out_radial > 0.0 && out_axial > 0.0) {
      expected = std::hypot(out_radial, out_axial);  // nearest point: the rim
    } else if (out_radial > 0.0 || out_axial > 0.0) {
      expected = std::max(out_radial, out_axial);
    } else {
      expected = std::max(out_radial, out_axial);  // the nearest of side, floor and top
    }
    ASSERT_NEAR(signedDistance(cylinder, point), expected, 1e-12) << trial;
  }
}

// A hit lies on the surface, and the ray before it is outside the shape: sampled every 1 mm,
// every sample has a positive distance (the shapes are at least 0.1 m thick, so a crossing
// cannot hide between samples).
template <class Shape>
void checkHits(const Shape& shape, const Eigen::Vector3d& center, Draw& draw, int& hits,
               int& misses) {
  const Eigen::Vector3d origin = draw.vector(-5.0, 5.0);
  if (signedDistance(shape, origin) <= 0.0) return;
  // Half the rays aimed at the shape, so that both outcomes are common.
  Eigen::Vector3d direction = draw.unit();
  if (draw.uniform(0.0, 1.0) < 0.5) {
    const Eigen::Vector3d target = center + draw.vector(-0.5, 0.5);
    direction = (target - origin).normalized();
  }
  const double hit = rayHit(shape, origin, direction);
  const double end = std::isfinite(hit) ? hit : 20.0;
  for (double s = 0.0; s < end - 1e-3; s += 1e-3) {
    ASSERT_GT(signedDistance(shape, origin + s * direction), 0.0) << s << " before " << hit;
  }
  if (std::isfinite(hit)) {
    ++hits;
    ASSERT_NEAR(signedDistance(shape, origin + hit * direction), 0.0, 1e-9);
  } else {
    ++misses;
  }
}

TEST(ObstacleField, RayHitsAreTheFirstSurfacePointOfEachShape) {
  Draw draw(3);
  int hits = 0;
  int misses = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const OrientedBox box = draw.box();
    checkHits(box, box.center, draw, hits, misses);
    const Cylinder cylinder = draw.cylinder();
    checkHits(cylinder,
              Eigen::Vector3d(cylinder.center.x(), cylinder.center.y(),
                              0.5 * (cylinder.z_min + cylinder.z_max)),
              draw, hits, misses);
    const Sphere sphere = draw.sphere();
    checkHits(sphere, sphere.center, draw, hits, misses);
  }
  EXPECT_GT(hits, 200);
  EXPECT_GT(misses, 200);
}

TEST(ObstacleField, DegenerateRays) {
  OrientedBox box;  // unit cube at the origin
  // Along a face's plane (0 / 0 in a naive slab test): the face is part of the solid.
  EXPECT_DOUBLE_EQ(rayHit(box, Eigen::Vector3d(-3.0, 0.5, 0.0), Eigen::Vector3d::UnitX()), 2.5);
  EXPECT_EQ(rayHit(box, Eigen::Vector3d(-3.0, 0.5 + 1e-12, 0.0), Eigen::Vector3d::UnitX()),
            kInfinity);
  // Inside: 0; pointing away: no hit.
  EXPECT_EQ(rayHit(box, Eigen::Vector3d(0.1, 0.0, 0.0), Eigen::Vector3d::UnitY()), 0.0);
  EXPECT_EQ(rayHit(box, Eigen::Vector3d(2.0, 0.0, 0.0), Eigen::Vector3d::UnitX()), kInfinity);

  Cylinder cylinder;  // r 0.5, z in [0, 3]
  // Vertical rays (no radial quadratic): through the top, beside it.
  EXPECT_DOUBLE_EQ(rayHit(cylinder, Eigen::Vector3d(0.2, 0.0, 5.0), -Eigen::Vector3d::UnitZ()),
                   2.0);
  EXPECT_EQ(rayHit(cylinder, Eigen::Vector3d(0.6, 0.0, 5.0), -Eigen::Vector3d::UnitZ()), kInfinity);
  // Horizontal rays above the top and through the side.
  EXPECT_EQ(rayHit(cylinder, Eigen::Vector3d(-5.0, 0.0, 3.5), Eigen::Vector3d::UnitX()), kInfinity);
  EXPECT_DOUBLE_EQ(rayHit(cylinder, Eigen::Vector3d(-5.0, 0.0, 1.0), Eigen::Vector3d::UnitX()),
                   4.5);
  // Far away (cancellation in the naive quadratic formula): still within a micrometre.
  EXPECT_NEAR(rayHit(cylinder, Eigen::Vector3d(-1e6, 0.3, 1.0), Eigen::Vector3d::UnitX()),
              1e6 - 0.4, 1e-6);
  Sphere sphere{Eigen::Vector3d::Zero(), 1.0};
  // Tangent: touches at one point.
  EXPECT_DOUBLE_EQ(rayHit(sphere, Eigen::Vector3d(-2.0, 1.0, 0.0), Eigen::Vector3d::UnitX()), 2.0);
  EXPECT_NEAR(rayHit(sphere, Eigen::Vector3d(-1e6, 0.0, 0.0), Eigen::Vector3d::UnitX()), 1e6 - 1.0,
              1e-6);
}

TEST(ObstacleField, MotionOffsets) {
  ObstacleMotion motion;
  EXPECT_EQ(obstacleOffset(motion, 7.0), Eigen::Vector3d::Zero());
  motion.kind = ObstacleMotion::Kind::constant_velocity;
  motion.velocity = Eigen::Vector3d(1.0, -2.0, 0.5);
  EXPECT_TRUE(obstacleOffset(motion, 2.0).isApprox(Eigen::Vector3d(2.0, -4.0, 1.0)));
  EXPECT_TRUE(obstacleOffset(motion, -1.0).isApprox(Eigen::Vector3d(-1.0, 2.0, -0.5)));
  motion.kind = ObstacleMotion::Kind::waypoints;
  motion.times = {1.0, 3.0, 4.0};
  motion.offsets = {Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(2.0, 0.0, 0.0),
                    Eigen::Vector3d(2.0, 1.0, 0.0)};
  EXPECT_EQ(obstacleOffset(motion, 0.0), Eigen::Vector3d::Zero());  // held before the first
  EXPECT_TRUE(obstacleOffset(motion, 2.0).isApprox(Eigen::Vector3d(1.0, 0.0, 0.0)));
  EXPECT_TRUE(obstacleOffset(motion, 3.0).isApprox(Eigen::Vector3d(2.0, 0.0, 0.0)));
  EXPECT_TRUE(obstacleOffset(motion, 3.5).isApprox(Eigen::Vector3d(2.0, 0.5, 0.0)));
  EXPECT_EQ(obstacleOffset(motion, 9.0), Eigen::Vector3d(2.0, 1.0, 0.0));  // held after the last
}

World crossingWorld() {
  World world;
  world.bounds_min = Eigen::Vector3d(-10.0, -10.0, 0.0);
  OrientedBox wall;
  wall.center = Eigen::Vector3d(5.0, 0.0, 1.0);
  wall.half_extent = Eigen::Vector3d(0.1, 3.0, 1.0);
  world.boxes.push_back(wall);
  UnmappedObstacle ball;
  ball.shape = UnmappedObstacle::Shape::sphere;
  ball.sphere = {Eigen::Vector3d(1.5, -4.0, 1.0), 0.8};
  ball.motion.kind = ObstacleMotion::Kind::constant_velocity;
  ball.motion.velocity = Eigen::Vector3d(0.0, 1.0, 0.0);  // on the x axis at t = 4 s
  world.unmapped.push_back(ball);
  return world;
}

TEST(ObstacleField, DistanceAndRaysSeeTheMovingObstacleWhereItIs) {
  const ObstacleField field(crossingWorld());
  const Eigen::Vector3d origin(0.0, 0.0, 1.0);
  // Floor 1 m below, wall 4.9 m ahead, the ball 1.5 - 0.8 = 0.7 m ahead at t = 4 s only.
  EXPECT_NEAR(field.distance(origin, 0.0), 1.0, 1e-12);
  EXPECT_NEAR(field.distance(origin, 4.0), 0.7, 1e-12);
  EXPECT_NEAR(field.castRay(origin, Eigen::Vector3d::UnitX(), 0.0), 4.9, 1e-12);
  EXPECT_NEAR(field.castRay(origin, Eigen::Vector3d::UnitX(), 4.0), 0.7, 1e-12);
  EXPECT_NEAR(field.castRay(origin, -Eigen::Vector3d::UnitZ(), 0.0), 1.0, 1e-12);
  // Beyond the range: no hit, also when a farther solid (the floor) is behind.
  EXPECT_EQ(field.castRay(origin, Eigen::Vector3d::UnitX(), 4.0, 0.6), kInfinity);
  EXPECT_EQ(field.castRay(origin, -Eigen::Vector3d::UnitZ(), 0.0, 0.9), kInfinity);
  // Inside the ball: negative, its depth.
  EXPECT_NEAR(field.distance(Eigen::Vector3d(1.6, 0.0, 1.0), 4.0), -0.7, 1e-12);
  const ObstacleField no_floor(crossingWorld(), false);
  EXPECT_EQ(no_floor.castRay(origin, -Eigen::Vector3d::UnitZ(), 0.0), kInfinity);
  EXPECT_TRUE(ObstacleField().empty());
  EXPECT_EQ(ObstacleField().distance(origin, 0.0), kInfinity);
}

}  // namespace
