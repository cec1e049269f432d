#include "cmpcc/planning/convex_distance.hpp"

namespace cmpcc::planning {

Eigen::Vector3d PointHull::support(const Eigen::Vector3d& direction) const {
  const std::vector<Eigen::Vector3d>& hull = *points;
  std::size_t best = 0;
  double best_value = hull[0].dot(direction);
  for (std::size_t i = 1; i < hull.size(); ++i) {
    const double value = hull[i].dot(direction);
    if (value > best_value) {
      best_value = value;
      best = i;
    }
  }
  return hull[best];
}

Eigen::Vector3d BoxShape::support(const Eigen::Vector3d& direction) const {
  const Eigen::Vector3d local = rotation.transpose() * direction;
  Eigen::Vector3d corner;
  for (int axis = 0; axis < 3; ++axis) {
    corner(axis) = local(axis) >= 0.0 ? half_extent(axis) : -half_extent(axis);
  }
  return center + rotation * corner;
}

Eigen::Vector3d CylinderShape::support(const Eigen::Vector3d& direction) const {
  const double horizontal = std::hypot(direction.x(), direction.y());
  Eigen::Vector3d point(center.x(), center.y(), direction.z() >= 0.0 ? z_max : z_min);
  if (horizontal > 0.0) {
    point.x() += radius * direction.x() / horizontal;
    point.y() += radius * direction.y() / horizontal;
  }
  return point;
}

}  // namespace cmpcc::planning
