#include "cmpcc/sim/obstacle_field.hpp"

#include <algorithm>
#include <cmath>

namespace cmpcc::sim {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The interval of s where origin + s direction is within [lower, upper] on one axis; false when
// it never is. A ray parallel to the slab is inside for every s or for none (dividing would give
// 0 / 0 on the slab's face).
bool slab(double origin, double direction, double lower, double upper, double& enter,
          double& leave) {
  if (direction == 0.0) {
    if (origin < lower || origin > upper) return false;
    enter = -kInfinity;
    leave = kInfinity;
    return true;
  }
  const double a = (lower - origin) / direction;
  const double b = (upper - origin) / direction;
  enter = std::min(a, b);
  leave = std::max(a, b);
  return true;
}

double firstHit(double enter, double leave) {
  if (enter > leave || leave < 0.0) return kInfinity;
  return std::max(enter, 0.0);
}

planning::OrientedBox moved(planning::OrientedBox box, const Eigen::Vector3d& offset) {
  box.center += offset;
  return box;
}
planning::Cylinder moved(planning::Cylinder cylinder, const Eigen::Vector3d& offset) {
  cylinder.center += offset.head<2>();
  cylinder.z_min += offset.z();
  cylinder.z_max += offset.z();
  return cylinder;
}
planning::Sphere moved(planning::Sphere sphere, const Eigen::Vector3d& offset) {
  sphere.center += offset;
  return sphere;
}

Eigen::Vector4d ball(const planning::OrientedBox& box) {
  return {box.center.x(), box.center.y(), box.center.z(), box.half_extent.norm()};
}
Eigen::Vector4d ball(const planning::Cylinder& cylinder) {
  const double half_height = 0.5 * (cylinder.z_max - cylinder.z_min);
  return {cylinder.center.x(), cylinder.center.y(), 0.5 * (cylinder.z_min + cylinder.z_max),
          std::hypot(cylinder.radius, half_height)};
}
Eigen::Vector4d ball(const planning::Sphere& sphere) {
  return {sphere.center.x(), sphere.center.y(), sphere.center.z(), sphere.radius};
}

// Whether the ray can meet the ball before `best`: the origin is inside it, or the segment's
// closest approach to the centre is within its radius and the ball starts before `best`.
bool mayHit(const Eigen::Vector4d& bound, const Eigen::Vector3d& origin,
            const Eigen::Vector3d& direction, double best) {
  const Eigen::Vector3d to_center = bound.head<3>() - origin;
  const double along = to_center.dot(direction);
  const double radius = bound.w();
  const double squared = to_center.squaredNorm();
  if (squared <= radius * radius) return true;
  if (along < 0.0 || along - radius > best) return false;
  return squared - along * along <= radius * radius;
}

}  // namespace

Eigen::Vector3d obstacleOffset(const planning::ObstacleMotion& motion, double time) {
  switch (motion.kind) {
    case planning::ObstacleMotion::Kind::fixed:
      return Eigen::Vector3d::Zero();
    case planning::ObstacleMotion::Kind::constant_velocity:
      return motion.velocity * time;
    case planning::ObstacleMotion::Kind::waypoints:
      break;
  }
  const std::vector<double>& times = motion.times;
  if (times.empty()) return Eigen::Vector3d::Zero();
  if (time <= times.front()) return motion.offsets.front();
  if (time >= times.back()) return motion.offsets.back();
  const auto after = std::upper_bound(times.begin(), times.end(), time);
  const auto k = static_cast<std::size_t>(after - times.begin());
  const double fraction = (time - times[k - 1]) / (times[k] - times[k - 1]);
  return motion.offsets[k - 1] + fraction * (motion.offsets[k] - motion.offsets[k - 1]);
}

double signedDistance(const planning::OrientedBox& box, const Eigen::Vector3d& point) {
  const Eigen::Vector3d local = box.rotation.transpose() * (point - box.center);
  const Eigen::Vector3d excess = local.cwiseAbs() - box.half_extent;
  return excess.cwiseMax(0.0).norm() + std::min(excess.maxCoeff(), 0.0);
}

