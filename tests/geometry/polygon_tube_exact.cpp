// Polygon tube: closed-form slices of boxes and octahedra, the degenerate cases, statuses,
// and the corridor-level selection rule.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/geometry/polygon_tube.hpp"
#include "cmpcc/geometry/polyhedron.hpp"

namespace cmpcc {
namespace {

// Faces in the order -x, +x, -y, +y, -z, +z.
Polyhedron makeBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Polyhedron::Normals normals(6, 3);
  Eigen::VectorXd offsets(6);
  for (int axis = 0; axis < 3; ++axis) {
    normals.row(2 * axis) = -Eigen::Vector3d::Unit(axis).transpose();
    offsets(2 * axis) = -lo(axis);
    normals.row(2 * axis + 1) = Eigen::Vector3d::Unit(axis).transpose();
    offsets(2 * axis + 1) = hi(axis);
  }
  return Polyhedron(normals, offsets);
}

Polyhedron unitCube() { return makeBox(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()); }

Polyhedron withExtraFaces(const Polyhedron& base, const std::vector<Eigen::Vector3d>& normals,
                          const std::vector<double>& offsets) {
  const Eigen::Index count = base.faceCount() + static_cast<Eigen::Index>(normals.size());
  Polyhedron::Normals n(count, 3);
  Eigen::VectorXd d(count);
  n.topRows(base.faceCount()) = base.normals();
  d.head(base.faceCount()) = base.offsets();
  for (std::size_t k = 0; k < normals.size(); ++k) {
    n.row(base.faceCount() + static_cast<Eigen::Index>(k)) = normals[k].transpose();
    d(base.faceCount() + static_cast<Eigen::Index>(k)) = offsets[k];
  }
  return Polyhedron(n, d);
}

// Invariants every tube with rows must satisfy, independent of the expected shape. The 1e-12
// bounds are a few ulps of the O(1) coordinates used in these tests.
void expectConsistent(const PolygonTube& tube, const Polyhedron& polyhedron, double tol = 1e-12) {
  const Eigen::Vector3d& tau = tube.tangent;
  EXPECT_NEAR(tau.norm(), 1.0, 1e-15);
  EXPECT_NEAR(tube.e1.norm(), 1.0, 1e-15);
  EXPECT_NEAR(tube.e2.norm(), 1.0, 1e-15);
  EXPECT_NEAR(tube.e1.dot(tau), 0.0, 1e-15);
  EXPECT_NEAR(tube.e2.dot(tau), 0.0, 1e-15);
  EXPECT_NEAR(tube.e1.dot(tube.e2), 0.0, 1e-15);
  EXPECT_LT((tube.e1.cross(tube.e2) - tau).norm(), 1e-15);
  const int k = tube.rowCount();
  ASSERT_GE(k, 3);
  ASSERT_EQ(tube.vertexCount(), k);
  ASSERT_EQ(tube.b.size(), k);
  ASSERT_EQ(tube.faces.size(), k);
  ASSERT_EQ(tube.vertices2.rows(), k);
  double twiceArea = 0.0;
  std::set<int> faces;
  for (int i = 0; i < k; ++i) {
    const int next = (i + 1) % k;
    const Eigen::Vector3d row = tube.C.row(i).transpose();
    EXPECT_NEAR(row.norm(), 1.0, 1e-15);
    EXPECT_NEAR(row.dot(tau), 0.0, 1e-15);
    // Row i is the face's swept plane: m/|m| and (d - (n.tau)(tau.p))/|m| of its face.
    const int face = tube.faces(i);
    ASSERT_GE(face, 0);
    ASSERT_LT(face, polyhedron.faceCount());
    EXPECT_TRUE(faces.insert(face).second) << "face " << face << " used twice";
    const Eigen::Vector3d n = polyhedron.normal(face);
    const Eigen::Vector3d m = n - n.dot(tau) * tau;
    EXPECT_LT((row - m / m.norm()).norm(), 1e-14);
    const double b = (polyhedron.offset(face) - n.dot(tau) * tau.dot(tube.point)) / m.norm();
    EXPECT_NEAR(tube.b(i), b, tol);
    // Vertices: on the plane, matching their 2-D coordinates, row i tight at i and i+1.
    const Eigen::Vector3d v = tube.vertices.row(i).transpose();
    EXPECT_NEAR(tau.dot(v - tube.point), 0.0, tol);
    const Eigen::Vector3d from2 =
        tube.point + tube.vertices2(i, 0) * tube.e1 + tube.vertices2(i, 1) * tube.e2;
    EXPECT_LT((v - from2).norm(), tol);
    EXPECT_NEAR(row.dot(v), tube.b(i), tol);
    EXPECT_NEAR(row.dot(tube.vertices.row(next).transpose()), tube.b(i), tol);
    for (int j = 0; j < k; ++j) {
      EXPECT_LE(tube.C.row(j).dot(v), tube.b(j) + tol);
    }
    EXPECT_LE(polyhedron.signedDistance(v), tol);
    twiceArea += tube.vertices2(i, 0) * tube.vertices2(next, 1) -
                 tube.vertices2(i, 1) * tube.vertices2(next, 0);
  }
  EXPECT_GT(tube.area, 0.0);
  EXPECT_NEAR(tube.area, 0.5 * twiceArea, 1e-15 * (1.0 + tube.area));
}

// Every expected vertex matches exactly one tube vertex.
void expectVertices(const PolygonTube& tube, const std::vector<Eigen::Vector3d>& expected,
                    double tol = 1e-12) {
  ASSERT_EQ(tube.vertexCount(), static_cast<int>(expected.size()));
  for (const Eigen::Vector3d& e : expected) {
    int matches = 0;
    for (int i = 0; i < tube.vertexCount(); ++i) {
      matches += (tube.vertices.row(i).transpose() - e).norm() < tol ? 1 : 0;
    }
    EXPECT_EQ(matches, 1) << "vertex " << e.transpose();
  }
}

std::set<int> faceSet(const PolygonTube& tube) {
  std::set<int> faces;
  for (int i = 0; i < tube.rowCount(); ++i) {
    faces.insert(tube.faces(i));
  }
  return faces;
}

const Eigen::Vector3d kCentre(0.5, 0.5, 0.5);

TEST(PolygonTubeCube, AxisSliceIsTheUnitSquare) {
  const Polyhedron cube = unitCube();
  PolygonTube tube;
  ASSERT_EQ(buildTube(cube, kCentre, Eigen::Vector3d(1, 0, 0), tube), TubeStatus::ok);
  expectConsistent(tube, cube);
  EXPECT_NEAR(tube.area, 1.0, 1e-12);
  expectVertices(tube, {{0.5, 0, 0}, {0.5, 1, 0}, {0.5, 1, 1}, {0.5, 0, 1}});
  EXPECT_EQ(faceSet(tube), (std::set<int>{2, 3, 4, 5}));
  EXPECT_NEAR(tube.signed_distance, -0.5, 1e-15);
  EXPECT_EQ(tube.polyhedron, -1);
  // Basis convention: least aligned axis is y (tie with z goes to the lower index),
  // e1 = x cross y = z, e2 = tau cross e1 = -y.
  EXPECT_LT((tube.e1 - Eigen::Vector3d(0, 0, 1)).norm(), 1e-15);
  EXPECT_LT((tube.e2 - Eigen::Vector3d(0, -1, 0)).norm(), 1e-15);
  // The rows are y >= 0, y <= 1, z >= 0, z <= 1.
  for (int i = 0; i < 4; ++i) {
    const int face = tube.faces(i);
    EXPECT_LT((tube.C.row(i).transpose() - cube.normal(face)).norm(), 1e-15);
    EXPECT_NEAR(tube.b(i), cube.offset(face), 1e-15);
  }
}

TEST(PolygonTubeCube, FaceDiagonalSliceIsARectangleOfAreaSqrt2) {
  const Polyhedron cube = unitCube();
  PolygonTube tube;
  const Eigen::Vector3d tau = Eigen::Vector3d(1, 1, 0) / std::sqrt(2.0);
  ASSERT_EQ(buildTube(cube, kCentre, tau, tube), TubeStatus::ok);
  expectConsistent(tube, cube);
  EXPECT_NEAR(tube.area, std::sqrt(2.0), 1e-12);
  expectVertices(tube, {{0, 1, 0}, {1, 0, 0}, {1, 0, 1}, {0, 1, 1}});
  // On the plane x + y = 1 the faces x >= 0 and y <= 1 are the same line, as are x <= 1 and
  // y >= 0: exactly one of each pair survives.
  ASSERT_EQ(tube.rowCount(), 4);
  const std::set<int> faces = faceSet(tube);
  EXPECT_EQ(faces.count(0) + faces.count(3), 1u);
  EXPECT_EQ(faces.count(1) + faces.count(2), 1u);
  EXPECT_EQ(faces.count(4), 1u);
  EXPECT_EQ(faces.count(5), 1u);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d row = tube.C.row(i).transpose();
    if (std::abs(row.z()) > 0.5) {
      EXPECT_NEAR(tube.b(i), row.z() > 0 ? 1.0 : 0.0, 1e-15);
    } else {
      // |x - y| <= 1 written with unit rows.
      EXPECT_NEAR(std::abs(row.x()), 1.0 / std::sqrt(2.0), 1e-15);
      EXPECT_NEAR(row.x(), -row.y(), 1e-15);
      EXPECT_NEAR(tube.b(i), 1.0 / std::sqrt(2.0), 1e-15);
    }
  }
}

