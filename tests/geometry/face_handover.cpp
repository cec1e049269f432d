// Face-only hand-overs (geometry/face_handover.hpp) and the tube near them: which pairs count,
// the bridge lies in the union and holds the shared face, and next to the shared face the tube
// keeps the margin through the face's interior where the polyhedron's slice cannot.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cmpcc/geometry/face_handover.hpp"
#include "cmpcc/geometry/polygon_tube.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/sim/random.hpp"
#include "support/face_corridors.hpp"

namespace cmpcc {
namespace {

constexpr double kMargin = 0.05;

Polyhedron box(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper) {
  Polyhedron::Normals normals(6, 3);
  Eigen::VectorXd offsets(6);
  normals << -1, 0, 0, 1, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, -1, 0, 0, 1;
  offsets << -lower.x(), upper.x(), -lower.y(), upper.y(), -lower.z(), upper.z();
  return Polyhedron(normals, offsets);
}

struct Uniform {
  sim::GaussianSampler random;
  explicit Uniform(std::uint64_t seed) : random(seed) {}
  double in(double lo, double hi) { return lo + (hi - lo) * random.uniform(); }
};

// Two boxes meeting on x = 0: A = [-2, 0] x [-a, fa1] x [-0.5, 0.5], B = [0, 2] x [fb0, ...]:
// the shared face is y in [fb0, fa1] (width w), z in [-0.5, 0.5].
struct TouchingBoxes {
  Corridor corridor;
  double face_low = 0.0;   // y
  double face_high = 0.0;  // y
};

TouchingBoxes touchingBoxes(std::uint64_t seed, double width) {
  Uniform draw(seed);
  const double face_low = draw.in(-0.3, 0.3);
  const double face_high = face_low + width;
  const double below = draw.in(0.3, 0.8);
  const double above = draw.in(0.3, 0.8);
  TouchingBoxes boxes;
  boxes.face_low = face_low;
  boxes.face_high = face_high;
  boxes.corridor = Corridor({box({-2.0, face_low - below, -0.5}, {0.0, face_high, 0.5}),
                             box({0.0, face_low, -0.5}, {2.0, face_high + above, 0.5})});
  return boxes;
}

TEST(FaceHandover, TouchingBoxesHaveOneBridgeThatLiesInTheirUnionAndHoldsTheFace) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE(seed);
    Uniform draw(seed + 100);
    const TouchingBoxes boxes = touchingBoxes(seed, draw.in(0.02, 0.6));
    const FaceHandovers found = findFaceHandovers(boxes.corridor);
    ASSERT_EQ(found.handovers.size(), 1u);
    const FaceHandover& handover = found.handovers.front();
    EXPECT_EQ(handover.first, 0);
    EXPECT_EQ(handover.second, 1);
    EXPECT_EQ(handover.normal, Eigen::Vector3d::UnitX());
    EXPECT_EQ(handover.offset, 0.0);
    // The bridge is the slab y in the face's range between the end caps: 6 faces, the two
    // walls of A and B that lie outside the face's range being redundant.
    EXPECT_EQ(handover.bridge.faceCount(), 6);
    const Polyhedron& a = boxes.corridor.polyhedron(0);
    const Polyhedron& b = boxes.corridor.polyhedron(1);
    int inside = 0;
    for (int k = 0; k < 2000; ++k) {
      const Eigen::Vector3d p(draw.in(-2.1, 2.1), draw.in(-1.2, 1.5), draw.in(-0.6, 0.6));
      if (!handover.bridge.contains(p)) continue;
      ++inside;
      EXPECT_TRUE(a.contains(p, 1e-12) || b.contains(p, 1e-12));
    }
    EXPECT_GT(inside, 20);
    for (int k = 0; k < 100; ++k) {
      const Eigen::Vector3d on_face(0.0, draw.in(boxes.face_low, boxes.face_high),
                                    draw.in(-0.5, 0.5));
      EXPECT_TRUE(handover.bridge.contains(on_face, 1e-12));
    }
  }
}

