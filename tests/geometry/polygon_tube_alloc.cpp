// Polygon tube: no heap allocation on the per-step path.
//
// This executable replaces the global operator new/delete with counting versions and, on glibc
// without sanitizers, also interposes malloc and friends (Eigen allocates through malloc, not
// operator new), then counts allocations made inside buildTube after set-up.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <utility>
#include <vector>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/geometry/polygon_tube.hpp"
#include "cmpcc/geometry/polyhedron.hpp"
#include "support/allocation_counter.hpp"
#include "support/face_corridors.hpp"

namespace cmpcc {
namespace {

// A box [x0, x0 + 1.5] x [-w, w]^2 with its vertical edges chamfered: 10 faces.
Polyhedron chamferedBox(double x0, double w) {
  Polyhedron::Normals normals(10, 3);
  Eigen::VectorXd offsets(10);
  normals << -1, 0, 0, 1, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, -1, 0, 0, 1, 1, 1, 0, 1, -1, 0, -1, 1, 0,
      -1, -1, 0;
  offsets << -x0, x0 + 1.5, w, w, w, w, 0, 0, 0, 0;
  for (int k = 6; k < 10; ++k) {
    const Eigen::Vector3d n = normals.row(k).transpose().normalized();
    normals.row(k) = n.transpose();
    // Through the point (centre-x +- 0.65, +-0.9 w): cuts the vertical edges.
    offsets(k) = n.dot(Eigen::Vector3d(x0 + 0.75 + 0.65 * normals(k, 0) / std::abs(normals(k, 0)),
                                       0.9 * w * normals(k, 1) / std::abs(normals(k, 1)), 0));
  }
  return Polyhedron(normals, offsets);
}

TEST(PolygonTubeAllocation, CounterSeesAllocations) {
  const long before = gAllocations.load();
  std::vector<double>* vector = new std::vector<double>(100, 1.0);
  delete vector;
  EXPECT_GE(gAllocations.load() - before, 2);
#ifdef CMPCC_TEST_COUNTS_MALLOC
  const long beforeEigen = gAllocations.load();
  {
    Eigen::VectorXd dynamic = Eigen::VectorXd::Ones(100);
    EXPECT_EQ(dynamic.sum(), 100.0);
  }
  EXPECT_GE(gAllocations.load() - beforeEigen, 1);
#endif
}

TEST(PolygonTubeAllocation, BuildTubeDoesNotAllocateAfterSetUp) {
  std::vector<Polyhedron> polyhedra;
  for (int i = 0; i < 30; ++i) {
    polyhedra.push_back(chamferedBox(i, 1.0 + 0.25 * (i % 3)));
  }
  const Corridor corridor(polyhedra);
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> tangents;
  for (int k = 0; k < 200; ++k) {
    points.emplace_back(0.15 * k, 0.3 * std::sin(0.1 * k), 0.2 * std::cos(0.07 * k));
    tangents.emplace_back(1.0, 0.4 * std::cos(0.05 * k), 0.3 * std::sin(0.03 * k));
  }
  points.emplace_back(-3.0, 0.0, 0.0);  // outside every polyhedron
  tangents.emplace_back(0.0, 1.0, 0.0);
  points.emplace_back(1.0, 0.0, 0.0);
  tangents.emplace_back(0.0, 0.0, 0.0);  // zero tangent
  TubeSettings noFallback;
  noFallback.fallback_to_nearest = false;
  TubeSettings wrapping;
  wrapping.wrap_window = true;
  const Corridor empty;
  PolygonTube tube;
  long ok = 0;
  long outside = 0;

  const long before = gAllocations.load();
  for (std::size_t k = 0; k < points.size(); ++k) {
    const int hint = static_cast<int>(points[k].x());
    ok += buildTube(corridor, points[k], tangents[k], tube) == TubeStatus::ok;
    ok += buildTube(corridor, points[k], tangents[k], tube, TubeSettings(), hint) == TubeStatus::ok;
    ok += buildTube(corridor, points[k], tangents[k], tube, wrapping, 29 - hint) == TubeStatus::ok;
    outside +=
        buildTube(corridor, points[k], tangents[k], tube, noFallback, hint) == TubeStatus::outside;
    ok += buildTube(corridor.polyhedron(k % 30), points[k], tangents[k], tube) == TubeStatus::ok;
    buildTube(empty, points[k], tangents[k], tube);
  }
  const long allocations = gAllocations.load() - before;

  EXPECT_EQ(allocations, 0);
  // The measured region exercised the intended paths.
  EXPECT_GT(ok, 600);
  EXPECT_EQ(outside, 1);
}

// Corridors with face-only hand-overs: the bridges are found at set-up; slicing them per stage
// does not allocate (boxes and general polyhedra, along the reference across the shared faces).
TEST(PolygonTubeAllocation, BuildTubeWithFaceHandoversDoesNotAllocateAfterSetUp) {
  // Tracks 10 and 17 of the flight test (tests/sim/face_handovers.cpp): crossings near a face's
  // edge, where bridges are chosen.
  for (const auto& [seed, boxes] : {std::pair<std::uint64_t, bool>{6, true}, {9, false}}) {
    const test::FaceTrack track = test::faceTrack(seed, boxes);
    const FaceHandovers handovers = findFaceHandovers(track.corridor);
    ASSERT_FALSE(handovers.empty());
    PolygonTube tube;
    int hint = kNoTubeHint;
    int bridged = 0;
    const long before = gAllocations.load();
    for (double t = 0.0; t < track.reference.endTime(); t += 0.01) {
      const Eigen::Vector3d v = track.reference.velocity(t);
      if (v.norm() < 1e-6) continue;
      buildTube(track.corridor, handovers, track.reference.position(t), v, tube, TubeSettings(),
                hint, 0.05);
      bridged += tube.handover >= 0;
      hint = tube.polyhedron;
    }
    EXPECT_EQ(gAllocations.load() - before, 0);
    // The measured region used bridges.
    EXPECT_GT(bridged, 0);
  }
}

}  // namespace
}  // namespace cmpcc