TEST(PolygonTubeCube, MainDiagonalSliceIsTheRegularHexagon) {
  const Polyhedron cube = unitCube();
  PolygonTube tube;
  ASSERT_EQ(buildTube(cube, kCentre, Eigen::Vector3d(2, 2, 2), tube), TubeStatus::ok);
  expectConsistent(tube, cube);
  EXPECT_NEAR(tube.area, 3.0 * std::sqrt(3.0) / 4.0, 1e-12);
  expectVertices(tube,
                 {{1, 0.5, 0}, {1, 0, 0.5}, {0.5, 1, 0}, {0, 1, 0.5}, {0.5, 0, 1}, {0, 0.5, 1}});
  EXPECT_EQ(faceSet(tube), (std::set<int>{0, 1, 2, 3, 4, 5}));
  // Regular: all sides sqrt(1/2), all vertices at distance sqrt(1/2) from the centre.
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d v = tube.vertices.row(i).transpose();
    const Eigen::Vector3d w = tube.vertices.row((i + 1) % 6).transpose();
    EXPECT_NEAR((v - w).norm(), std::sqrt(0.5), 1e-15);
    EXPECT_NEAR((v - kCentre).norm(), std::sqrt(0.5), 1e-15);
  }
}

TEST(PolygonTubeCube, PlaneThroughThreeVerticesIsATriangleWithoutTouchingFaces) {
  // x + y + z = 1 meets the cube in the triangle (1,0,0), (0,1,0), (0,0,1); the faces
  // x <= 1, y <= 1, z <= 1 touch it at one vertex each and give no row.
  const Polyhedron cube = unitCube();
  PolygonTube tube;
  const Eigen::Vector3d p = Eigen::Vector3d::Constant(1.0 / 3.0);
  ASSERT_EQ(buildTube(cube, p, Eigen::Vector3d(1, 1, 1), tube), TubeStatus::ok);
  expectConsistent(tube, cube);
  EXPECT_NEAR(tube.area, std::sqrt(3.0) / 2.0, 1e-12);
  expectVertices(tube, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
  EXPECT_EQ(faceSet(tube), (std::set<int>{0, 2, 4}));
}

TEST(PolygonTubeCube, OctahedronEquatorHasDuplicateLines) {
  // |x| + |y| + |z| <= 1 at z = 0: each edge of the square |x| + |y| <= 1 lies on two faces.
  Polyhedron::Normals normals(8, 3);
  Eigen::VectorXd offsets = Eigen::VectorXd::Ones(8);
  for (int k = 0; k < 8; ++k) {
    normals.row(k) << ((k & 1) ? -1.0 : 1.0), ((k & 2) ? -1.0 : 1.0), ((k & 4) ? -1.0 : 1.0);
  }
  const Polyhedron octahedron(normals, offsets);
  PolygonTube tube;
  ASSERT_EQ(buildTube(octahedron, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 1), tube),
            TubeStatus::ok);
  expectConsistent(tube, octahedron);
  EXPECT_NEAR(tube.area, 2.0, 1e-12);
  expectVertices(tube, {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}});
  // The pairs k and k + 4 coincide on the plane; the tie-break keeps the lower index.
  EXPECT_EQ(faceSet(tube), (std::set<int>{0, 1, 2, 3}));
}

