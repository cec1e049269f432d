// Clearance in the union of polyhedra: hand-made cases with exact values, and random corridors
// against a brute-force check that samples the sphere around the point.

#include "cmpcc/geometry/union_clearance.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "cmpcc/geometry/polyhedron_distance.hpp"
#include "geometry/test_shapes.hpp"

namespace {

using cmpcc::Corridor;
using cmpcc::Polyhedron;
using cmpcc::unionClearance;
using cmpcc::test::box;
using Eigen::Vector3d;

// The values below are differences and square roots of short decimals: exact up to rounding.
constexpr double kRounding = 1e-12;

// The old definition: the best single polyhedron's clearance (a lower bound of the union's).
double singleBest(const Corridor& corridor, const Vector3d& p) {
  double best = -1e300;
  for (const Polyhedron& polyhedron : corridor.polyhedra()) {
    best = std::max(best, cmpcc::distanceToBoundary(polyhedron, p));
  }
  return best;
}

TEST(UnionClearance, PointOnASharedFaceIsDeepInside) {
  // Two unit cubes side by side, meeting face to face at x = 1.
  const Corridor corridor({box({0, 0, 0}, {1, 1, 1}), box({1, 0, 0}, {2, 1, 1})});
  const auto centre = unionClearance(corridor, {1.0, 0.5, 0.5});
  EXPECT_TRUE(centre.inside);
  EXPECT_TRUE(centre.exact);
  EXPECT_NEAR(centre.clearance, 0.5, kRounding);  // the y and z faces of the 2x1x1 block
  EXPECT_NEAR(singleBest(corridor, {1.0, 0.5, 0.5}), 0.0, kRounding);  // what check said before

  const auto off = unionClearance(corridor, {1.0, 0.3, 0.6});
  EXPECT_NEAR(off.clearance, 0.3, kRounding);  // the y = 0 faces
  EXPECT_NEAR(off.nearest.y(), 0.0, kRounding);
  EXPECT_NEAR(off.nearest.x(), 1.0, kRounding);
  EXPECT_EQ(off.face, 3);  // row 3 of box(): -y

  // Just short of the shared face, inside the first cube only.
  EXPECT_NEAR(unionClearance(corridor, {0.95, 0.5, 0.5}).clearance, 0.5, kRounding);
}

TEST(UnionClearance, OverlapWithANotchReachesTheEdge) {
  // A wide box and a narrow one overlapping in x in [1, 2]; past x = 2 only the narrow one
  // (|y| <= 0.2) goes on, so the union has a re-entrant edge along z at x = 2, y = +-0.2.
  const Corridor corridor({box({0, -1, -1}, {2, 1, 1}), box({1, -0.2, -1}, {3, 0.2, 1})});
  const Vector3d p(1.9, 0.0, 0.0);
  const auto result = unionClearance(corridor, p);
  EXPECT_TRUE(result.exact);
  // Nearest boundary: the edge, sqrt(0.1^2 + 0.2^2) away; neither box's own faces (0.1 to the
  // wide box's x = 2, 0.2 to the narrow box's y = +-0.2) are boundary of the union there.
  EXPECT_NEAR(result.clearance, std::sqrt(0.05), kRounding);
  EXPECT_NEAR(result.nearest.x(), 2.0, kRounding);
  EXPECT_NEAR(std::abs(result.nearest.y()), 0.2, kRounding);
  EXPECT_NEAR(singleBest(corridor, p), 0.2, kRounding);

  // Past the notch only the narrow box's sides count.
  EXPECT_NEAR(unionClearance(corridor, {2.5, 0.05, 0.0}).clearance, 0.15, kRounding);
  EXPECT_EQ(unionClearance(corridor, {2.5, 0.05, 0.0}).polyhedron, 1u);
}

TEST(UnionClearance, ConcaveAndConvexCorners) {
  // An L: the re-entrant edge is at x = y = 1.
  const Corridor corridor({box({0, 0, 0}, {2, 1, 1}), box({0, 0, 0}, {1, 2, 1})});
  const auto inner = unionClearance(corridor, {0.9, 0.9, 0.5});
  EXPECT_NEAR(inner.clearance, std::sqrt(0.02), kRounding);
  EXPECT_NEAR(inner.nearest.x(), 1.0, kRounding);
  EXPECT_NEAR(inner.nearest.y(), 1.0, kRounding);
  EXPECT_NEAR(singleBest(corridor, {0.9, 0.9, 0.5}), 0.1, kRounding);
  // Near a convex corner the nearest boundary is the nearest face, not the corner.
  EXPECT_NEAR(unionClearance(corridor, {0.1, 0.2, 0.3}).clearance, 0.1, kRounding);

  // Eight cubes around the origin make the cube [-1, 1]^3: its faces, not the inner ones.
  std::vector<Polyhedron> cubes;
  for (int i = 0; i < 8; ++i) {
    const Vector3d lo((i & 1) ? 0.0 : -1.0, (i & 2) ? 0.0 : -1.0, (i & 4) ? 0.0 : -1.0);
    cubes.push_back(box(lo, lo + Vector3d::Ones()));
  }
  const auto vertex = unionClearance(Corridor(cubes), {0.1, -0.2, 0.3});
  EXPECT_TRUE(vertex.exact);
  EXPECT_NEAR(vertex.clearance, 0.7, kRounding);
}

TEST(UnionClearance, TooManyPolyhedraGiveALowerBoundFlaggedInexact) {
  // 27 unit cubes make [-1.5, 1.5]^3: all of them within reach of the centre, more than the
  // exact search combines. The value must stay between the single-cube bound and the truth.
  std::vector<Polyhedron> cubes;
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) {
      for (int k = -1; k <= 1; ++k) {
        const Vector3d centre(i, j, k);
        cubes.push_back(box(centre - 0.5 * Vector3d::Ones(), centre + 0.5 * Vector3d::Ones()));
      }
    }
  }
  const auto result = unionClearance(Corridor(cubes), Vector3d::Zero());
  EXPECT_FALSE(result.exact);
  EXPECT_TRUE(result.inside);
  EXPECT_GE(result.clearance, 0.5 - kRounding);
  EXPECT_LE(result.clearance, 1.5 + kRounding);
}