double signedDistance(const planning::Cylinder& cylinder, const Eigen::Vector3d& point) {
  const double radial = (point.head<2>() - cylinder.center).norm() - cylinder.radius;
  const double half_height = 0.5 * (cylinder.z_max - cylinder.z_min);
  const double axial = std::abs(point.z() - 0.5 * (cylinder.z_min + cylinder.z_max)) - half_height;
  return std::hypot(std::max(radial, 0.0), std::max(axial, 0.0)) +
         std::min(std::max(radial, axial), 0.0);
}

double signedDistance(const planning::Sphere& sphere, const Eigen::Vector3d& point) {
  return (point - sphere.center).norm() - sphere.radius;
}

double rayHit(const planning::OrientedBox& box, const Eigen::Vector3d& origin,
              const Eigen::Vector3d& direction) {
  const Eigen::Vector3d o = box.rotation.transpose() * (origin - box.center);
  const Eigen::Vector3d d = box.rotation.transpose() * direction;
  double enter = -kInfinity;
  double leave = kInfinity;
  for (int axis = 0; axis < 3; ++axis) {
    double a = 0.0;
    double b = 0.0;
    const double h = box.half_extent[axis];
    if (!slab(o[axis], d[axis], -h, h, a, b)) return kInfinity;
    enter = std::max(enter, a);
    leave = std::min(leave, b);
  }
  return firstHit(enter, leave);
}

double rayHit(const planning::Cylinder& cylinder, const Eigen::Vector3d& origin,
              const Eigen::Vector3d& direction) {
  double enter = -kInfinity;
  double leave = kInfinity;
  if (!slab(origin.z(), direction.z(), cylinder.z_min, cylinder.z_max, enter, leave)) {
    return kInfinity;
  }
  const Eigen::Vector2d o = origin.head<2>() - cylinder.center;
  const Eigen::Vector2d d = direction.head<2>();
  const double a = d.squaredNorm();
  if (a == 0.0) {
    if (o.squaredNorm() > cylinder.radius * cylinder.radius) return kInfinity;
  } else {
    // Solved about the ray's closest approach to the axis: from a distant origin |o|^2 - r^2
    // would lose the radius to cancellation.
    const double closest = -o.dot(d) / a;
    const Eigen::Vector2d nearest = o + closest * d;
    const double squared_half_chord =
        (cylinder.radius * cylinder.radius - nearest.squaredNorm()) / a;
    if (squared_half_chord < 0.0) return kInfinity;
    const double half_chord = std::sqrt(squared_half_chord);
    enter = std::max(enter, closest - half_chord);
    leave = std::min(leave, closest + half_chord);
  }
  return firstHit(enter, leave);
}

double rayHit(const planning::Sphere& sphere, const Eigen::Vector3d& origin,
              const Eigen::Vector3d& direction) {
  const Eigen::Vector3d o = origin - sphere.center;
  const double closest = -o.dot(direction);
  const double squared_half_chord =
      sphere.radius * sphere.radius - (o + closest * direction).squaredNorm();
  if (squared_half_chord < 0.0) return kInfinity;
  const double half_chord = std::sqrt(squared_half_chord);
  return firstHit(closest - half_chord, closest + half_chord);
}

ObstacleField::ObstacleField(const planning::World& world, bool floor) : floor_(floor) {
  world_.bounds_min = world.bounds_min;
  world_.bounds_max = world.bounds_max;
  world_.boxes = world.boxes;
  world_.cylinders = world.cylinders;
  world_.unmapped = world.unmapped;
}

bool ObstacleField::empty() const {
  return !floor_ && world_.boxes.empty() && world_.cylinders.empty() && world_.unmapped.empty();
}