TEST(PolygonTubeCube, RepeatedFacesGiveOneRow) {
  const Polyhedron cube = withExtraFaces(unitCube(), {{0, 1, 0}, {0, 2, 0}}, {1.0, 2.0});
  PolygonTube tube;
  ASSERT_EQ(buildTube(cube, kCentre, Eigen::Vector3d(1, 0, 0), tube), TubeStatus::ok);
  expectConsistent(tube, cube);
  EXPECT_NEAR(tube.area, 1.0, 1e-12);
  EXPECT_EQ(faceSet(tube), (std::set<int>{2, 3, 4, 5}));
}

TEST(PolygonTubeCube, TranslatedRotatedCubeKeepsItsCrossSection) {
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Eigen::Vector3d centre(1e3, -2e3, 5e2);
  const Polyhedron unit = makeBox(Eigen::Vector3d::Constant(-0.5), Eigen::Vector3d::Constant(0.5));
  Polyhedron::Normals normals = unit.normals() * rotation.transpose();
  Eigen::VectorXd offsets = unit.offsets() + normals * centre;
  const Polyhedron cube(normals, offsets);
  PolygonTube tube;
  const Eigen::Vector3d p = centre + rotation * Eigen::Vector3d(0.1, -0.2, 0.3);
  ASSERT_EQ(buildTube(cube, p, rotation * Eigen::Vector3d(0, 0, 1), tube), TubeStatus::ok);
  // Coordinates near 2e3: a few ulps there are ~1e-12, offsets b carry |p| ~ 2e3.
  expectConsistent(tube, cube, 1e-10);
  EXPECT_NEAR(tube.area, 1.0, 1e-10);
  EXPECT_EQ(faceSet(tube), (std::set<int>{0, 1, 2, 3}));
}

