// Polyhedron: the in-place face update the per-step local corridor refills its polyhedra with.

#include "cmpcc/geometry/polyhedron.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <limits>

namespace cmpcc {
namespace {

Polyhedron unitCube() {
  Polyhedron::Normals normals(6, 3);
  normals << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  return Polyhedron(normals, Eigen::VectorXd::Ones(6));
}

TEST(Polyhedron, SetFaceNormalisesLikeTheConstructorAndRejectsBadFaces) {
  Polyhedron cube = unitCube();
  // (2, 0, 0) . x <= 1 is x <= 0.5.
  ASSERT_TRUE(cube.setFace(0, Eigen::Vector3d(2, 0, 0), 1.0));
  EXPECT_EQ(cube.normal(0), Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(cube.offset(0), 0.5);
  EXPECT_FALSE(cube.contains(Eigen::Vector3d(0.75, 0, 0)));
  EXPECT_TRUE(cube.contains(Eigen::Vector3d(0.25, 0, 0)));
  // The same face through the constructor gives the same bits.
  Polyhedron::Normals normals = unitCube().normals();
  Eigen::VectorXd offsets = unitCube().offsets();
  normals.row(0) << 2, 0, 0;
  const Polyhedron built(normals, offsets);
  EXPECT_EQ(built.normals(), cube.normals());
  EXPECT_EQ(built.offsets(), cube.offsets());

  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(cube.setFace(6, Eigen::Vector3d(1, 0, 0), 1.0));
  EXPECT_FALSE(cube.setFace(-1, Eigen::Vector3d(1, 0, 0), 1.0));
  EXPECT_FALSE(cube.setFace(1, Eigen::Vector3d::Zero(), 1.0));
  EXPECT_FALSE(cube.setFace(1, Eigen::Vector3d(nan, 0, 0), 1.0));
  EXPECT_FALSE(cube.setFace(1, Eigen::Vector3d(-1, 0, 0), std::numeric_limits<double>::infinity()));
  // Nothing changed by the refused ones.
  EXPECT_EQ(cube.normals(), built.normals());
  EXPECT_EQ(cube.offsets(), built.offsets());
}

}  // namespace
}  // namespace cmpcc
