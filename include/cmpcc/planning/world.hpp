#pragma once
/// @file
/// An obstacle world for the global planner: boxes (axis-aligned or rotated), vertical cylinders
/// and point clouds inside a bounding box (floor and ceiling), and the obstacles not in the
/// planner's map (fixed or moving boxes, cylinders, spheres) that only the simulation sees.
/// Plain data; loading it from files is the io layer's job.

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

struct Sphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.5;
};

/// How an obstacle moves: its shape is translated (never turned) by offset(t) from where it
/// stands at t = 0 (the flight's start).
struct ObstacleMotion {
  enum class Kind {
    fixed,              ///< does not move
    constant_velocity,  ///< offset(t) = velocity t, for every t (also before 0)
    waypoints  ///< offset(t) = the piecewise linear path through offsets[k] at times[k] (s,
               ///< strictly increasing), held before the first and after the last
  };
  Kind kind = Kind::fixed;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  std::vector<double> times;
  std::vector<Eigen::Vector3d> offsets;
};

/// An obstacle that is not in the global map (the planner does not see it; a range sensor and
/// the collision metric do): one shape, the member of `shape`'s kind, moved by `motion`.
struct UnmappedObstacle {
  enum class Shape { box, cylinder, sphere };
  Shape shape = Shape::box;
  OrientedBox box;
  Cylinder cylinder;
  Sphere sphere;
  ObstacleMotion motion;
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
  /// Obstacles missing from the map above: the global planner ignores them.
  std::vector<UnmappedObstacle> unmapped;
};

/// The path a user teaches: waypoints through free space, open (rest to rest) or closed (a lap).
struct TaughtPath {
  std::vector<Eigen::Vector3d> waypoints;
  bool closed = false;
};

}  // namespace cmpcc::planning