// --- degenerate cases ---------------------------------------------------------------------

TEST(PolygonTubeDegenerate, TangentAlongAFaceNormalAnyLengthAndSign) {
  const Polyhedron cube = unitCube();
  for (const Eigen::Vector3d& tau :
       {Eigen::Vector3d(-3, 0, 0), Eigen::Vector3d(1e-200, 0, 0), Eigen::Vector3d(1e200, 0, 0)}) {
    PolygonTube tube;
    ASSERT_EQ(buildTube(cube, kCentre, tau, tube), TubeStatus::ok) << tau.transpose();
    expectConsistent(tube, cube);
    EXPECT_NEAR(tube.area, 1.0, 1e-12);
    EXPECT_EQ(faceSet(tube), (std::set<int>{2, 3, 4, 5}));
    EXPECT_NEAR(std::abs(tube.tangent.x()), 1.0, 1e-15);
  }
}

TEST(PolygonTubeDegenerate, TangentNearlyAlongAFaceNormal) {
  const Polyhedron cube = unitCube();
  // |m| of the x faces is 1e-13: below parallel_tolerance, dropped without dividing.
  PolygonTube tube;
  ASSERT_EQ(buildTube(cube, kCentre, Eigen::Vector3d(1, 1e-13, 0), tube), TubeStatus::ok);
  expectConsistent(tube, cube);
  EXPECT_NEAR(tube.area, 1.0, 1e-12);
  EXPECT_EQ(faceSet(tube), (std::set<int>{2, 3, 4, 5}));
  // |m| = 1e-6 is above it: those faces' lines lie ~5e5 m away and are redundant; the slice
  // is the 1 x sqrt(1 + 1e-12) parallelogram.
  ASSERT_EQ(buildTube(cube, kCentre, Eigen::Vector3d(1, 1e-6, 0), tube), TubeStatus::ok);
  expectConsistent(tube, cube);
  EXPECT_NEAR(tube.area, std::sqrt(1.0 + 1e-12), 1e-13);
  EXPECT_EQ(faceSet(tube), (std::set<int>{2, 3, 4, 5}));
}

TEST(PolygonTubeDegenerate, NearlyCoincidentFaces) {
  const Polyhedron cube = unitCube();
  PolygonTube tube;
  // A face 1e-10 rad from y <= 1 and 1e-12 m inside it: within parallel_tolerance the two
  // lines are parallel and only the tighter one (the new face, 6) is kept.
  const Polyhedron twin = withExtraFaces(cube, {{0, 1, 1e-10}}, {1.0 - 1e-12});
  ASSERT_EQ(buildTube(twin, kCentre, Eigen::Vector3d(1, 0, 0), tube), TubeStatus::ok);
  expectConsistent(tube, twin);
  // The new face is the tighter one over the whole square: a trapezoid.
  EXPECT_NEAR(tube.area, 1.0 - 1e-12 - 0.5e-10, 1e-14);
  EXPECT_EQ(faceSet(tube), (std::set<int>{2, 4, 5, 6}));
  // Tilted by 1e-7 rad and crossing y = 1 at z = 0.5: above the tolerance, both lines are
  // edges and cut a sliver of area 0.5 * 0.5 * 0.5e-7 off the square. The crossing of two
  // lines 1e-7 rad apart is determined to ~1e-16 / 1e-7 along them.
  const double tilt = 1e-7;
  const Polyhedron tilted = withExtraFaces(cube, {{0, 1, tilt}}, {1.0 + 0.5 * tilt});
  ASSERT_EQ(buildTube(tilted, kCentre, Eigen::Vector3d(1, 0, 0), tube), TubeStatus::ok);
  expectConsistent(tube, tilted, 1e-12);
  EXPECT_NEAR(tube.area, 1.0 - 0.125 * tilt, 1e-14);
  EXPECT_EQ(faceSet(tube), (std::set<int>{2, 3, 4, 5, 6}));
  expectVertices(
      tube, {{0.5, 0, 0}, {0.5, 1, 0}, {0.5, 1, 0.5}, {0.5, 1 - 0.5 * tilt, 1}, {0.5, 0, 1}}, 1e-8);
}

