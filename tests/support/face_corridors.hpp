#pragma once
// Seeded corridors whose consecutive polyhedra meet face to face without overlap, as
// box-inflation planners hand them over, with a reference that crosses each shared face 0 to
// 10 cm from the face's edge (the union's clearance there is that distance, down to 0).
//
// Three cells along x, stepping up in y from one to the next (a staircase): the reference rises
// monotonically through the cells, so in each cell it only needs the cell's lower wall below its
// entry crossing and its upper wall above its exit crossing; both walls are put right there,
// at the chosen distances from the crossings. Boxes, or general polyhedra: the shared planes
// tilted about the crossing point and the cells' long edges chamfered (kept clear of the
// reference). A draw whose reference leaves its cell is re-drawn (deterministically).
//
//   const cmpcc::test::FaceTrack track = cmpcc::test::faceTrack(seed, /*boxes=*/true);

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/sim/random.hpp"
#include "cmpcc/trajectory/trajectory.hpp"
#include "geometry/test_trajectories.hpp"

namespace cmpcc::test {

struct SharedFace {
  double time = 0.0;           ///< s: when the reference crosses the shared plane
  Eigen::Vector3d crossing;    ///< the reference's point there (m)
  Eigen::Vector3d normal;      ///< unit normal of the shared plane, from cell i to cell i + 1
  double edge_distance = 0.0;  ///< m: in the plane, from the crossing to the face's nearest edge
  double width = 0.0;          ///< m: the face's smaller extent (y or z) in the plane
};

struct FaceTrack {
  Corridor corridor;
  Trajectory reference;
  std::vector<SharedFace> faces;  ///< face i: between polyhedra i and i + 1
};

namespace face_detail {

struct Draw {
  sim::GaussianSampler random;
  explicit Draw(std::uint64_t seed) : random(seed) {}
  double in(double lo, double hi) { return lo + (hi - lo) * random.uniform(); }
};

}  // namespace face_detail

/// Track `seed` (any value): boxes or general polyhedra. Deterministic.
inline FaceTrack faceTrack(std::uint64_t seed, bool boxes) {
  using Eigen::Vector3d;
  constexpr int kCells = 3;
  for (std::uint64_t attempt = 0;; ++attempt) {
    face_detail::Draw draw(sim::deriveSeed(seed, 2 * attempt + (boxes ? 0 : 1)));
    // Waypoints: start at rest, the kCells - 1 crossings, the end at rest.
    std::vector<double> x{0.0};
    for (int i = 0; i < kCells; ++i) x.push_back(x.back() + draw.in(1.8, 2.6));
    const double speed = draw.in(2.0, 3.0);
    std::vector<Vector3d> points;
    std::vector<double> lift{0.0};
    for (int i = 0; i < kCells; ++i) lift.push_back(lift.back() + draw.in(0.3, 0.7));
    const double z0 = 1.0;
    const double climb = draw.in(-0.15, 0.15);  // z drifts a little too
    for (int i = 0; i <= kCells; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      points.emplace_back(x[k], lift[k], z0 + climb * i);
    }
    std::vector<Vector3d> velocities(points.size(), Vector3d::Zero());
    for (int i = 1; i < kCells; ++i) {
      const Vector3d chord =
          points[static_cast<std::size_t>(i) + 1] - points[static_cast<std::size_t>(i) - 1];
      velocities[static_cast<std::size_t>(i)] = speed * chord / chord.x();
    }
    std::vector<PolynomialSegment> segments;
    for (int i = 0; i < kCells; ++i) {
      const std::size_t a = static_cast<std::size_t>(i);
      const double length = points[a + 1].x() - points[a].x();
      // Rest-to-rest ends take twice as long as cruising (half the mean speed).
      const bool end = i == 0 || i == kCells - 1;
      const double duration = (end ? 1.9 : 1.0) * length / speed;
      // Zero accelerations at the joints: C2 throughout.
      segments.push_back(quintic(duration, points[a], velocities[a], Vector3d::Zero(),
                                 points[a + 1], velocities[a + 1], Vector3d::Zero()));
    }
    Trajectory reference(0.0, segments, TrajectoryTopology::open);

    // Shared planes through the crossings; cells between them.
    const int shared = kCells - 1;
    std::vector<Vector3d> normals;
    std::vector<double> low(static_cast<std::size_t>(shared)),
        high(static_cast<std::size_t>(shared));
    std::vector<double> times;
    double t_joint = 0.0;
    for (int i = 0; i < shared; ++i) {
      t_joint += segments[static_cast<std::size_t>(i)].duration;
      times.push_back(t_joint);
      Vector3d n = Vector3d::UnitX();
      if (!boxes) n = Vector3d(1.0, draw.in(-0.35, 0.35), draw.in(-0.25, 0.25)).normalized();
      normals.push_back(n);
      // The face's edge nearest the crossing is 0 .. 10 cm away; the other one, below or above,
      // makes the face 0.06 .. 0.5 m wide (some narrower than twice a 5 cm margin).
      const double near = draw.in(0.0, 0.10);
      const double far = std::max(near, draw.in(0.06, 0.5) - near);
      const bool near_low = draw.random.uniform() < 0.5;
      low[static_cast<std::size_t>(i)] = near_low ? near : far;
      high[static_cast<std::size_t>(i)] = near_low ? far : near;
    }
    std::vector<Polyhedron> polyhedra;
    std::vector<double> half_height;
    for (int i = 0; i < kCells; ++i) half_height.push_back(draw.in(0.2, 0.45));
    for (int i = 0; i < kCells; ++i) {
      const std::size_t c = static_cast<std::size_t>(i);
      std::vector<Vector3d> n;
      std::vector<double> d;
      // The shared planes (the start and end caps 0.5 m beyond the ends).
      if (i == 0) {
        n.push_back(-Vector3d::UnitX());
        d.push_back(0.5);
      } else {
        n.push_back(-normals[c - 1]);
        d.push_back(-normals[c - 1].dot(points[c]));
      }
      if (i == kCells - 1) {
        n.push_back(Vector3d::UnitX());
        d.push_back(x.back() + 0.5);
      } else {
        n.push_back(normals[c]);
        d.push_back(normals[c].dot(points[c + 1]));
      }
      // The lower wall just below the entry crossing, the upper wall just above the exit one.
      const double y_low =
          i == 0 ? points[0].y() - draw.in(0.25, 0.45) : points[c].y() - low[c - 1];
      const double y_high =
          i == kCells - 1 ? points[c + 1].y() + draw.in(0.25, 0.45) : points[c + 1].y() + high[c];
      n.push_back(-Vector3d::UnitY());
      d.push_back(-y_low);
      n.push_back(Vector3d::UnitY());
      d.push_back(y_high);
      const double z_mid = z0 + climb * (i + 0.5);
      n.push_back(-Vector3d::UnitZ());
      d.push_back(-(z_mid - half_height[c]));
      n.push_back(Vector3d::UnitZ());
      d.push_back(z_mid + half_height[c]);
      if (!boxes) {
        // Chamfer the four long edges, 4 to 12 cm deep but never within 8 cm of the
        // reference in this cell.
        for (double sy : {-1.0, 1.0}) {
          for (double sz : {-1.0, 1.0}) {
            const Vector3d normal = Vector3d(0.0, sy, sz).normalized();
            const double corner =
                normal.dot(Vector3d(0.0, sy > 0 ? y_high : y_low, z_mid + sz * half_height[c]));
            double offset = corner - draw.in(0.04, 0.12);
            const double t0 = i == 0 ? 0.0 : times[c - 1];
            const double t1 = i == kCells - 1 ? reference.endTime() : times[c];
            for (double t = t0; t <= t1; t += 0.005) {
              offset = std::max(offset, normal.dot(reference.position(t)) + 0.08);
            }
            n.push_back(normal);
            d.push_back(offset);
          }
        }
      }
      Polyhedron::Normals matrix(static_cast<Eigen::Index>(n.size()), 3);
      Eigen::VectorXd offsets(static_cast<Eigen::Index>(d.size()));
      for (std::size_t f = 0; f < n.size(); ++f) {
        matrix.row(static_cast<Eigen::Index>(f)) = n[f].transpose();
        offsets(static_cast<Eigen::Index>(f)) = d[f];
      }
      polyhedra.emplace_back(matrix, offsets);
    }
    // The reference must be inside its cell throughout (a quintic may bulge past a wall).
    bool inside = true;
    for (double t = 0.0; t <= reference.endTime() && inside; t += 0.002) {
      std::size_t cell = 0;
      while (cell + 1 < polyhedra.size() && t > times[cell]) ++cell;
      inside = polyhedra[cell].contains(reference.position(t), 1e-9);
    }
    if (!inside) continue;
    FaceTrack track{Corridor(polyhedra), reference, {}};
    for (int i = 0; i < shared; ++i) {
      const std::size_t c = static_cast<std::size_t>(i);
      SharedFace face;
      face.time = times[c];
      face.crossing = points[c + 1];
      face.normal = normals[c];
      // In the plane, the distance to a wall y = const is the y gap over the sine of the angle
      // between the plane and the wall (1 for boxes); likewise for z.
      const double sy = std::sqrt(1.0 - face.normal.y() * face.normal.y());
      const double sz = std::sqrt(1.0 - face.normal.z() * face.normal.z());
      const double zc = face.crossing.z();
      const double z_gap = std::min({zc - (z0 + climb * (i + 0.5) - half_height[c]),
                                     z0 + climb * (i + 0.5) + half_height[c] - zc,
                                     zc - (z0 + climb * (i + 1.5) - half_height[c + 1]),
                                     z0 + climb * (i + 1.5) + half_height[c + 1] - zc});
      face.edge_distance = std::min(std::min(low[c], high[c]) / sy, z_gap / sz);
      const double z_extent =
          std::min(half_height[c] + climb * (i + 0.5), half_height[c + 1] + climb * (i + 1.5)) -
          std::max(-half_height[c] + climb * (i + 0.5), -half_height[c + 1] + climb * (i + 1.5));
      face.width = std::min((low[c] + high[c]) / sy, z_extent / sz);
      track.faces.push_back(face);
    }
    return track;
  }
}

}  // namespace cmpcc::test
