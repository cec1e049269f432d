#include "cmpcc/geometry/polyhedron_cleanup.hpp"

#include <gtest/gtest.h>

#include "cmpcc/geometry/chebyshev_center.hpp"
#include "geometry/test_shapes.hpp"

namespace {

using cmpcc::chebyshevCenter;
using cmpcc::cleanPolyhedron;
using cmpcc::CleanupReport;
using cmpcc::Polyhedron;
using cmpcc::test::box;
using cmpcc::test::withFaces;

std::string cleanupError(const Polyhedron& polyhedron) {
  try {
    cleanPolyhedron(polyhedron);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "no error";
}

TEST(ChebyshevCenter, BoxIsHalfItsShortestSide) {
  const auto ball = chebyshevCenter(box({-1.0, 0.0, 2.0}, {3.0, 1.0, 5.0}));
  ASSERT_EQ(ball.status, cmpcc::LpStatus::optimal);
  EXPECT_NEAR(ball.radius, 0.5, 1e-12);
  // The centre is pinned in y only; x and z can be anywhere the ball fits.
  EXPECT_NEAR(ball.center.y(), 0.5, 1e-12);
  EXPECT_GE(ball.center.x(), -0.5 - 1e-12);
  EXPECT_LE(ball.center.x(), 2.5 + 1e-12);
  EXPECT_GE(ball.center.z(), 2.5 - 1e-12);
  EXPECT_LE(ball.center.z(), 4.5 + 1e-12);
}

TEST(ChebyshevCenter, RegularTetrahedronMatchesInradius) {
  // Tetrahedron with vertices (1,1,1), (1,-1,-1), (-1,1,-1), (-1,-1,1): edge 2 sqrt 2, inradius
  // a / sqrt(24) = 1/sqrt(3), centre at the origin.
  Polyhedron::Normals normals(4, 3);
  normals << -1, -1, -1, -1, 1, 1, 1, -1, 1, 1, 1, -1;
  Eigen::VectorXd offsets = Eigen::VectorXd::Ones(4);
  const auto ball = chebyshevCenter(Polyhedron(normals, offsets));
  ASSERT_EQ(ball.status, cmpcc::LpStatus::optimal);
  EXPECT_NEAR(ball.radius, 1.0 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(ball.center.norm(), 0.0, 1e-12);
  EXPECT_EQ(ball.touching_faces.size(), 4u);
}

TEST(ChebyshevCenter, IntersectionOfDisjointBoxesHasNegativeRadius) {
  const auto a = box({0, 0, 0}, {1, 1, 1});
  const auto b = box({1.5, 0, 0}, {2.5, 1, 1});
  const auto ball = cmpcc::chebyshevCenterOfIntersection(a, b);
  ASSERT_EQ(ball.status, cmpcc::LpStatus::optimal);
  // The gap of 0.5 closes when both boxes grow by 0.25.
  EXPECT_NEAR(ball.radius, -0.25, 1e-12);
  const auto touching = cmpcc::chebyshevCenterOfIntersection(a, box({1, 0, 0}, {2, 1, 1}));
  EXPECT_NEAR(touching.radius, 0.0, 1e-12);
  const auto overlapping = cmpcc::chebyshevCenterOfIntersection(a, box({0.8, 0, 0}, {2, 1, 1}));
  EXPECT_NEAR(overlapping.radius, 0.1, 1e-12);
}

TEST(PolyhedronCleanup, RemovesDuplicatesKeepingTheFirst) {
  Polyhedron::Normals extra(2, 3);
  extra << 1.0, 0.0, 0.0,  // duplicate of face 0 (x <= 1)
      0.0, -2.0, 0.0;      // y >= 0 written with a non-unit normal
  const Polyhedron p = withFaces(box({0, 0, 0}, {1, 1, 1}), extra, Eigen::Vector2d(1.0, 0.0));
  CleanupReport report;
  const Polyhedron clean = cleanPolyhedron(p, {}, &report);
  EXPECT_EQ(clean.faceCount(), 6);
  EXPECT_EQ(report.duplicate_faces, (std::vector<Eigen::Index>{6, 7}));
  EXPECT_TRUE(report.redundant_faces.empty());
  EXPECT_EQ(report.kept_faces, (std::vector<Eigen::Index>{0, 1, 2, 3, 4, 5}));
  EXPECT_NEAR(report.chebyshev_radius, 0.5, 1e-12);
}

TEST(PolyhedronCleanup, RemovesStrictlyAndWeaklyRedundantFaces) {
  Polyhedron::Normals extra(3, 3);
  extra << 1.0, 0.0, 0.0,  // x <= 2: strictly redundant (x <= 1 already)
      1.0, 1.0, 0.0,       // x + y <= 2: touches the box only along its edge x = y = 1
      1.0, 1.0, 1.0;       // x + y + z <= 2.5: cuts a corner, essential
  const Eigen::Vector3d d(2.0, 2.0, 2.5);
  const Polyhedron p = withFaces(box({0, 0, 0}, {1, 1, 1}), extra, d);
  CleanupReport report;
  const Polyhedron clean = cleanPolyhedron(p, {}, &report);
  EXPECT_EQ(report.redundant_faces, (std::vector<Eigen::Index>{6, 7}));
  EXPECT_EQ(clean.faceCount(), 7);
  EXPECT_NEAR(clean.normal(6).dot(Eigen::Vector3d(1, 1, 1) / std::sqrt(3.0)), 1.0, 1e-15);
}

TEST(PolyhedronCleanup, ParallelCopiesWithDifferentOffsetsKeepTheTighter) {
  Polyhedron::Normals extra(1, 3);
  extra << 0.0, 0.0, 1.0;
  // z <= 0.5 is tighter than the box's z <= 1, so the box's own face becomes redundant.
  const Polyhedron p =
      withFaces(box({0, 0, 0}, {1, 1, 1}), extra, Eigen::VectorXd::Constant(1, 0.5));
  CleanupReport report;
  const Polyhedron clean = cleanPolyhedron(p, {}, &report);
  EXPECT_EQ(report.redundant_faces, (std::vector<Eigen::Index>{4}));
  EXPECT_NEAR(report.chebyshev_radius, 0.25, 1e-12);
}

TEST(PolyhedronCleanup, SnapsRoundOffAndNegativeZero) {
  Polyhedron::Normals normals = box({0, 0, 0}, {1, 1, 1}).normals();
  normals(0, 1) = 2.2e-16;
  normals(2, 0) = -0.0;
  const Polyhedron clean =
      cleanPolyhedron(Polyhedron(normals, box({0, 0, 0}, {1, 1, 1}).offsets()));
  EXPECT_EQ(clean.normal(0).y(), 0.0);
  EXPECT_FALSE(std::signbit(clean.normal(2).x()));
}

TEST(PolyhedronCleanup, RejectsEmptyNamingTheInconsistentFaces) {
  Polyhedron::Normals extra(1, 3);
  extra << -1.0, 0.0, 0.0;  // x >= 2, but the box has x <= 1 (face 0)
  const std::string message =
      cleanupError(withFaces(box({0, 0, 0}, {1, 1, 1}), extra, Eigen::VectorXd::Constant(1, -2.0)));
  EXPECT_EQ(message.rfind("empty: faces ", 0), 0u) << message;
  EXPECT_NE(message.find("0"), std::string::npos) << message;
  EXPECT_NE(message.find("6"), std::string::npos) << message;
  EXPECT_NE(message.find("-0.5"), std::string::npos) << message;
}

TEST(PolyhedronCleanup, RejectsFlatPolyhedron) {
  const std::string message = cleanupError(box({0, 0, 0}, {1, 1, 0}));
  EXPECT_EQ(message.rfind("flat: faces ", 0), 0u) << message;
  // Nearly flat: thinner than twice the minimum radius (1e-6 m).
  EXPECT_EQ(cleanupError(box({0, 0, 0}, {1, 1, 1.5e-6})).rfind("flat", 0), 0u);
  EXPECT_EQ(cleanupError(box({0, 0, 0}, {1, 1, 3e-6})), "no error");
}

TEST(PolyhedronCleanup, RejectsUnbounded) {
  Polyhedron::Normals normals(5, 3);
  normals << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;  // no floor
  Eigen::VectorXd offsets = Eigen::VectorXd::Ones(5);
  const std::string message = cleanupError(Polyhedron(normals, offsets));
  EXPECT_EQ(message, "unbounded: extends without limit along -z");
  // A slab: the Chebyshev ball is finite, yet the polyhedron is unbounded.
  Polyhedron::Normals slab(4, 3);
  slab << 0, 0, 1, 0, 0, -1, 1, 1, 0, -1, -1, 0;
  EXPECT_EQ(cleanupError(Polyhedron(slab, Eigen::VectorXd::Ones(4))).rfind("unbounded", 0), 0u);
  // A half-space: balls of any size fit.
  Polyhedron::Normals few(2, 3);
  few << 0, 0, 1, 0, 1, 0;
  EXPECT_EQ(cleanupError(Polyhedron(few, Eigen::VectorXd::Ones(2))).rfind("unbounded", 0), 0u);
}

TEST(PolyhedronCleanup, RandomTangentPlanesOfASphereAreAllEssential) {
  // Tangent planes of the unit sphere at random directions, plus each one shifted outwards:
  // the shifted copies are strictly redundant, the tangent planes essential when they define
  // a bounded polyhedron (ensured by the 6 axis planes, also tangent).
  std::mt19937_64 rng(7);
  const int random_planes = 40;
  Polyhedron::Normals normals(6 + 2 * random_planes, 3);
  Eigen::VectorXd offsets(normals.rows());
  for (int axis = 0; axis < 3; ++axis) {
    normals.row(2 * axis) = Eigen::Vector3d::Unit(axis).transpose();
    normals.row(2 * axis + 1) = -Eigen::Vector3d::Unit(axis).transpose();
  }
  offsets.head(6).setOnes();
  for (int k = 0; k < random_planes; ++k) {
    Eigen::Vector3d n(cmpcc::test::uniform(rng), cmpcc::test::uniform(rng),
                      cmpcc::test::uniform(rng));
    n.normalize();
    normals.row(6 + 2 * k) = n.transpose();
    offsets(6 + 2 * k) = 1.0;
    normals.row(7 + 2 * k) = n.transpose();
    offsets(7 + 2 * k) = 1.05;
  }
  CleanupReport report;
  const Polyhedron clean = cleanPolyhedron(Polyhedron(normals, offsets), {}, &report);
  EXPECT_EQ(clean.faceCount(), 6 + random_planes);
  ASSERT_EQ(report.redundant_faces.size(), static_cast<std::size_t>(random_planes));
  for (int k = 0; k < random_planes; ++k) EXPECT_EQ(report.redundant_faces[k], 7 + 2 * k);
  EXPECT_NEAR(report.chebyshev_radius, 1.0, 1e-12);
}

TEST(PolyhedronCleanup, SettingsValidate) {
  cmpcc::CleanupSettings settings;
  EXPECT_NO_THROW(settings.validate());
  settings.min_radius = -1.0;
  EXPECT_THROW(settings.validate(), std::invalid_argument);
  settings = {};
  settings.duplicate_tolerance = std::numeric_limits<double>::infinity();
  EXPECT_THROW(cleanPolyhedron(box({0, 0, 0}, {1, 1, 1}), settings), std::invalid_argument);
}

}  // namespace