TEST(PolygonTubeDegenerate, PointOnAFaceGivesAZeroSlackRow) {
  const Polyhedron cube = unitCube();
  const Eigen::Vector3d p(1, 0.5, 0.5);
  PolygonTube tube;
  ASSERT_EQ(buildTube(cube, p, Eigen::Vector3d(0, 1, 0), tube), TubeStatus::ok);
  expectConsistent(tube, cube);
  EXPECT_NEAR(tube.area, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(tube.signed_distance, 0.0);
  int tight = 0;
  for (int i = 0; i < tube.rowCount(); ++i) {
    const double slack = tube.b(i) - tube.C.row(i).dot(p);
    if (tube.faces(i) == 1) {
      EXPECT_NEAR(slack, 0.0, 1e-15);
      ++tight;
    } else {
      EXPECT_GT(slack, 0.4);
    }
  }
  EXPECT_EQ(tight, 1);
}

TEST(PolygonTubeDegenerate, PointWithin1e12OfAFace) {
  const Polyhedron cube = unitCube();
  for (const double offset : {1e-12, -1e-12}) {
    const Eigen::Vector3d p(1 + offset, 0.5, 0.5);
    PolygonTube tube;
    ASSERT_EQ(buildTube(cube, p, Eigen::Vector3d(0, 1, 0), tube), TubeStatus::ok) << offset;
    expectConsistent(tube, cube);
    EXPECT_NEAR(tube.area, 1.0, 1e-12);
    EXPECT_NEAR(tube.signed_distance, offset, 1e-15);
    for (int i = 0; i < tube.rowCount(); ++i) {
      if (tube.faces(i) == 1) {
        EXPECT_NEAR(tube.b(i) - tube.C.row(i).dot(p), -offset, 1e-15);
      }
    }
  }
}

TEST(PolygonTubeDegenerate, PlaneIsAFaceOfThePolyhedron) {
  // p on the face x = 1 with tau = x: the normal plane is that face; its slice is the face.
  const Polyhedron cube = unitCube();
  PolygonTube tube;
  ASSERT_EQ(buildTube(cube, Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, 0, 0), tube),
            TubeStatus::ok);
  expectConsistent(tube, cube);
  EXPECT_NEAR(tube.area, 1.0, 1e-12);
  expectVertices(tube, {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}});
}

TEST(PolygonTubeDegenerate, PlaneTouchingOnlyAnEdgeOrAVertexIsEmpty) {
  const Polyhedron cube = unitCube();
  PolygonTube tube;
  EXPECT_EQ(buildTube(cube, Eigen::Vector3d(1, 1, 0.5), Eigen::Vector3d(1, 1, 0), tube),
            TubeStatus::empty_slice);
  EXPECT_FALSE(tube.hasRows());
  EXPECT_EQ(tube.area, 0.0);
  EXPECT_EQ(buildTube(cube, Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, 1, 1), tube),
            TubeStatus::empty_slice);
  EXPECT_FALSE(tube.hasRows());
}

TEST(PolygonTubeDegenerate, PointOutside) {
  const Polyhedron cube = unitCube();
  PolygonTube tube;
  // Beyond the tolerance: outside, but the plane y = 0.5 still cuts the cube, so the rows of
  // that slice are returned for use as a fallback.
  ASSERT_EQ(buildTube(cube, Eigen::Vector3d(2, 0.5, 0.5), Eigen::Vector3d(0, 1, 0), tube),
            TubeStatus::outside);
  EXPECT_NEAR(tube.signed_distance, 1.0, 1e-15);
  ASSERT_TRUE(tube.hasRows());
  expectConsistent(tube, cube);
  EXPECT_NEAR(tube.area, 1.0, 1e-12);
  // The plane x = 2 misses the cube: the x faces are parallel to it and infeasible.
  EXPECT_EQ(buildTube(cube, Eigen::Vector3d(2, 0.5, 0.5), Eigen::Vector3d(1, 0, 0), tube),
            TubeStatus::outside);
  EXPECT_FALSE(tube.hasRows());
  // Just beyond the tolerance.
  EXPECT_EQ(buildTube(cube, Eigen::Vector3d(1 + 1e-6, 0.5, 0.5), Eigen::Vector3d(0, 1, 0), tube),
            TubeStatus::outside);
  // A plane that misses the cube through faces that are not parallel to it.
  EXPECT_EQ(buildTube(cube, Eigen::Vector3d(2, 2, 2), Eigen::Vector3d(1, 1, 1), tube),
            TubeStatus::outside);
  EXPECT_FALSE(tube.hasRows());
}

