#include "cmpcc/planning/obstacle_inflation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/geometry/polyhedron_vertices.hpp"
#include "cmpcc/planning/convex_distance.hpp"

namespace cmpcc::planning {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

std::string vectorText(const Eigen::Vector3d& v) {
  std::ostringstream text;
  text << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return text.str();
}

[[noreturn]] void fail(const std::string& field, const std::string& value,
                       const std::string& requirement) {
  throw std::invalid_argument(field + " = " + value + ": " + requirement);
}

/// Per-axis gap between two intervals (0 when they overlap).
double intervalGap(double lower_a, double upper_a, double lower_b, double upper_b) {
  return std::max({0.0, lower_b - upper_a, lower_a - upper_b});
}

bool boxesOverlap(const AxisBox& a, const AxisBox& b) {
  return (a.lower.array() <= b.upper.array()).all() && (b.lower.array() <= a.upper.array()).all();
}

/// A rotation whose entries are 0 or +-1 only maps the box onto an axis-aligned one.
bool isAxisPermutation(const Eigen::Matrix3d& rotation) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double entry = std::abs(rotation(i, j));
      if (entry != 0.0 && entry != 1.0) return false;
    }
  }
  return true;
}

AxisBox obstacleBoxBounds(const OrientedBox& box) {
  const Eigen::Vector3d reach = box.rotation.cwiseAbs() * box.half_extent;
  return {box.center - reach, box.center + reach};
}

double pointBoxDistance(const Eigen::Vector3d& point, const OrientedBox& box) {
  const Eigen::Vector3d local = box.rotation.transpose() * (point - box.center);
  const Eigen::Vector3d excess = local.cwiseAbs() - box.half_extent;
  const double outside = excess.cwiseMax(0.0).norm();
  return outside > 0.0 ? outside : excess.maxCoeff();
}

double pointCylinderDistance(const Eigen::Vector3d& point, const Cylinder& cylinder) {
  const double radial =
      std::hypot(point.x() - cylinder.center.x(), point.y() - cylinder.center.y()) -
      cylinder.radius;
  const double vertical = std::max(cylinder.z_min - point.z(), point.z() - cylinder.z_max);
  if (radial <= 0.0 && vertical <= 0.0) return std::max(radial, vertical);
  return std::hypot(std::max(radial, 0.0), std::max(vertical, 0.0));
}

double boxPointSquaredDistance(const AxisBox& box, const Eigen::Vector3d& point) {
  return (box.lower - point).cwiseMax(point - box.upper).cwiseMax(0.0).squaredNorm();
}

}  // namespace

double distanceToBox(const Eigen::Vector3d& point, const OrientedBox& box) {
  return pointBoxDistance(point, box);
}
double distanceToCylinder(const Eigen::Vector3d& point, const Cylinder& cylinder) {
  return pointCylinderDistance(point, cylinder);
}

Polyhedron AxisBox::toPolyhedron() const {
  Polyhedron::Normals normals(6, 3);
  Eigen::VectorXd offsets(6);
  for (int axis = 0; axis < 3; ++axis) {
    normals.row(2 * axis) = Eigen::RowVector3d::Unit(axis);
    normals.row(2 * axis + 1) = -Eigen::RowVector3d::Unit(axis);
    offsets(2 * axis) = upper(axis);
    offsets(2 * axis + 1) = -lower(axis);
  }
  return Polyhedron(normals, offsets);
}

