#pragma once
/// @file
/// The world's obstacles inflated by the vehicle radius, and exact "is this region free?"
/// checks against them. A region is free when its distance to every obstacle is at least the
/// radius (the vehicle's centre anywhere in it keeps the vehicle's ball off every obstacle) and
/// it lies inside the free bounds: the world box shrunk by the radius (the floor, ceiling and
/// walls are obstacles like the others).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cmpcc/geometry/polyhedron.hpp"
#include "cmpcc/planning/point_grid.hpp"
#include "cmpcc/planning/world.hpp"

namespace cmpcc::planning {

/// An axis-aligned box [lower, upper] (m).
struct AxisBox {
  Eigen::Vector3d lower = Eigen::Vector3d::Zero();
  Eigen::Vector3d upper = Eigen::Vector3d::Zero();
  Eigen::Vector3d center() const { return 0.5 * (lower + upper); }
  Eigen::Vector3d halfExtent() const { return 0.5 * (upper - lower); }
  bool contains(const Eigen::Vector3d& point, double tolerance = 0.0) const {
    return (point.array() >= lower.array() - tolerance).all() &&
           (point.array() <= upper.array() + tolerance).all();
  }
  /// The box as a 6-face Polyhedron (+x, -x, +y, -y, +z, -z).
  Polyhedron toPolyhedron() const;
};

/// Distance from a point to an oriented box (m); negative inside (minus the depth).
double distanceToBox(const Eigen::Vector3d& point, const OrientedBox& box);
/// Distance from a point to a vertical cylinder (m); negative inside (minus the depth).
double distanceToCylinder(const Eigen::Vector3d& point, const Cylinder& cylinder);

/// Throws std::invalid_argument naming the field (e.g. "world.boxes[3].half_extent") and value
/// for non-finite data, bounds with min >= max, non-positive sizes, a rotation that is not
/// orthonormal with determinant 1, or a cylinder with z_min >= z_max.
void validateWorld(const World& world);

class InflatedObstacles {
 public:
  /// Validates the world and the radius (finite, >= 0; the free bounds must keep an interior)
  /// and builds the point grid. Keeps a copy of the world.
  InflatedObstacles(const World& world, double radius);

  const World& world() const { return world_; }
  double radius() const { return radius_; }
  /// The world box shrunk by the radius on every side.
  const AxisBox& freeBounds() const { return free_bounds_; }
  /// The world's points in a grid (for region queries).
  const PointGrid& pointGrid() const { return grid_; }
  /// Bounding boxes of world.boxes[i] and world.cylinders[i] grown by the radius.
  const AxisBox& boxReach(std::size_t i) const { return box_reach_[i]; }
  const AxisBox& cylinderReach(std::size_t i) const { return cylinder_reach_[i]; }

  /// The point is in the free bounds and at least `radius` from every obstacle.
  bool isPointFree(const Eigen::Vector3d& point) const;
  /// Distance from the point to the nearest obstacle or bounds wall, minus the radius (m):
  /// negative inside an inflated obstacle. Exact (to 1e-9 m for cylinders).
  double clearance(const Eigen::Vector3d& point) const;
  /// Names what is nearest to the point ("world.boxes[2]", "world.points[17]", "bounds"), for
  /// error messages.
  std::string nearestObstacle(const Eigen::Vector3d& point) const;

  /// The box lies in the free bounds and at least `radius` from every obstacle (exact: closed
  /// forms for axis-aligned boxes, cylinders and points; GJK with certified bounds for rotated
  /// boxes).
  bool isBoxFree(const AxisBox& box) const;
  /// The same for a bounded convex polyhedron (its vertices are enumerated; GJK against boxes
  /// and cylinders; points: the face violation decides when it is >= radius or <= 0, GJK
  /// otherwise). Throws std::invalid_argument when the polyhedron has no vertices (empty).
  bool isPolyhedronFree(const Polyhedron& polyhedron) const;
  /// As isPolyhedronFree, from the polyhedron's vertices (its convex hull) and their faces.
  bool isHullFree(const Polyhedron& polyhedron, const std::vector<Eigen::Vector3d>& vertices) const;

 private:
  /// The distance GJK must certify: the radius, but at least 1e-9 m so that a zero radius
  /// still tells touching (allowed) from overlapping (not) up to that resolution.
  double separation() const { return radius_ > 1e-9 ? radius_ : 1e-9; }

  World world_;
  double radius_;
  AxisBox free_bounds_;
  PointGrid grid_;
  /// Bounding boxes of the obstacles grown by the radius: a cheap first test.
  std::vector<AxisBox> box_reach_;
  std::vector<AxisBox> cylinder_reach_;
  std::vector<bool> box_axis_aligned_;
};

}  // namespace cmpcc::planning