TEST(PolygonTubeDegenerate, UnboundedSlices) {
  // The square prism 0 <= y, z <= 1, infinite along x.
  const Polyhedron full = unitCube();
  Polyhedron::Normals normals = full.normals().bottomRows(4);
  Eigen::VectorXd offsets = full.offsets().tail(4);
  const Polyhedron prism(normals, offsets);
  PolygonTube tube;
  EXPECT_EQ(buildTube(prism, kCentre, Eigen::Vector3d(0, 1, 0), tube), TubeStatus::unbounded_slice);
  EXPECT_FALSE(tube.hasRows());
  // Across the prism the slice is bounded.
  ASSERT_EQ(buildTube(prism, kCentre, Eigen::Vector3d(1, 0, 0), tube), TubeStatus::ok);
  EXPECT_NEAR(tube.area, 1.0, 1e-12);
  ASSERT_EQ(buildTube(prism, kCentre, Eigen::Vector3d(1, 1, 0), tube), TubeStatus::ok);
  EXPECT_NEAR(tube.area, std::sqrt(2.0), 1e-12);
  // No faces at all: the whole plane.
  EXPECT_EQ(buildTube(Polyhedron(), kCentre, Eigen::Vector3d(1, 0, 0), tube),
            TubeStatus::unbounded_slice);
}

TEST(PolygonTubeDegenerate, BadInputs) {
  const Polyhedron cube = unitCube();
  PolygonTube tube;
  EXPECT_EQ(buildTube(cube, kCentre, Eigen::Vector3d::Zero(), tube), TubeStatus::zero_tangent);
  EXPECT_FALSE(tube.hasRows());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(buildTube(cube, Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d(1, 0, 0), tube),
            TubeStatus::non_finite_input);
  EXPECT_EQ(buildTube(cube, kCentre, Eigen::Vector3d(inf, 0, 0), tube),
            TubeStatus::non_finite_input);
  TubeSettings settings;
  settings.edge_tolerance = -1.0;
  EXPECT_EQ(buildTube(cube, kCentre, Eigen::Vector3d(1, 0, 0), tube, settings),
            TubeStatus::invalid_settings);
}

TEST(PolygonTubeDegenerate, Capacity) {
  const Polyhedron cube = unitCube();
  // Padding faces far outside: harmless but counted.
  const auto padded = [&](int faces) {
    std::vector<Eigen::Vector3d> normals;
    std::vector<double> offsets;
    for (int k = 6; k < faces; ++k) {
      const double angle = 0.1 * k;
      normals.emplace_back(std::cos(angle), std::sin(angle), 0.3);
      offsets.push_back(100.0);
    }
    return withExtraFaces(cube, normals, offsets);
  };
  PolygonTube tube;
  const Polyhedron full = padded(PolygonTube::kMaxFaces);
  ASSERT_EQ(full.faceCount(), 64);
  ASSERT_EQ(buildTube(full, kCentre, Eigen::Vector3d(1, 0, 0), tube), TubeStatus::ok);
  EXPECT_NEAR(tube.area, 1.0, 1e-12);
  const Polyhedron over = padded(PolygonTube::kMaxFaces + 1);
  EXPECT_EQ(buildTube(over, kCentre, Eigen::Vector3d(1, 0, 0), tube), TubeStatus::too_many_faces);
  EXPECT_FALSE(tube.hasRows());
  EXPECT_EQ(buildTube(Corridor({cube, over}), kCentre, Eigen::Vector3d(1, 0, 0), tube),
            TubeStatus::too_many_faces);
}

TEST(PolygonTubeDegenerate, ReusedOutputShrinksAndResultsAreBitwiseRepeatable) {
  const Polyhedron cube = unitCube();
  PolygonTube first;
  PolygonTube second;
  const Eigen::Vector3d tau(0.3, -0.7, 0.2);
  const Eigen::Vector3d p(0.4, 0.55, 0.6);
  ASSERT_EQ(buildTube(cube, p, tau, first), TubeStatus::ok);
  ASSERT_EQ(buildTube(cube, kCentre, Eigen::Vector3d(1, 1, 1), second), TubeStatus::ok);
  ASSERT_EQ(second.rowCount(), 6);
  ASSERT_EQ(buildTube(cube, p, tau, second), TubeStatus::ok);
  ASSERT_EQ(second.rowCount(), first.rowCount());
  for (int i = 0; i < first.rowCount(); ++i) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(first.C(i, c), second.C(i, c));
      EXPECT_EQ(first.vertices(i, c), second.vertices(i, c));
    }
    EXPECT_EQ(first.b(i), second.b(i));
    EXPECT_EQ(first.faces(i), second.faces(i));
  }
  EXPECT_EQ(first.area, second.area);
}