TEST(FaceHandover, GeneralPolyhedraTouchingOnTiltedPlanesHaveBridgesInTheirUnion) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE(seed);
    const test::FaceTrack track = test::faceTrack(seed, false);
    const FaceHandovers found = findFaceHandovers(track.corridor);
    ASSERT_EQ(found.handovers.size(), track.faces.size());
    Uniform draw(seed + 200);
    for (std::size_t i = 0; i < found.handovers.size(); ++i) {
      const FaceHandover& handover = found.handovers[i];
      EXPECT_EQ(handover.first, static_cast<int>(i));
      EXPECT_NEAR((handover.normal - track.faces[i].normal).norm(), 0.0, 1e-12);
      const Polyhedron& a = track.corridor.polyhedron(i);
      const Polyhedron& b = track.corridor.polyhedron(i + 1);
      int inside = 0;
      for (int k = 0; k < 4000; ++k) {
        const Eigen::Vector3d p =
            track.faces[i].crossing +
            Eigen::Vector3d(draw.in(-1.5, 1.5), draw.in(-1.0, 1.0), draw.in(-0.6, 0.6));
        if (!handover.bridge.contains(p)) continue;
        ++inside;
        EXPECT_TRUE(a.contains(p, 1e-9) || b.contains(p, 1e-9));
      }
      EXPECT_GT(inside, 20);
      // The crossing lies on the shared face, so in the bridge.
      EXPECT_TRUE(handover.bridge.contains(track.faces[i].crossing, 1e-9));
    }
  }
}

TEST(FaceHandover, OverlapsEdgesCornersAndGapsAreNotFaceHandovers) {
  const Polyhedron a = box({-2, -0.5, -0.5}, {0, 0.5, 0.5});
  // Overlapping by 1 cm: the planner's kind of corridor.
  EXPECT_TRUE(findFaceHandovers(Corridor({a, box({-0.01, -0.5, -0.5}, {2, 0.5, 0.5})})).empty());
  // A 1 mm gap.
  EXPECT_TRUE(findFaceHandovers(Corridor({a, box({0.001, -0.5, -0.5}, {2, 0.5, 0.5})})).empty());
  // Touching along an edge only (the faces on x = 0 share the segment y = 0.5).
  EXPECT_TRUE(findFaceHandovers(Corridor({a, box({0, 0.5, -0.5}, {2, 1.5, 0.5})})).empty());
  // A face narrower than the smallest face radius (2 x 1e-4 m): 5e-5 m wide.
  EXPECT_TRUE(findFaceHandovers(Corridor({a, box({0, 0.49995, -0.5}, {2, 1.5, 0.5})})).empty());
  // Rounding-sized gaps and overlaps still touch.
  EXPECT_EQ(
      findFaceHandovers(Corridor({a, box({1e-7, -0.5, -0.5}, {2, 0.5, 0.5})})).handovers.size(),
      1u);
  // A chain of three: two hand-overs; the last does not touch the first (no third).
  const Corridor chain({a, box({0, -0.5, -0.5}, {2, 0.5, 0.5}), box({2, 0, -0.5}, {4, 1, 0.5})});
  const FaceHandovers found = findFaceHandovers(chain);
  ASSERT_EQ(found.handovers.size(), 2u);
  EXPECT_EQ(found.handovers[1].first, 1);
  EXPECT_EQ(found.handovers[1].second, 2);
  // A ring of three whose last touches the first: the closing pair counts.
  const Corridor ring(
      {box({0, 0, 0}, {1, 1, 1}), box({1, 0, 0}, {2, 1, 1}), box({-1, 0, 0}, {0, 1, 1})});
  const FaceHandovers closing = findFaceHandovers(ring);
  ASSERT_EQ(closing.handovers.size(), 2u);
  EXPECT_EQ(closing.handovers[1].first, 2);
  EXPECT_EQ(closing.handovers[1].second, 0);
  // The built-in corridors overlap everywhere.
  EXPECT_TRUE(findFaceHandovers(scenario::figureEightCorridor()).empty());
}

// Room the tube leaves p: distance to its nearest edge, at most the margin.
double roomAt(const PolygonTube& tube) {
  double room = kMargin;
  for (int row = 0; row < tube.rowCount(); ++row) {
    room = std::min(room, tube.b(row) - tube.C.row(row).dot(tube.point));
  }
  return room;
}