double ObstacleField::distance(const Eigen::Vector3d& point, double time) const {
  double best = floor_ ? point.z() - world_.bounds_min.z() : kInfinity;
  for (const planning::OrientedBox& box : world_.boxes) {
    best = std::min(best, signedDistance(box, point));
  }
  for (const planning::Cylinder& cylinder : world_.cylinders) {
    best = std::min(best, signedDistance(cylinder, point));
  }
  for (const planning::UnmappedObstacle& obstacle : world_.unmapped) {
    const Eigen::Vector3d offset = obstacleOffset(obstacle.motion, time);
    // Moving the point back is moving the shape forward.
    const Eigen::Vector3d local = point - offset;
    switch (obstacle.shape) {
      case planning::UnmappedObstacle::Shape::box:
        best = std::min(best, signedDistance(obstacle.box, local));
        break;
      case planning::UnmappedObstacle::Shape::cylinder:
        best = std::min(best, signedDistance(obstacle.cylinder, local));
        break;
      case planning::UnmappedObstacle::Shape::sphere:
        best = std::min(best, signedDistance(obstacle.sphere, local));
        break;
    }
  }
  return best;
}

void ObstacleField::snapshot(double time, Snapshot& snapshot) const {
  snapshot.boxes.assign(world_.boxes.begin(), world_.boxes.end());
  snapshot.cylinders.assign(world_.cylinders.begin(), world_.cylinders.end());
  snapshot.spheres.clear();
  snapshot.has_floor = floor_;
  snapshot.floor_z = world_.bounds_min.z();
  for (const planning::UnmappedObstacle& obstacle : world_.unmapped) {
    const Eigen::Vector3d offset = obstacleOffset(obstacle.motion, time);
    switch (obstacle.shape) {
      case planning::UnmappedObstacle::Shape::box:
        snapshot.boxes.push_back(moved(obstacle.box, offset));
        break;
      case planning::UnmappedObstacle::Shape::cylinder:
        snapshot.cylinders.push_back(moved(obstacle.cylinder, offset));
        break;
      case planning::UnmappedObstacle::Shape::sphere:
        snapshot.spheres.push_back(moved(obstacle.sphere, offset));
        break;
    }
  }
  snapshot.bounds.clear();
  for (const planning::OrientedBox& box : snapshot.boxes) snapshot.bounds.push_back(ball(box));
  for (const planning::Cylinder& cylinder : snapshot.cylinders) {
    snapshot.bounds.push_back(ball(cylinder));
  }
  for (const planning::Sphere& sphere : snapshot.spheres) snapshot.bounds.push_back(ball(sphere));
}

double ObstacleField::castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                              double time, double max_range) const {
  Snapshot solids;
  snapshot(time, solids);
  return sim::castRay(solids, origin, direction, max_range);
}

double castRay(const ObstacleField::Snapshot& solids, const Eigen::Vector3d& origin,
               const Eigen::Vector3d& direction, double max_range) {
  double best = kInfinity;
  if (solids.has_floor) {
    if (origin.z() <= solids.floor_z) {
      best = 0.0;
    } else if (direction.z() < 0.0) {
      best = (solids.floor_z - origin.z()) / direction.z();
    }
  }
  std::size_t k = 0;
  double reach = best;
  for (const planning::OrientedBox& box : solids.boxes) {
    if (mayHit(solids.bounds[k++], origin, direction, std::min(reach, max_range))) {
      reach = std::min(reach, rayHit(box, origin, direction));
    }
  }
  for (const planning::Cylinder& cylinder : solids.cylinders) {
    if (mayHit(solids.bounds[k++], origin, direction, std::min(reach, max_range))) {
      reach = std::min(reach, rayHit(cylinder, origin, direction));
    }
  }
  for (const planning::Sphere& sphere : solids.spheres) {
    if (mayHit(solids.bounds[k++], origin, direction, std::min(reach, max_range))) {
      reach = std::min(reach, rayHit(sphere, origin, direction));
    }
  }
  return reach <= max_range ? reach : kInfinity;
}

}  // namespace cmpcc::sim