TEST(PolygonTubeStatus, MessagesAreDistinct) {
  std::set<std::string> messages;
  for (const TubeStatus status :
       {TubeStatus::ok, TubeStatus::outside, TubeStatus::empty_slice, TubeStatus::unbounded_slice,
        TubeStatus::zero_tangent, TubeStatus::non_finite_input, TubeStatus::too_many_faces,
        TubeStatus::empty_corridor, TubeStatus::invalid_settings}) {
    const char* message = toString(status);
    ASSERT_NE(message, nullptr);
    EXPECT_GT(std::strlen(message), 1u);
    messages.insert(message);
  }
  EXPECT_EQ(messages.size(), 9u);
}

TEST(PolygonTubeSettings, ValidateNamesTheField) {
  EXPECT_NO_THROW(TubeSettings().validate());
  const auto message = [](const TubeSettings& settings) {
    try {
      settings.validate();
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(settings.invalidField(), nullptr);
      return std::string(error.what());
    }
    return std::string("no throw");
  };
  TubeSettings settings;
  settings.containment_tolerance = -1e-3;
  EXPECT_NE(message(settings).find("containment_tolerance"), std::string::npos);
  settings = TubeSettings();
  settings.parallel_tolerance = 1.0;
  EXPECT_NE(message(settings).find("parallel_tolerance"), std::string::npos);
  settings = TubeSettings();
  settings.edge_tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(settings).find("edge_tolerance"), std::string::npos);
  settings = TubeSettings();
  settings.window = -1;
  EXPECT_NE(message(settings).find("window"), std::string::npos);
}

// --- corridor -----------------------------------------------------------------------------

// Boxes [i, i + 1.5] x [-w_i, w_i]^2: consecutive ones overlap on x in [i + 1, i + 1.5], and
// the half-widths cycle so that neighbours have different slice areas.
std::vector<Polyhedron> chain(int count) {
  std::vector<Polyhedron> boxes;
  for (int i = 0; i < count; ++i) {
    const double w = 1.0 + 0.25 * (i % 3);
    boxes.push_back(makeBox(Eigen::Vector3d(i, -w, -w), Eigen::Vector3d(i + 1.5, w, w)));
  }
  return boxes;
}

// The paper's rule by brute force: largest slice area among the containing polyhedra.
int bestByBruteForce(const Corridor& corridor, const Eigen::Vector3d& p,
                     const Eigen::Vector3d& tau) {
  int best = -1;
  double bestArea = -1.0;
  for (std::size_t i = 0; i < corridor.size(); ++i) {
    PolygonTube tube;
    if (buildTube(corridor.polyhedron(i), p, tau, tube) == TubeStatus::ok && tube.area > bestArea) {
      bestArea = tube.area;
      best = static_cast<int>(i);
    }
  }
  return best;
}

TEST(PolygonTubeCorridor, LargestAreaAmongContainingPolyhedra) {
  const Corridor corridor(chain(30));
  PolygonTube tube;
  const Eigen::Vector3d tau(1, 0.2, -0.1);
  for (int i = 0; i < 29; ++i) {
    // In the overlap of boxes i and i + 1, and inside box i only.
    for (const double x : {i + 1.2, i + 0.5}) {
      const Eigen::Vector3d p(x, 0.1, -0.2);
      const int expected = bestByBruteForce(corridor, p, tau);
      ASSERT_GE(expected, 0);
      for (const int hint : {kNoTubeHint, i, i + 1, -7, 100}) {
        ASSERT_EQ(buildTube(corridor, p, tau, tube, TubeSettings(), hint), TubeStatus::ok);
        EXPECT_EQ(tube.polyhedron, expected) << "x " << x << " hint " << hint;
        PolygonTube alone;
        buildTube(corridor.polyhedron(static_cast<std::size_t>(expected)), p, tau, alone);
        EXPECT_EQ(tube.area, alone.area);
        EXPECT_EQ(tube.rowCount(), alone.rowCount());
      }
    }
  }
  // Explicitly: at x = 1.2 boxes 0 (half-width 1) and 1 (1.25) contain p; box 1 is larger.
  ASSERT_EQ(buildTube(corridor, Eigen::Vector3d(1.2, 0, 0), Eigen::Vector3d(1, 0, 0), tube),
            TubeStatus::ok);
  EXPECT_EQ(tube.polyhedron, 1);
  EXPECT_NEAR(tube.area, 2.5 * 2.5, 1e-12);
}