// The mechanism. A point on the face's middle line (the face at least 2 margins + 2 cm wide)
// near the shared plane, and a tangent 20-60 degrees off the plane's normal: the normal plane
// meets the shared plane |x| / sin(angle) < 0.9 margin from p, so the chosen polyhedron's slice
// ends there and leaves p less than the margin, while the union leaves it the full margin (the
// slab over the face is inside it). With the bridge the tube
// leaves p the full margin; switched off it does not.
TEST(FaceHandover, NextToTheSharedFaceTheTubeKeepsTheMarginThroughTheFace) {
  TubeSettings off;
  off.face_handovers = false;
  int cases = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    SCOPED_TRACE(seed);
    Uniform draw(seed + 300);
    const TouchingBoxes boxes = touchingBoxes(seed, draw.in(2.0 * kMargin + 0.02, 0.5));
    const FaceHandovers handovers = findFaceHandovers(boxes.corridor);
    const double angle = draw.in(20.0, 60.0) * M_PI / 180.0;
    const double side = draw.random.uniform() < 0.5 ? -1.0 : 1.0;
    const Eigen::Vector3d tangent(std::cos(angle), side * std::sin(angle), 0.0);
    const Eigen::Vector3d p(draw.in(-0.9, 0.9) * kMargin * std::sin(angle),
                            0.5 * (boxes.face_low + boxes.face_high),
                            draw.in(-0.3, 0.3) * (0.5 - kMargin));
    PolygonTube with;
    PolygonTube without;
    const int hint = p.x() < 0.0 ? 0 : 1;
    buildTube(boxes.corridor, handovers, p, tangent, with, TubeSettings(), hint, kMargin);
    buildTube(boxes.corridor, handovers, p, tangent, without, off, hint, kMargin);
    ASSERT_EQ(with.status, TubeStatus::ok);
    ASSERT_EQ(without.status, TubeStatus::ok);
    // The polyhedron's slice ends on the shared plane, |x| / sin(angle) from p in the plane.
    EXPECT_LE(roomAt(without), std::abs(p.x()) / std::sin(angle) + 1e-12);
    EXPECT_LT(roomAt(without), kMargin);
    EXPECT_EQ(with.handover, 0);
    EXPECT_EQ(with.polyhedron, p.x() <= 0.0 ? 0 : 1);
    EXPECT_GE(roomAt(with), kMargin - 1e-12);
    ++cases;
  }
  EXPECT_EQ(cases, 40);
}

// Where the polyhedron's slice already leaves p the full margin (1 m away from the shared
// plane), the bridge changes nothing: the slice is the polyhedron's, bit for bit.
TEST(FaceHandover, AwayFromTheSharedFaceTheTubeIsThePolyhedrons) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE(seed);
    Uniform draw(seed + 400);
    const TouchingBoxes boxes = touchingBoxes(seed, draw.in(0.12, 0.5));
    const FaceHandovers handovers = findFaceHandovers(boxes.corridor);
    const Eigen::Vector3d p(draw.in(-1.2, -0.8), 0.5 * (boxes.face_low + boxes.face_high),
                            draw.in(-0.2, 0.2));
    const Eigen::Vector3d tangent(1.0, draw.in(-0.5, 0.5), draw.in(-0.3, 0.3));
    PolygonTube plain;
    PolygonTube with;
    buildTube(boxes.corridor, p, tangent, plain, TubeSettings(), 0);
    buildTube(boxes.corridor, handovers, p, tangent, with, TubeSettings(), 0, kMargin);
    EXPECT_EQ(with.handover, -1);
    EXPECT_EQ(with.polyhedron, plain.polyhedron);
    EXPECT_EQ(with.C, plain.C);
    EXPECT_EQ(with.b, plain.b);
  }
}

// Corridors with overlaps have no face-only hand-overs: the tube is the plain overload's, bit
// for bit, along the figure-eight.
TEST(FaceHandover, OnCorridorsWithOverlapsTheTubeIsBitForBitThePlainOne) {
  const Corridor corridor = scenario::figureEightCorridor();
  const Trajectory reference = scenario::figureEightReference();
  const FaceHandovers handovers = findFaceHandovers(corridor);
  ASSERT_TRUE(handovers.empty());
  int hint = kNoTubeHint;
  for (double t = reference.startTime(); t < reference.endTime(); t += 0.05) {
    const Eigen::Vector3d p = reference.position(t);
    const Eigen::Vector3d v = reference.velocity(t);
    PolygonTube plain;
    PolygonTube with;
    buildTube(corridor, p, v, plain, TubeSettings(), hint);
    buildTube(corridor, handovers, p, v, with, TubeSettings(), hint, kMargin);
    ASSERT_EQ(with.status, plain.status);
    EXPECT_EQ(with.polyhedron, plain.polyhedron);
    EXPECT_EQ(with.C, plain.C);
    EXPECT_EQ(with.b, plain.b);
    EXPECT_EQ(with.area, plain.area);
    hint = plain.polyhedron;
  }
}

}  // namespace
}  // namespace cmpcc
