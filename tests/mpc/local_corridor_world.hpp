#pragma once
// Point clouds of planner worlds for the controller's local corridor tests: the obstacles
// (oriented boxes, cylinders, map points) and the world's bounds sampled into surface points, as
// a range sensor would see them all at once, and brute-force clearances of flown paths.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "cmpcc/planning/world.hpp"

namespace cmpcc::test {

/// Points on the surface of an oriented box, at most `spacing` apart along each box axis.
inline void sampleOrientedBox(const planning::OrientedBox& box, double spacing,
                              std::vector<Eigen::Vector3d>& out) {
  Eigen::Array3i counts;
  for (int axis = 0; axis < 3; ++axis) {
    counts(axis) = std::max(1, static_cast<int>(std::ceil(2.0 * box.half_extent(axis) / spacing)));
  }
  for (int i = 0; i <= counts(0); ++i) {
    for (int j = 0; j <= counts(1); ++j) {
      for (int k = 0; k <= counts(2); ++k) {
        const bool surface =
            i == 0 || j == 0 || k == 0 || i == counts(0) || j == counts(1) || k == counts(2);
        if (!surface) continue;
        const Eigen::Vector3d unit(2.0 * i / counts(0) - 1.0, 2.0 * j / counts(1) - 1.0,
                                   2.0 * k / counts(2) - 1.0);
        out.push_back(box.center + box.rotation * unit.cwiseProduct(box.half_extent));
      }
    }
  }
}

/// Points on the side and the caps of a vertical cylinder, at most `spacing` apart.
inline void sampleCylinder(const planning::Cylinder& cylinder, double spacing,
                           std::vector<Eigen::Vector3d>& out) {
  const int around =
      std::max(6, static_cast<int>(std::ceil(2.0 * M_PI * cylinder.radius / spacing)));
  const int up =
      std::max(1, static_cast<int>(std::ceil((cylinder.z_max - cylinder.z_min) / spacing)));
  const int rings = std::max(1, static_cast<int>(std::ceil(cylinder.radius / spacing)));
  for (int i = 0; i < around; ++i) {
    const double angle = 2.0 * M_PI * i / around;
    const Eigen::Vector2d direction(std::cos(angle), std::sin(angle));
    for (int k = 0; k <= up; ++k) {
      const Eigen::Vector2d xy = cylinder.center + cylinder.radius * direction;
      out.emplace_back(xy.x(), xy.y(), cylinder.z_min + (cylinder.z_max - cylinder.z_min) * k / up);
    }
    for (int r = 0; r < rings; ++r) {
      const Eigen::Vector2d xy = cylinder.center + cylinder.radius * r / rings * direction;
      out.emplace_back(xy.x(), xy.y(), cylinder.z_min);
      out.emplace_back(xy.x(), xy.y(), cylinder.z_max);
    }
  }
}

/// The world's obstacles and its bounds (floor, ceiling, walls) as points `spacing` apart (the
/// bounds `bounds_spacing` apart: a square lattice of spacing s is closed to any ball of radius
/// above s / sqrt(2), 0.106 m for 0.15 m).
inline std::vector<Eigen::Vector3d> worldCloud(const planning::World& world, double spacing,
                                               double bounds_spacing = 0.15) {
  std::vector<Eigen::Vector3d> cloud = world.points;
  for (const planning::OrientedBox& box : world.boxes) sampleOrientedBox(box, spacing, cloud);
  for (const planning::Cylinder& cylinder : world.cylinders) {
    sampleCylinder(cylinder, spacing, cloud);
  }
  planning::OrientedBox bounds;
  bounds.center = 0.5 * (world.bounds_min + world.bounds_max);
  bounds.half_extent = 0.5 * (world.bounds_max - world.bounds_min);
  sampleOrientedBox(bounds, bounds_spacing, cloud);
  return cloud;
}

/// The least distance from any of `path` to any of `cloud` (m), brute force.
inline double leastDistance(const std::vector<Eigen::Vector3d>& path,
                            const std::vector<Eigen::Vector3d>& cloud) {
  double least = 1e300;
  for (const Eigen::Vector3d& p : path) {
    for (const Eigen::Vector3d& q : cloud) least = std::min(least, (p - q).squaredNorm());
  }
  return std::sqrt(least);
}

}  // namespace cmpcc::test