TEST(PolygonTubeCorridor, HintWindowPrefersLocalPolyhedra) {
  // Box 25 is a big box that also contains the start of the chain (the corridor passing near
  // itself); it has the largest slice there.
  std::vector<Polyhedron> boxes = chain(30);
  boxes[25] = makeBox(Eigen::Vector3d(-1, -5, -5), Eigen::Vector3d(4, 5, 5));
  const Corridor corridor(boxes);
  const Eigen::Vector3d p(0.5, 0, 0);
  const Eigen::Vector3d tau(1, 0, 0);
  PolygonTube tube;
  ASSERT_EQ(buildTube(corridor, p, tau, tube), TubeStatus::ok);
  EXPECT_EQ(tube.polyhedron, 25);
  EXPECT_NEAR(tube.area, 100.0, 1e-12);
  ASSERT_EQ(buildTube(corridor, p, tau, tube, TubeSettings(), 1), TubeStatus::ok);
  EXPECT_EQ(tube.polyhedron, 0);
  EXPECT_NEAR(tube.area, 4.0, 1e-12);
  // Hint 29 with window 1: without wrapping the window (28, 29) holds nothing containing p
  // and the search falls back to all; with wrapping it reaches box 0.
  TubeSettings settings;
  settings.window = 1;
  ASSERT_EQ(buildTube(corridor, p, tau, tube, settings, 29), TubeStatus::ok);
  EXPECT_EQ(tube.polyhedron, 25);
  settings.wrap_window = true;
  ASSERT_EQ(buildTube(corridor, p, tau, tube, settings, 29), TubeStatus::ok);
  EXPECT_EQ(tube.polyhedron, 0);
  // A window covering the whole corridor applies the global rule.
  settings.window = 20;
  ASSERT_EQ(buildTube(corridor, p, tau, tube, settings, 29), TubeStatus::ok);
  EXPECT_EQ(tube.polyhedron, 25);
}

TEST(PolygonTubeCorridor, OutsideEveryPolyhedron) {
  const Corridor corridor(chain(30));
  PolygonTube tube;
  // 1 m before box 0 (signed distance 1; box 1 is at 2).
  const Eigen::Vector3d p(-1, 0, 0);
  ASSERT_EQ(buildTube(corridor, p, Eigen::Vector3d(0, 1, 0), tube), TubeStatus::outside);
  EXPECT_EQ(tube.polyhedron, 0);
  EXPECT_NEAR(tube.signed_distance, 1.0, 1e-15);
  // The plane y = 0 still cuts box 0: its 1.5 x 2 rectangle is the fallback.
  ASSERT_TRUE(tube.hasRows());
  EXPECT_NEAR(tube.area, 3.0, 1e-12);
  // The plane x = -1 misses box 0: nearest found, but no rows.
  ASSERT_EQ(buildTube(corridor, p, Eigen::Vector3d(1, 0, 0), tube, TubeSettings(), 3),
            TubeStatus::outside);
  EXPECT_EQ(tube.polyhedron, 0);
  EXPECT_FALSE(tube.hasRows());
  TubeSettings settings;
  settings.fallback_to_nearest = false;
  ASSERT_EQ(buildTube(corridor, p, Eigen::Vector3d(0, 1, 0), tube, settings), TubeStatus::outside);
  EXPECT_EQ(tube.polyhedron, 0);
  EXPECT_NEAR(tube.signed_distance, 1.0, 1e-15);
  EXPECT_FALSE(tube.hasRows());
}

TEST(PolygonTubeCorridor, EmptyAndBadInput) {
  PolygonTube tube;
  EXPECT_EQ(buildTube(Corridor(), kCentre, Eigen::Vector3d(1, 0, 0), tube),
            TubeStatus::empty_corridor);
  const Corridor corridor(chain(3));
  EXPECT_EQ(buildTube(corridor, kCentre, Eigen::Vector3d::Zero(), tube), TubeStatus::zero_tangent);
  EXPECT_EQ(tube.polyhedron, -1);
}

TEST(PolygonTubeCorridor, OnlyDegenerateSlicesReportTheFirst) {
  const Corridor corridor({makeBox(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)),
                           makeBox(Eigen::Vector3d(0.5, 0.5, 0), Eigen::Vector3d(2, 2, 1))});
  PolygonTube tube;
  // The plane x + y = 2 through (1, 1, .5) touches box 0 along an edge (a degenerate slice,
  // zero area) and cuts box 1 in a sqrt(2) x 1 rectangle: box 1 wins.
  ASSERT_EQ(buildTube(corridor, Eigen::Vector3d(1, 1, 0.5), Eigen::Vector3d(1, 1, 0), tube),
            TubeStatus::ok);
  EXPECT_EQ(tube.polyhedron, 1);
  EXPECT_NEAR(tube.area, std::sqrt(2.0), 1e-12);
  // The plane x + y = 0 through the far corner of box 0 (only box 0 contains that point).
  EXPECT_EQ(buildTube(corridor, Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(1, 1, 0), tube),
            TubeStatus::empty_slice);
  EXPECT_EQ(tube.polyhedron, 0);
}

}  // namespace
}  // namespace cmpcc
