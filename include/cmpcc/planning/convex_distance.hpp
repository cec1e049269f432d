#pragma once
/// @file
/// Euclidean distance between two convex sets given by their support functions (GJK, with
/// Johnson's closest-point-on-simplex step), with a certified lower and upper bound. The
/// obstacle checks of the planner decide "is this polyhedron at least r away from that
/// obstacle?" from the bounds, so a decision is never made on an unconverged estimate.

#include <Eigen/Core>
#include <vector>

namespace cmpcc::planning {

/// The convex hull of a finite point set (a polytope by its vertices).
struct PointHull {
  const std::vector<Eigen::Vector3d>* points = nullptr;
  Eigen::Vector3d support(const Eigen::Vector3d& direction) const;
  Eigen::Vector3d anyPoint() const { return points->front(); }
};

/// A box with centre, orientation (columns: box axes in the world frame) and half extents.
struct BoxShape {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half_extent = Eigen::Vector3d::Zero();
  Eigen::Vector3d support(const Eigen::Vector3d& direction) const;
  Eigen::Vector3d anyPoint() const { return center; }
};

/// A vertical cylinder (axis along z), exact support (the disc is round, not a polygon).
struct CylinderShape {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.0;
  double z_min = 0.0;
  double z_max = 0.0;
  Eigen::Vector3d support(const Eigen::Vector3d& direction) const;
  Eigen::Vector3d anyPoint() const { return {center.x(), center.y(), 0.5 * (z_min + z_max)}; }
};

/// A single point.
struct PointShape {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d support(const Eigen::Vector3d&) const { return point; }
  Eigen::Vector3d anyPoint() const { return point; }
};

/// Bounds on dist(A, B) = min |a - b| (m): lower <= dist <= upper. For two polytopes GJK ends
/// with lower = upper up to rounding; for a curved set (cylinder) it stops when the gap is
/// below the tolerance or when the bounds already decide against `threshold`.
struct DistanceBounds {
  double lower = 0.0;
  double upper = 0.0;
  /// The point of A - B nearest the origin found (|closest| = upper): a - b for the nearest pair
  /// found. Exact at termination for polytopes.
  Eigen::Vector3d closest = Eigen::Vector3d::Zero();
  int iterations = 0;
};

/// One GJK run on shapes with `support(direction)` (the point of the set farthest along the
/// direction) and `anyPoint()`. Stops as soon as lower >= threshold or upper < threshold (the
/// question "is the distance at least threshold?" is answered), or when upper - lower <=
/// tolerance. Pass threshold = +infinity to get the distance itself to within `tolerance`.
template <class ShapeA, class ShapeB>
DistanceBounds convexDistance(const ShapeA& a, const ShapeB& b, double threshold,
                              double tolerance = 1e-9);

/// True when dist(A, B) >= clearance is certified (the lower bound reaches it). An undecided
/// run (upper >= clearance > lower after the iteration cap) counts as not clear: conservative.
template <class ShapeA, class ShapeB>
bool separatedBy(const ShapeA& a, const ShapeB& b, double clearance) {
  return convexDistance(a, b, clearance).lower >= clearance;
}

}  // namespace cmpcc::planning

#include "cmpcc/planning/convex_distance_impl.hpp"
