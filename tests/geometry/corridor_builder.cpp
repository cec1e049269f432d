#include "cmpcc/geometry/corridor_builder.hpp"

#include <gtest/gtest.h>

#include "cmpcc/geometry/polyhedron_cleanup.hpp"
#include "cmpcc/geometry/polyhedron_vertices.hpp"

namespace {

using cmpcc::chordBox;
using cmpcc::ChordBoxShape;

TEST(CorridorBuilder, BoxCoversChordWithMarginsAndHasTheRequestedSection) {
  ChordBoxShape shape;
  shape.half_width = 0.5;
  shape.half_height = 0.35;
  shape.margin = 0.3;
  const Eigen::Vector3d from(1.0, 2.0, 1.0);
  const Eigen::Vector3d to(3.0, 2.0, 1.0);  // along +x: l = +y, u = +z
  const auto box = chordBox(from, to, shape);
  ASSERT_EQ(box.faceCount(), 6);
  EXPECT_NEAR(box.signedDistance({0.7, 2.0, 1.0}), 0.0, 1e-12);
  EXPECT_NEAR(box.signedDistance({3.3, 2.0, 1.0}), 0.0, 1e-12);
  EXPECT_NEAR(box.signedDistance({2.0, 2.5, 1.0}), 0.0, 1e-12);
  EXPECT_NEAR(box.signedDistance({2.0, 2.0, 0.65}), 0.0, 1e-12);
  EXPECT_NEAR(box.signedDistance({2.0, 2.0, 1.0}), -0.35, 1e-12);
  // The clean-up keeps all faces and finds the half-height as Chebyshev radius.
  cmpcc::CleanupReport report;
  EXPECT_EQ(cmpcc::cleanPolyhedron(box, {}, &report).faceCount(), 6);
  EXPECT_NEAR(report.chebyshev_radius, 0.35, 1e-12);
}

TEST(CorridorBuilder, ChamfersAddFacesAndCutTheRightAmount) {
  ChordBoxShape shape;
  shape.edge_chamfer = 0.1;
  shape.end_chamfer = 0.2;
  const Eigen::Vector3d from(0.0, 0.0, 0.0);
  const Eigen::Vector3d to(2.0, 0.0, 0.0);
  const auto box = chordBox(from, to, shape);
  ASSERT_EQ(box.faceCount(), 14);
  // Every face is essential and has a polygon.
  EXPECT_EQ(cmpcc::cleanPolyhedron(box).faceCount(), 14);
  EXPECT_EQ(cmpcc::polyhedronFacePolygons(box).size(), 14u);
  // The long edge at (y, z) = (0.5, 0.35) is cut 0.1 back along both faces.
  EXPECT_NEAR(box.signedDistance({1.0, 0.4, 0.35}), 0.0, 1e-12);
  EXPECT_NEAR(box.signedDistance({1.0, 0.5, 0.25}), 0.0, 1e-12);
  EXPECT_GT(box.signedDistance({1.0, 0.5, 0.35}), 0.0);
  // The end edge at (x, z) = (2.3, 0.35) is cut 0.2 back along both faces.
  EXPECT_NEAR(box.signedDistance({2.1, 0.0, 0.35}), 0.0, 1e-12);
  EXPECT_NEAR(box.signedDistance({2.3, 0.0, 0.15}), 0.0, 1e-12);
  EXPECT_GT(box.signedDistance({2.3, 0.0, 0.35}), 0.0);
  // 10 faces with edge chamfers only: 16 vertices.
  shape.end_chamfer = 0.0;
  EXPECT_EQ(cmpcc::polyhedronVertices(chordBox(from, to, shape)).size(), 16u);
}

TEST(CorridorBuilder, SlopedAndVerticalChordsGetAnOrthonormalFrame) {
  ChordBoxShape shape;
  for (const Eigen::Vector3d& to :
       {Eigen::Vector3d(1.0, 1.0, 0.5), Eigen::Vector3d(0.0, 0.0, 2.0)}) {
    const auto box = chordBox(Eigen::Vector3d::Zero(), to, shape);
    // Opposite faces are antiparallel, the three directions orthogonal.
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(box.normal(2 * k).dot(box.normal(2 * k + 1)), -1.0, 1e-12);
      EXPECT_NEAR(box.normal(2 * k).dot(box.normal((2 * k + 2) % 6)), 0.0, 1e-12);
    }
    EXPECT_NEAR(box.normal(0).dot(to.normalized()), 1.0, 1e-12);
    EXPECT_TRUE(box.contains(to) && box.contains(Eigen::Vector3d::Zero()));
  }
}

TEST(CorridorBuilder, PathGivesOneBoxPerChordAndConsecutiveBoxesShareTheirPoint) {
  const std::vector<Eigen::Vector3d> points = {
      {0, 0, 1}, {1, 0, 1}, {2, 0.5, 1.2}, {2.5, 1.5, 1.0}};
  const auto open = cmpcc::corridorAroundPath(points, ChordBoxShape{});
  ASSERT_EQ(open.size(), 3u);
  const auto closed = cmpcc::corridorAroundPath(points, ChordBoxShape{}, true);
  ASSERT_EQ(closed.size(), 4u);
  for (std::size_t k = 0; k < closed.size(); ++k) {
    // The shared point sits at least `margin` deep along the chord in both boxes.
    EXPECT_TRUE(closed.polyhedron(k).contains(points[(k + 1) % points.size()]));
    EXPECT_TRUE(
        closed.polyhedron((k + 1) % closed.size()).contains(points[(k + 1) % points.size()]));
  }
}

TEST(CorridorBuilder, RejectsBadInput) {
  ChordBoxShape shape;
  shape.edge_chamfer = 0.35;  // as large as the half-height
  EXPECT_THROW(shape.validate(), std::invalid_argument);
  shape = {};
  shape.margin = 0.0;
  EXPECT_THROW(shape.validate(), std::invalid_argument);
  EXPECT_THROW(chordBox(Eigen::Vector3d::Ones(), Eigen::Vector3d::Ones(), ChordBoxShape{}),
               std::invalid_argument);
  EXPECT_THROW(cmpcc::corridorAroundPath({Eigen::Vector3d::Zero()}, ChordBoxShape{}),
               std::invalid_argument);
  EXPECT_THROW(cmpcc::corridorAroundPath({{0, 0, 0}, {1, 0, 0}}, std::vector<ChordBoxShape>(2)),
               std::invalid_argument);
}

}  // namespace