void validateWorld(const World& world) {
  if (!world.bounds_min.allFinite())
    fail("world.bounds_min", vectorText(world.bounds_min), "must be finite");
  if (!world.bounds_max.allFinite())
    fail("world.bounds_max", vectorText(world.bounds_max), "must be finite");
  if (!(world.bounds_min.array() < world.bounds_max.array()).all()) {
    fail("world.bounds_max", vectorText(world.bounds_max),
         "must exceed world.bounds_min = " + vectorText(world.bounds_min) + " on every axis");
  }
  for (std::size_t i = 0; i < world.boxes.size(); ++i) {
    const OrientedBox& box = world.boxes[i];
    const std::string field = "world.boxes[" + std::to_string(i) + "]";
    if (!box.center.allFinite()) fail(field + ".center", vectorText(box.center), "must be finite");
    if (!box.half_extent.allFinite() || !(box.half_extent.array() > 0.0).all()) {
      fail(field + ".half_extent", vectorText(box.half_extent), "must be positive and finite");
    }
    const double orthonormality =
        (box.rotation.transpose() * box.rotation - Eigen::Matrix3d::Identity())
            .cwiseAbs()
            .maxCoeff();
    if (!box.rotation.allFinite() || !(orthonormality <= 1e-9) ||
        box.rotation.determinant() < 0.0) {
      std::ostringstream value;
      value << "[" << box.rotation.row(0) << "; " << box.rotation.row(1) << "; "
            << box.rotation.row(2) << "]";
      fail(field + ".rotation", value.str(), "must be orthonormal (to 1e-9) with determinant +1");
    }
  }
  for (std::size_t i = 0; i < world.cylinders.size(); ++i) {
    const Cylinder& cylinder = world.cylinders[i];
    const std::string field = "world.cylinders[" + std::to_string(i) + "]";
    if (!cylinder.center.allFinite()) {
      fail(field + ".center", vectorText({cylinder.center.x(), cylinder.center.y(), 0.0}),
           "must be finite");
    }
    if (!(cylinder.radius > 0.0) || !std::isfinite(cylinder.radius)) {
      fail(field + ".radius", shortestNumberText(cylinder.radius), "must be positive and finite");
    }
    if (!std::isfinite(cylinder.z_min) || !std::isfinite(cylinder.z_max) ||
        !(cylinder.z_min < cylinder.z_max)) {
      fail(field + ".z_max", shortestNumberText(cylinder.z_max),
           "must be finite and exceed z_min = " + shortestNumberText(cylinder.z_min));
    }
  }
  for (std::size_t i = 0; i < world.points.size(); ++i) {
    if (!world.points[i].allFinite()) {
      fail("world.points[" + std::to_string(i) + "]", vectorText(world.points[i]),
           "must be finite");
    }
  }
}

InflatedObstacles::InflatedObstacles(const World& world, double radius)
    : world_(world), radius_(radius) {
  validateWorld(world_);
  if (!(radius >= 0.0) || !std::isfinite(radius)) {
    fail("vehicle_radius", shortestNumberText(radius), "must be finite and >= 0");
  }
  free_bounds_ = {world_.bounds_min + Eigen::Vector3d::Constant(radius),
                  world_.bounds_max - Eigen::Vector3d::Constant(radius)};
  if (!(free_bounds_.lower.array() < free_bounds_.upper.array()).all()) {
    fail("vehicle_radius", shortestNumberText(radius),
         "leaves no free space inside the world bounds (the bounds are walls inflated by it)");
  }
  // Cells about a few radii wide: a growth slab (step + 2 radii thick) touches a few layers.
  grid_ = PointGrid(world_.points, std::max(0.25, 2.0 * radius));
  const Eigen::Vector3d reach = Eigen::Vector3d::Constant(radius);
  for (const OrientedBox& box : world_.boxes) {
    AxisBox bounds = obstacleBoxBounds(box);
    box_reach_.push_back({bounds.lower - reach, bounds.upper + reach});
    box_axis_aligned_.push_back(isAxisPermutation(box.rotation));
  }
  for (const Cylinder& cylinder : world_.cylinders) {
    const Eigen::Vector3d lower(cylinder.center.x() - cylinder.radius,
                                cylinder.center.y() - cylinder.radius, cylinder.z_min);
    const Eigen::Vector3d upper(cylinder.center.x() + cylinder.radius,
                                cylinder.center.y() + cylinder.radius, cylinder.z_max);
    cylinder_reach_.push_back({lower - reach, upper + reach});
  }
}

