#include "cmpcc/geometry/polyhedron_vertices.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>

#include "cmpcc/geometry/polyhedron_cleanup.hpp"
#include "cmpcc/geometry/polyhedron_distance.hpp"
#include "geometry/test_shapes.hpp"

namespace {

using cmpcc::Polyhedron;
using cmpcc::test::box;
using cmpcc::test::uniform;
using cmpcc::test::withFaces;

// A box with one corner cut off by x + y + z <= 2.5: 7 faces, 10 vertices.
Polyhedron cutCube() {
  Polyhedron::Normals cut(1, 3);
  cut << 1.0, 1.0, 1.0;
  return withFaces(box({0, 0, 0}, {1, 1, 1}), cut, Eigen::VectorXd::Constant(1, 2.5));
}

TEST(PolyhedronVertices, BoxHasEightCornersDespiteDegenerateTriples) {
  // An extra plane through a corner makes that corner the meeting point of 4 planes.
  Polyhedron::Normals extra(1, 3);
  extra << 1.0, 1.0, 1.0;
  const Polyhedron p =
      withFaces(box({0, 0, 0}, {1, 2, 3}), extra, Eigen::VectorXd::Constant(1, 6.0));
  const auto vertices = cmpcc::polyhedronVertices(p);
  ASSERT_EQ(vertices.size(), 8u);
  for (const auto& v : vertices) {
    EXPECT_TRUE((v.array() == 0.0 || (v.array() - Eigen::Array3d(1, 2, 3)).abs() < 1e-12).all())
        << v.transpose();
  }
}

TEST(PolyhedronVertices, CutCubeFacesAreCounterClockwiseFromOutside) {
  const Polyhedron p = cutCube();
  EXPECT_EQ(cmpcc::polyhedronVertices(p).size(), 10u);
  const auto polygons = cmpcc::polyhedronFacePolygons(p);
  ASSERT_EQ(polygons.size(), 7u);
  double area_x_normal_sum = 0.0;
  Eigen::Vector3d closure = Eigen::Vector3d::Zero();
  for (const auto& polygon : polygons) {
    const Eigen::Vector3d normal = p.normal(polygon.face);
    Eigen::Vector3d area_vector = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < polygon.vertices.size(); ++k) {
      const auto& a = polygon.vertices[k];
      const auto& b = polygon.vertices[(k + 1) % polygon.vertices.size()];
      EXPECT_NEAR(normal.dot(a), p.offset(polygon.face), 1e-12);
      // Every turn is left-handed about the outward normal: convex and counter-clockwise.
      const auto& c = polygon.vertices[(k + 2) % polygon.vertices.size()];
      EXPECT_GT((b - a).cross(c - b).dot(normal), 0.0);
      area_vector += 0.5 * a.cross(b);
    }
    area_x_normal_sum += area_vector.dot(normal);
    closure += area_vector;
  }
  // Outward area vectors of a closed surface sum to zero; the total area is the cube's 6 minus
  // the corner triangles (3 x 1/8) plus the cut triangle (sqrt(3)/8).
  EXPECT_NEAR(closure.norm(), 0.0, 1e-12);
  EXPECT_NEAR(area_x_normal_sum, 6.0 - 3.0 / 8.0 + std::sqrt(3.0) / 8.0, 1e-12);
}

TEST(PolyhedronVertices, EmptyPolyhedronHasNoVertices) {
  Polyhedron::Normals extra(1, 3);
  extra << -1.0, 0.0, 0.0;
  const Polyhedron p =
      withFaces(box({0, 0, 0}, {1, 1, 1}), extra, Eigen::VectorXd::Constant(1, -2.0));
  EXPECT_TRUE(cmpcc::polyhedronVertices(p).empty());
  EXPECT_TRUE(cmpcc::polyhedronFacePolygons(p).empty());
}

// Distance from a point to a convex planar polygon, by projection onto its plane and, when the
// projection falls outside, onto its edges.
double distanceToPolygon(const Eigen::Vector3d& point, const std::vector<Eigen::Vector3d>& polygon,
                         const Eigen::Vector3d& normal) {
  const Eigen::Vector3d projected = point - normal.dot(point - polygon[0]) * normal;
  bool inside = true;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Eigen::Vector3d& a = polygon[k];
    const Eigen::Vector3d& b = polygon[(k + 1) % polygon.size()];
    if ((b - a).cross(projected - a).dot(normal) < 0.0) inside = false;
    const double s = std::clamp((point - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (point - (a + s * (b - a))).norm());
  }
  return inside ? (point - projected).norm() : best;
}

TEST(PolyhedronDistance, MatchesBruteForceProjectionOntoFacePolygons) {
  // Random polyhedra: tangent planes of a unit sphere at random directions, boxed.
  std::mt19937_64 rng(99);
  for (int shape = 0; shape < 20; ++shape) {
    const int planes = 3 + shape;
    Polyhedron::Normals normals(planes, 3);
    for (int k = 0; k < planes; ++k) {
      normals.row(k) << uniform(rng), uniform(rng), uniform(rng);
    }
    const Polyhedron p = cmpcc::cleanPolyhedron(withFaces(box({-1.2, -1.2, -1.2}, {1.2, 1.2, 1.2}),
                                                          normals.rowwise().normalized(),
                                                          Eigen::VectorXd::Ones(planes)));
    const auto polygons = cmpcc::polyhedronFacePolygons(p);
    int inside_points = 0;
    for (int sample = 0; sample < 200; ++sample) {
      const Eigen::Vector3d point(uniform(rng), uniform(rng), uniform(rng));
      if (!p.contains(point)) continue;
      ++inside_points;
      double brute = std::numeric_limits<double>::infinity();
      for (const auto& polygon : polygons) {
        brute = std::min(brute, distanceToPolygon(point, polygon.vertices, p.normal(polygon.face)));
      }
      EXPECT_NEAR(cmpcc::distanceToBoundary(p, point), brute, 1e-12);
    }
    EXPECT_GT(inside_points, 10);
  }
}

TEST(PolyhedronDistance, IgnoresRedundantFacesAndIsNegativeOutside) {
  Polyhedron::Normals extra(1, 3);
  extra << 1.0, 1.0, 0.0;  // touches the box only along an edge
  const Polyhedron p =
      withFaces(box({0, 0, 0}, {1, 1, 1}), extra, Eigen::VectorXd::Constant(1, 2.0));
  EXPECT_NEAR(cmpcc::distanceToBoundary(p, {0.9, 0.9, 0.5}), 0.1, 1e-12);
  EXPECT_NEAR(cmpcc::distanceToBoundary(p, {1.3, 0.5, 0.5}), -0.3, 1e-12);
}

}  // namespace
