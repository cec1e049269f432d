#pragma once
/// @file
/// An obstacle world for the global planner: boxes (axis-aligned or rotated), vertical cylinders
/// and point clouds inside a bounding box (floor and ceiling). Plain data; loading it from files
/// is the io layer's job.

#include <Eigen/Core>
#include <vector>

namespace cmpcc::planning {

/// A box with centre, orientation (columns: the box axes in the world frame, orthonormal) and
/// half extents along its axes (m). An axis-aligned box has rotation = identity.
struct OrientedBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half_extent = Eigen::Vector3d::Constant(0.5);
};

/// A vertical cylinder (axis along z) from z_min to z_max.
struct Cylinder {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.5;
  double z_min = 0.0;
  double z_max = 3.0;
};

struct World {
  /// The free space is inside [bounds_min, bounds_max] (floor at bounds_min.z, ceiling at
  /// bounds_max.z).
  Eigen::Vector3d bounds_min = Eigen::Vector3d(-10.0, -10.0, 0.0);
  Eigen::Vector3d bounds_max = Eigen::Vector3d(10.0, 10.0, 3.0);
  std::vector<OrientedBox> boxes;
  std::vector<Cylinder> cylinders;
  /// Occupied points (a map's point cloud), each an obstacle of zero size before inflation.
  std::vector<Eigen::Vector3d> points;
};

/// The path a user teaches: waypoints through free space, open (rest to rest) or closed (a lap).
struct TaughtPath {
  std::vector<Eigen::Vector3d> waypoints;
  bool closed = false;
};

}  // namespace cmpcc::planning