double InflatedObstacles::clearance(const Eigen::Vector3d& point) const {
  const Eigen::Vector3d to_lower = point - world_.bounds_min;
  const Eigen::Vector3d to_upper = world_.bounds_max - point;
  double nearest = std::min(to_lower.minCoeff(), to_upper.minCoeff());
  for (const OrientedBox& box : world_.boxes)
    nearest = std::min(nearest, pointBoxDistance(point, box));
  for (const Cylinder& cylinder : world_.cylinders) {
    nearest = std::min(nearest, pointCylinderDistance(point, cylinder));
  }
  if (!grid_.empty()) {
    // Widen the search until a point is found within the searched half width (then no point
    // outside the search box can be nearer), or the search box already beats `nearest`.
    double half_width = grid_.cellSize();
    double nearest_squared = kInfinity;
    while (true) {
      const Eigen::Vector3d half = Eigen::Vector3d::Constant(half_width);
      grid_.anyInBox(point - half, point + half, [&](const Eigen::Vector3d& p) {
        nearest_squared = std::min(nearest_squared, (p - point).squaredNorm());
        return false;
      });
      if (nearest_squared <= half_width * half_width || half_width >= nearest) break;
      half_width *= 2.0;
    }
    nearest = std::min(nearest, std::sqrt(nearest_squared));
  }
  return nearest - radius_;
}

std::string InflatedObstacles::nearestObstacle(const Eigen::Vector3d& point) const {
  const Eigen::Vector3d to_lower = point - world_.bounds_min;
  const Eigen::Vector3d to_upper = world_.bounds_max - point;
  double nearest = std::min(to_lower.minCoeff(), to_upper.minCoeff());
  std::string name = "the world bounds";
  for (std::size_t i = 0; i < world_.boxes.size(); ++i) {
    const double distance = pointBoxDistance(point, world_.boxes[i]);
    if (distance < nearest) {
      nearest = distance;
      name = "world.boxes[" + std::to_string(i) + "]";
    }
  }
  for (std::size_t i = 0; i < world_.cylinders.size(); ++i) {
    const double distance = pointCylinderDistance(point, world_.cylinders[i]);
    if (distance < nearest) {
      nearest = distance;
      name = "world.cylinders[" + std::to_string(i) + "]";
    }
  }
  for (std::size_t i = 0; i < world_.points.size(); ++i) {
    const double distance = (world_.points[i] - point).norm();
    if (distance < nearest) {
      nearest = distance;
      name = "world.points[" + std::to_string(i) + "]";
    }
  }
  return name;
}

bool InflatedObstacles::isPointFree(const Eigen::Vector3d& point) const {
  return clearance(point) >= 0.0;
}

