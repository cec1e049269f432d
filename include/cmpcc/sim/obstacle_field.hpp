#pragma once
/// @file
/// The true solid geometry of a scenario at a given time, for the simulation's range sensor and
/// collision metric: the world's boxes and cylinders, its floor, and its unmapped obstacles
/// (planning::World::unmapped) where their motion has taken them. Exact signed distances and
/// exact first ray hits, analytic for each shape.
///
/// Not part of it: the world's point cloud (zero-size points the sensor could never hit and
/// whose distance would cost a search over the cloud per tick) and the bounds' sides and ceiling
/// (the planner's search limits, not surfaces: a forest has no walls). See docs/decisions.md,
/// "Range sensor and collision metric".

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "cmpcc/planning/world.hpp"

namespace cmpcc::sim {

/// An obstacle's offset from its t = 0 position at time `time` (ObstacleMotion).
Eigen::Vector3d obstacleOffset(const planning::ObstacleMotion& motion, double time);

/// Signed distance (m, < 0 inside) from `point` to the surface of each shape.
double signedDistance(const planning::OrientedBox& box, const Eigen::Vector3d& point);
double signedDistance(const planning::Cylinder& cylinder, const Eigen::Vector3d& point);
double signedDistance(const planning::Sphere& sphere, const Eigen::Vector3d& point);

/// The distance along the ray origin + s direction (direction of unit length) to the first point
/// of the shape with s >= 0: 0 when the origin is inside or on it, +infinity when the ray misses.
double rayHit(const planning::OrientedBox& box, const Eigen::Vector3d& origin,
              const Eigen::Vector3d& direction);
double rayHit(const planning::Cylinder& cylinder, const Eigen::Vector3d& origin,
              const Eigen::Vector3d& direction);
double rayHit(const planning::Sphere& sphere, const Eigen::Vector3d& origin,
              const Eigen::Vector3d& direction);

class ObstacleField {
 public:
  ObstacleField() = default;
  /// The solids of `world` (copied; the point cloud is not kept). `floor`: whether the plane
  /// z = world.bounds_min.z (the ground, solid below) is one of them.
  explicit ObstacleField(const planning::World& world, bool floor = true);

  /// The solids as given (mapped ones and the unmapped ones at their t = 0 place) and the bounds;
  /// the world's point cloud is empty.
  const planning::World& world() const { return world_; }
  /// No solid at all (nothing to hit, the distance is +infinity).
  bool empty() const;

  /// Signed distance (m) from `point` to the nearest solid surface at `time` (s): < 0 inside a
  /// solid (the largest depth of the solids containing it), +infinity with no solids.
  double distance(const Eigen::Vector3d& point, double time) const;

  /// The first hit of the ray origin + s direction (unit direction), s in [0, max_range], of the
  /// solids at `time`: its s, or +infinity with no hit within max_range.
  double castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double time,
                 double max_range = std::numeric_limits<double>::infinity()) const;

  /// The solids where they are at one instant (unmapped ones moved; mapped ones as they stand),
  /// for casting many rays at that instant: the same hits as castRay at that time.
  struct Snapshot {
    std::vector<planning::OrientedBox> boxes;
    std::vector<planning::Cylinder> cylinders;
    std::vector<planning::Sphere> spheres;
    bool has_floor = false;
    double floor_z = 0.0;
    /// A ball (centre, radius) around each solid, in the order boxes, cylinders, spheres, so
    /// that a ray skips the exact test of a solid it passes far from.
    std::vector<Eigen::Vector4d> bounds;
  };
  /// Fills `snapshot` with the solids at `time` (its vectors reused).
  void snapshot(double time, Snapshot& snapshot) const;

 private:
  planning::World world_;
  bool floor_ = false;
};

/// ObstacleField::castRay on a snapshot.
double castRay(const ObstacleField::Snapshot& solids, const Eigen::Vector3d& origin,
               const Eigen::Vector3d& direction, double max_range);

}  // namespace cmpcc::sim
