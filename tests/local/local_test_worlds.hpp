#pragma once
// Seeded test worlds for the local corridor cutter: boxes and vertical cylinders sampled into
// surface points, straight or bent seeds, and brute-force checks against every point (none of
// them the cutter's cell index).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "cmpcc/geometry/chebyshev_center.hpp"
#include "cmpcc/local/local_corridor_cutter.hpp"

namespace cmpcc::local::test {

/// Points on the surface of the axis-aligned box [lower, upper], `spacing` apart on each face.
inline void sampleBox(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper, double spacing,
                      std::vector<Eigen::Vector3d>& out) {
  Eigen::Array3i counts;
  for (int axis = 0; axis < 3; ++axis) {
    counts(axis) = std::max(1, static_cast<int>(std::ceil((upper(axis) - lower(axis)) / spacing)));
  }
  for (int i = 0; i <= counts(0); ++i) {
    for (int j = 0; j <= counts(1); ++j) {
      for (int k = 0; k <= counts(2); ++k) {
        const bool surface =
            i == 0 || j == 0 || k == 0 || i == counts(0) || j == counts(1) || k == counts(2);
        if (!surface) continue;
        out.push_back(lower + Eigen::Vector3d(i * (upper(0) - lower(0)) / counts(0),
                                              j * (upper(1) - lower(1)) / counts(1),
                                              k * (upper(2) - lower(2)) / counts(2)));
      }
    }
  }
}

/// Points on the side of a vertical cylinder (axis through (x, y)), `spacing` apart.
inline void sampleCylinder(double x, double y, double radius, double z0, double z1, double spacing,
                           std::vector<Eigen::Vector3d>& out) {
  const int around = std::max(6, static_cast<int>(std::ceil(2.0 * M_PI * radius / spacing)));
  const int up = std::max(1, static_cast<int>(std::ceil((z1 - z0) / spacing)));
  for (int i = 0; i < around; ++i) {
    const double angle = 2.0 * M_PI * i / around;
    for (int k = 0; k <= up; ++k) {
      out.emplace_back(x + radius * std::cos(angle), y + radius * std::sin(angle),
                       z0 + (z1 - z0) * k / up);
    }
  }
}

/// Squared distance from a point to the segment [a, b].
inline double segmentPointSquared(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = b - a;
  const double length = ab.squaredNorm();
  const double t = length > 0.0 ? std::clamp((p - a).dot(ab) / length, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).squaredNorm();
}

/// A seed of `stages` + 1 positions from `start`, `step` apart, turning by `turn` rad a stage
/// in the horizontal plane.
inline std::vector<Eigen::Vector3d> arcSeed(const Eigen::Vector3d& start, double heading,
                                            double turn, double step, int stages) {
  std::vector<Eigen::Vector3d> seed{start};
  for (int k = 0; k < stages; ++k) {
    heading += turn;
    seed.push_back(seed.back() + step * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0));
  }
  return seed;
}

/// Random boxes and cylinders around the seed, none within `keep_out` of it (so the seed is
/// free), sampled `spacing` apart.
inline std::vector<Eigen::Vector3d> clutterAround(const std::vector<Eigen::Vector3d>& seed,
                                                  double keep_out, double spacing, int obstacles,
                                                  std::mt19937& random) {
  std::uniform_real_distribution<double> along(-3.0, 7.0), across(-4.0, 4.0), up(-0.5, 2.5),
      size(0.1, 0.8), unit(0.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (int placed = 0, tries = 0; placed < obstacles && tries < 50 * obstacles; ++tries) {
    std::vector<Eigen::Vector3d> shape;
    const Eigen::Vector3d center(along(random), across(random), up(random));
    if (unit(random) < 0.5) {
      const Eigen::Vector3d half(size(random), size(random), size(random));
      sampleBox(center - half, center + half, spacing, shape);
    } else {
      sampleCylinder(center(0), center(1), 0.5 * size(random), center(2) - 1.0, center(2) + 1.0,
                     spacing, shape);
    }
    bool clear = true;
    for (std::size_t k = 0; k + 1 < seed.size() && clear; ++k) {
      for (const Eigen::Vector3d& p : shape) {
        if (segmentPointSquared(seed[k], seed[k + 1], p) < keep_out * keep_out) {
          clear = false;
          break;
        }
      }
    }
    if (seed.size() == 1) {
      for (const Eigen::Vector3d& p : shape) clear = clear && (p - seed[0]).norm() >= keep_out;
    }
    if (!clear) continue;
    points.insert(points.end(), shape.begin(), shape.end());
    ++placed;
  }
  return points;
}

/// The guarantees of a reported corridor, checked against every point: each point has a face
/// of each polyhedron it lies robot_radius beyond (so no point is closer than the radius to any
/// polyhedron); each piece's spine vertices are min_overlap deep in its polyhedron; consecutive
/// polyhedra share a ball of min_overlap (largest inscribed ball of the intersection, an LP
/// independent of the cutter); the spine keeps robot_radius + min_overlap from every point. The
/// radius is the one the update kept (activeRadius: robot_radius, or the fallback radius).
inline void expectCorridorGuarantees(const LocalCorridorCutter& cutter,
                                     const std::vector<Eigen::Vector3d>& points) {
  LocalCorridorSettings s = cutter.settings();
  s.robot_radius = cutter.activeRadius();
  const double depth_tolerance = 1e-8;  // the cut's 1e-9 slack plus rounding of n . x
  for (int i = 0; i < cutter.polyhedronCount(); ++i) {
    const Polyhedron& polyhedron = cutter.polyhedron(i);
    for (const Eigen::Vector3d& p : points) {
      double beyond = -1e300;
      for (Eigen::Index f = 0; f < polyhedron.faceCount(); ++f) {
        beyond = std::max(beyond, polyhedron.normal(f).dot(p) - polyhedron.offset(f));
      }
      ASSERT_GE(beyond, s.robot_radius) << "polyhedron " << i << " point " << p.transpose();
    }
    for (int v = cutter.pieceFirst(i); v <= cutter.pieceLast(i); ++v) {
      ASSERT_LE(polyhedron.signedDistance(cutter.spineVertex(v)), -s.min_overlap + depth_tolerance)
          << "polyhedron " << i << " spine vertex " << v;
    }
    if (i + 1 < cutter.polyhedronCount()) {
      EXPECT_EQ(cutter.pieceLast(i), cutter.pieceFirst(i + 1));
      const ChebyshevBall ball =
          chebyshevCenterOfIntersection(polyhedron, cutter.polyhedron(i + 1));
      EXPECT_GE(ball.radius, s.min_overlap - depth_tolerance) << "polyhedra " << i << ", " << i + 1;
    }
  }
  for (int v = 0; v < cutter.spineSize(); ++v) {
    const int deepest = cutter.deepestPolyhedron(cutter.spineVertex(v));
    ASSERT_GE(deepest, 0);
    EXPECT_LE(cutter.polyhedron(deepest).signedDistance(cutter.spineVertex(v)),
              -s.min_overlap + depth_tolerance);
  }
  const double clearance = s.robot_radius + s.min_overlap;
  for (int v = 0; v + 1 < cutter.spineSize(); ++v) {
    for (const Eigen::Vector3d& p : points) {
      ASSERT_GE(segmentPointSquared(cutter.spineVertex(v), cutter.spineVertex(v + 1), p),
                clearance * clearance * (1.0 - 1e-12))
          << "spine segment " << v << " point " << p.transpose();
    }
  }
}

}  // namespace cmpcc::local::test