bool InflatedObstacles::isBoxFree(const AxisBox& box) const {
  if (!(box.lower.array() >= free_bounds_.lower.array()).all() ||
      !(box.upper.array() <= free_bounds_.upper.array()).all()) {
    return false;
  }
  const double radius_squared = radius_ * radius_;
  for (std::size_t i = 0; i < world_.boxes.size(); ++i) {
    if (!boxesOverlap(box, box_reach_[i])) continue;
    const OrientedBox& obstacle = world_.boxes[i];
    if (box_axis_aligned_[i]) {
      const AxisBox bounds = obstacleBoxBounds(obstacle);
      double squared = 0.0;
      for (int axis = 0; axis < 3; ++axis) {
        const double gap =
            intervalGap(box.lower(axis), box.upper(axis), bounds.lower(axis), bounds.upper(axis));
        squared += gap * gap;
      }
      if (squared < radius_squared) return false;
    } else {
      const BoxShape free_box{box.center(), Eigen::Matrix3d::Identity(), box.halfExtent()};
      const BoxShape obstacle_shape{obstacle.center, obstacle.rotation, obstacle.half_extent};
      if (!separatedBy(free_box, obstacle_shape, separation())) return false;
    }
  }
  for (std::size_t i = 0; i < world_.cylinders.size(); ++i) {
    if (!boxesOverlap(box, cylinder_reach_[i])) continue;
    const Cylinder& cylinder = world_.cylinders[i];
    const double vertical =
        intervalGap(box.lower.z(), box.upper.z(), cylinder.z_min, cylinder.z_max);
    const double dx =
        std::max({0.0, box.lower.x() - cylinder.center.x(), cylinder.center.x() - box.upper.x()});
    const double dy =
        std::max({0.0, box.lower.y() - cylinder.center.y(), cylinder.center.y() - box.upper.y()});
    const double horizontal = std::max(0.0, std::hypot(dx, dy) - cylinder.radius);
    if (vertical * vertical + horizontal * horizontal < radius_squared) return false;
  }
  const Eigen::Vector3d reach = Eigen::Vector3d::Constant(radius_);
  const bool hit_point = grid_.anyInBox(
      box.lower - reach, box.upper + reach,
      [&](const Eigen::Vector3d& p) { return boxPointSquaredDistance(box, p) < radius_squared; });
  return !hit_point;
}

bool InflatedObstacles::isPolyhedronFree(const Polyhedron& polyhedron) const {
  const std::vector<Eigen::Vector3d> vertices = polyhedronVertices(polyhedron);
  if (vertices.empty()) {
    throw std::invalid_argument(
        "InflatedObstacles::isPolyhedronFree: the polyhedron has no vertices (empty "
        "or unbounded)");
  }
  return isHullFree(polyhedron, vertices);
}

bool InflatedObstacles::isHullFree(const Polyhedron& polyhedron,
                                   const std::vector<Eigen::Vector3d>& vertices) const {
  AxisBox hull_bounds{vertices.front(), vertices.front()};
  for (const Eigen::Vector3d& vertex : vertices) {
    hull_bounds.lower = hull_bounds.lower.cwiseMin(vertex);
    hull_bounds.upper = hull_bounds.upper.cwiseMax(vertex);
  }
  // Vertex round-off (1e-9 feasibility in the enumeration) must not fail a box that was grown
  // exactly to the bounds.
  constexpr double kVertexTolerance = 1e-9;
  if (!(hull_bounds.lower.array() >= free_bounds_.lower.array() - kVertexTolerance).all() ||
      !(hull_bounds.upper.array() <= free_bounds_.upper.array() + kVertexTolerance).all()) {
    return false;
  }
  const PointHull hull{&vertices};
  for (std::size_t i = 0; i < world_.boxes.size(); ++i) {
    if (!boxesOverlap(hull_bounds, box_reach_[i])) continue;
    const OrientedBox& obstacle = world_.boxes[i];
    if (!separatedBy(hull, BoxShape{obstacle.center, obstacle.rotation, obstacle.half_extent},
                     separation()))
      return false;
  }
  for (std::size_t i = 0; i < world_.cylinders.size(); ++i) {
    if (!boxesOverlap(hull_bounds, cylinder_reach_[i])) continue;
    const Cylinder& c = world_.cylinders[i];
    if (!separatedBy(hull, CylinderShape{c.center, c.radius, c.z_min, c.z_max}, separation()))
      return false;
  }
  const Eigen::Vector3d reach = Eigen::Vector3d::Constant(radius_);
  const bool hit_point = grid_.anyInBox(hull_bounds.lower - reach, hull_bounds.upper + reach,
                                        [&](const Eigen::Vector3d& p) {
                                          // dist(p, P) >= the largest face violation (unit
                                          // normals): decides most points at once.
                                          const double violation = polyhedron.signedDistance(p);
                                          if (violation >= radius_) return false;
                                          if (violation <= 0.0) return true;
                                          return !separatedBy(hull, PointShape{p}, separation());
                                        });
  return !hit_point;
}

}  // namespace cmpcc::planning