TEST(UnionClearance, OutsideIsMinusTheDistanceToTheNearestPolyhedron) {
  const Corridor corridor({box({0, 0, 0}, {1, 1, 1}), box({1.5, 0, 0}, {2.5, 1, 1})});
  // Off a vertical edge of the first cube: the Euclidean distance, not the largest violation.
  const auto corner = unionClearance(corridor, {-1.0, -1.0, 0.5});
  EXPECT_FALSE(corner.inside);
  EXPECT_NEAR(corner.clearance, -std::sqrt(2.0), kRounding);
  EXPECT_EQ(corner.polyhedron, 0u);
  EXPECT_NEAR((corner.nearest - Vector3d(0, 0, 0.5)).norm(), 0.0, kRounding);
  // In the gap between the cubes, nearer the first.
  const auto gap = unionClearance(corridor, {1.2, 0.5, 0.5});
  EXPECT_FALSE(gap.inside);
  EXPECT_NEAR(gap.clearance, -0.2, kRounding);
  EXPECT_EQ(gap.polyhedron, 0u);
  // Within the 1e-6 m tolerance of a face: inside, on the boundary.
  const auto skin = unionClearance(corridor, {1.0 + 5e-7, 0.5, 0.5});
  EXPECT_TRUE(skin.inside);
  EXPECT_NEAR(skin.clearance, 0.0, kRounding);
}

TEST(UnionClearance, ThinAndFlatPolyhedraAndSlits) {
  const Polyhedron cube = box({0, 0, 0}, {1, 1, 1});
  // A flat box (zero thickness): a point on it is inside, on the boundary.
  const Corridor flat({box({0, 0, 0.5}, {1, 1, 0.5})});
  const auto on_flat = unionClearance(flat, {0.5, 0.5, 0.5});
  EXPECT_TRUE(on_flat.inside);
  EXPECT_NEAR(on_flat.clearance, 0.0, kRounding);
  // The same flat box inside a cube changes nothing.
  EXPECT_NEAR(
      unionClearance(Corridor({cube, box({0.2, 0.2, 0.5}, {0.8, 0.8, 0.5})}), {0.5, 0.5, 0.5})
          .clearance,
      0.5, kRounding);
  // A 2e-7 m thin plate bridging a gap between two cubes: its half-thickness, exactly.
  const Corridor bridged(
      {cube, box({1.5, 0, 0}, {2.5, 1, 1}), box({0.9, 0, 0.5 - 1e-7}, {1.6, 1, 0.5 + 1e-7})});
  const auto plate = unionClearance(bridged, {1.2, 0.5, 0.5});
  EXPECT_TRUE(plate.inside);
  EXPECT_TRUE(plate.exact);
  EXPECT_NEAR(plate.clearance, 1e-7, kRounding);
  EXPECT_EQ(plate.polyhedron, 2u);
  // A slit thinner than the tolerance between two cubes counts as closed: the point in it is
  // 0.5 from the outer faces. A slit wider than the tolerance is a real gap.
  const Corridor slit({cube, box({1 + 4e-7, 0, 0}, {2, 1, 1})});
  EXPECT_NEAR(unionClearance(slit, {1 + 2e-7, 0.5, 0.5}).clearance, 0.5, kRounding);
  const Corridor open({cube, box({1 + 1e-3, 0, 0}, {2, 1, 1})});
  EXPECT_NEAR(unionClearance(open, {0.9, 0.5, 0.5}).clearance, 0.1, kRounding);
}

// ---- brute force ---------------------------------------------------------------------------

bool inUnion(const Corridor& corridor, const Vector3d& x) {
  for (const Polyhedron& polyhedron : corridor.polyhedra()) {
    if (polyhedron.contains(x, 1e-12)) return true;
  }
  return false;
}

// Nearly uniform directions (Fibonacci sphere).
std::vector<Vector3d> sphereDirections(int count) {
  std::vector<Vector3d> directions;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < count; ++k) {
    const double z = 1.0 - 2.0 * (k + 0.5) / count;
    const double r = std::sqrt(1.0 - z * z);
    directions.emplace_back(r * std::cos(golden * k), r * std::sin(golden * k), z);
  }
  return directions;
}

// A box of half-sizes `half` around `centre`, turned by `angle` about the axis `axis`.
Polyhedron turnedBox(const Vector3d& centre, const Vector3d& half, const Vector3d& axis,
                     double angle) {
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  Polyhedron::Normals normals(6, 3);
  Eigen::VectorXd offsets(6);
  for (int k = 0; k < 3; ++k) {
    const Vector3d n = rotation.col(k);
    normals.row(2 * k) = n.transpose();
    offsets(2 * k) = n.dot(centre) + half(k);
    normals.row(2 * k + 1) = -n.transpose();
    offsets(2 * k + 1) = -n.dot(centre) + half(k);
  }
  return Polyhedron(normals, offsets);
}

TEST(UnionClearance, RandomChainsAgreeWithSphereSampling) {
  std::mt19937_64 rng(42);
  const auto directions = sphereDirections(6000);  // neighbours about 0.046 rad apart
  int checked = 0;
  int better_than_single = 0;
  for (int trial = 0; trial < 30; ++trial) {
    // A chain of 3 turned boxes along a wiggly line, consecutive ones overlapping.
    std::vector<Polyhedron> boxes;
    Vector3d centre = Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const Vector3d half(0.8 + 0.3 * cmpcc::test::uniform(rng),
                          0.4 + 0.2 * cmpcc::test::uniform(rng),
                          0.4 + 0.2 * cmpcc::test::uniform(rng));
      const Vector3d axis(cmpcc::test::uniform(rng), cmpcc::test::uniform(rng), 1.0);
      boxes.push_back(turnedBox(centre, half, axis, 0.4 * cmpcc::test::uniform(rng)));
      centre += Vector3d(1.2, 0.3 * cmpcc::test::uniform(rng), 0.3 * cmpcc::test::uniform(rng));
    }
    const Corridor corridor(boxes);
    for (int sample = 0; sample < 20; ++sample) {
      const Vector3d p(-0.5 + 3.4 * 0.5 * (cmpcc::test::uniform(rng) + 1.0),
                       0.6 * cmpcc::test::uniform(rng), 0.6 * cmpcc::test::uniform(rng));
      if (!inUnion(corridor, p)) continue;
      const auto result = unionClearance(corridor, p);
      ASSERT_TRUE(result.inside);
      ASSERT_TRUE(result.exact);
      const double c = result.clearance;
      // Never below the single-polyhedron bound (B(p, that) lies in one box).
      ASSERT_GE(c, singleBest(corridor, p) - kRounding);
      if (c > singleBest(corridor, p) + 1e-6) ++better_than_single;
      // Every point of the sphere a hair inside the clearance is in the union; the hair
      // (1e-9 m) covers the rounding of c and of the containment tests (~1e-15 m).
      for (const Vector3d& u : directions) {
        ASSERT_TRUE(inUnion(corridor, p + (c - 1e-9) * u))
            << "trial " << trial << " p " << p.transpose() << " c " << c;
      }
      // And the sphere slightly beyond it leaves the union somewhere. Beyond a face (the
      // narrowest case; a re-entrant edge or vertex leaves a wider cap) the sphere of radius
      // c + delta leaves through a cap of angular radius acos(c / (c + delta)), about 0.3 rad
      // for delta = 0.05 c: several times the spacing of the directions.
      const double radius = 1.05 * c + 1e-6;
      bool leaves = false;
      for (const Vector3d& u : directions) leaves = leaves || !inUnion(corridor, p + radius * u);
      ASSERT_TRUE(leaves) << "trial " << trial << " p " << p.transpose() << " c " << c;
      ++checked;
    }
  }
  EXPECT_GT(checked, 200);
  // Many points lie in overlaps, where the union's clearance beats the single-box bound.
  EXPECT_GT(better_than_single, 20);
}

TEST(UnionClearance, RejectsBadInput) {
  cmpcc::UnionClearanceSettings settings;
  settings.tolerance = 0.0;
  EXPECT_THROW(settings.validate(), std::invalid_argument);
  EXPECT_THROW(unionClearance(Corridor{}, Vector3d::Zero()), std::invalid_argument);
}

}  // namespace
