#pragma once
// Independent exact distances for the planner tests: closed forms and brute-force pairs of
// features, none of them the GJK or the point grid the planner uses.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "cmpcc/planning/obstacle_inflation.hpp"
#include "cmpcc/planning/world.hpp"

namespace cmpcc::planning::test {

/// Squared distance between segments [p1, q1] and [p2, q2] (Ericson, Real-Time Collision
/// Detection, 5.1.9), exact up to rounding.
inline double segmentSegmentSquared(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                                    const Eigen::Vector3d& p2, const Eigen::Vector3d& q2) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= 1e-30 && e <= 1e-30) return r.squaredNorm();
  if (a <= 1e-30) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-30) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denominator = a * e - b * b;
      s = denominator > 0.0 ? std::clamp((b * f - c * e) / denominator, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p1 + d1 * s - (p2 + d2 * t)).squaredNorm();
}

/// The 8 corners and 12 edges of a box given by centre, rotation and half extents.
struct BoxFeatures {
  std::array<Eigen::Vector3d, 8> corners;
  std::vector<std::pair<int, int>> edges;
};

inline BoxFeatures boxFeatures(const Eigen::Vector3d& center, const Eigen::Matrix3d& rotation,
                               const Eigen::Vector3d& half) {
  BoxFeatures features;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d sign((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0);
    features.corners[static_cast<std::size_t>(i)] = center + rotation * sign.cwiseProduct(half);
  }
  for (int i = 0; i < 8; ++i) {
    for (int bit : {1, 2, 4}) {
      if (!(i & bit)) features.edges.emplace_back(i, i | bit);
    }
  }
  return features;
}

/// Point to oriented box distance (0 inside), by clamping in the box frame.
inline double pointOrientedBoxDistance(const Eigen::Vector3d& point, const Eigen::Vector3d& center,
                                       const Eigen::Matrix3d& rotation,
                                       const Eigen::Vector3d& half) {
  const Eigen::Vector3d local = rotation.transpose() * (point - center);
  return (local.cwiseAbs() - half).cwiseMax(0.0).norm();
}

/// Separating-axis test for two oriented boxes (15 axes): true when they intersect.
inline bool boxesIntersect(const BoxFeatures& a, const Eigen::Matrix3d& ra, const BoxFeatures& b,
                           const Eigen::Matrix3d& rb) {
  std::vector<Eigen::Vector3d> axes;
  for (int i = 0; i < 3; ++i) {
    axes.push_back(ra.col(i));
    axes.push_back(rb.col(i));
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d cross = ra.col(i).cross(rb.col(j));
      if (cross.norm() > 1e-12) axes.push_back(cross.normalized());
    }
  }
  for (const Eigen::Vector3d& axis : axes) {
    double min_a = 1e300, max_a = -1e300, min_b = 1e300, max_b = -1e300;
    for (const Eigen::Vector3d& c : a.corners) {
      min_a = std::min(min_a, axis.dot(c));
      max_a = std::max(max_a, axis.dot(c));
    }
    for (const Eigen::Vector3d& c : b.corners) {
      min_b = std::min(min_b, axis.dot(c));
      max_b = std::max(max_b, axis.dot(c));
    }
    if (max_a < min_b || max_b < min_a) return false;
  }
  return true;
}

/// Exact distance between an axis-aligned box and an oriented box: 0 when they intersect (SAT),
/// else the minimum over vertex-to-box distances both ways and edge-edge pairs (the closest
/// pair of two disjoint polytopes is a vertex-face or an edge-edge pair).
inline double axisBoxOrientedBoxDistance(const AxisBox& box, const OrientedBox& obstacle) {
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  const BoxFeatures a = boxFeatures(box.center(), identity, box.halfExtent());
  const BoxFeatures b = boxFeatures(obstacle.center, obstacle.rotation, obstacle.half_extent);
  if (boxesIntersect(a, identity, b, obstacle.rotation)) return 0.0;
  double best = 1e300;
  for (const Eigen::Vector3d& c : a.corners) {
    best = std::min(best, pointOrientedBoxDistance(c, obstacle.center, obstacle.rotation,
                                                   obstacle.half_extent));
  }
  for (const Eigen::Vector3d& c : b.corners) {
    best = std::min(best, pointOrientedBoxDistance(c, box.center(), identity, box.halfExtent()));
  }
  for (const auto& [i, j] : a.edges) {
    for (const auto& [k, l] : b.edges) {
      best =
          std::min(best, std::sqrt(segmentSegmentSquared(a.corners[static_cast<std::size_t>(i)],
                                                         a.corners[static_cast<std::size_t>(j)],
                                                         b.corners[static_cast<std::size_t>(k)],
                                                         b.corners[static_cast<std::size_t>(l)])));
    }
  }
  return best;
}

/// Distance between an axis-aligned box and a vertical cylinder: the cylinder is the union of
/// its discs, so dist = min over z of hypot(vertical gap, disc-to-rectangle gap), and both
/// terms are separable: the disc gap does not depend on z.
inline double axisBoxCylinderDistance(const AxisBox& box, const Cylinder& cylinder) {
  const double dx =
      std::max({0.0, box.lower.x() - cylinder.center.x(), cylinder.center.x() - box.upper.x()});
  const double dy =
      std::max({0.0, box.lower.y() - cylinder.center.y(), cylinder.center.y() - box.upper.y()});
  const double horizontal = std::max(0.0, std::hypot(dx, dy) - cylinder.radius);
  const double vertical =
      std::max({0.0, cylinder.z_min - box.upper.z(), box.lower.z() - cylinder.z_max});
  return std::hypot(horizontal, vertical);
}

/// Point to axis-aligned box distance (0 inside).
inline double pointAxisBoxDistance(const Eigen::Vector3d& point, const AxisBox& box) {
  return (box.lower - point).cwiseMax(point - box.upper).cwiseMax(0.0).norm();
}

/// The polyhedron of a corridor as an axis-aligned box (faces +x, -x, +y, -y, +z, -z).
inline AxisBox asAxisBox(const Polyhedron& polyhedron) {
  AxisBox box;
  for (int axis = 0; axis < 3; ++axis) {
    box.upper(axis) = polyhedron.offset(2 * axis);
    box.lower(axis) = -polyhedron.offset(2 * axis + 1);
  }
  return box;
}

}  // namespace cmpcc::planning::test

#include "cmpcc/geometry/polyhedron_vertices.hpp"

namespace cmpcc::planning::test {

/// Distance from a point to a bounded convex polyhedron (0 inside), from its face polygons: the
/// nearest point of the boundary lies on a face; on a face it is the projection when that falls
/// inside the polygon, else on one of its edges.
inline double pointPolyhedronDistance(const Eigen::Vector3d& point, const Polyhedron& polyhedron,
                                      const std::vector<FacePolygon>& faces) {
  if (polyhedron.contains(point)) return 0.0;
  double best = 1e300;
  for (const FacePolygon& face : faces) {
    const Eigen::Vector3d normal = polyhedron.normal(face.face);
    const Eigen::Vector3d projected =
        point - (normal.dot(point) - polyhedron.offset(face.face)) * normal;
    bool inside = true;
    const std::size_t n = face.vertices.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d& a = face.vertices[i];
      const Eigen::Vector3d& b = face.vertices[(i + 1) % n];
      inside = inside && (b - a).cross(projected - a).dot(normal) >= -1e-12;
    }
    if (inside) best = std::min(best, (point - projected).norm());
    for (std::size_t i = 0; i < n; ++i) {
      best = std::min(best, std::sqrt(segmentSegmentSquared(point, point, face.vertices[i],
                                                            face.vertices[(i + 1) % n])));
    }
  }
  return best;
}

/// Distance between a bounded convex polyhedron and an oriented box, by features (both ways
/// vertex-to-body, edge-edge pairs); 0 when a vertex of one is inside the other or an edge of
/// one crosses a face of the other (checked by the edge-edge and vertex terms reaching zero is
/// not enough, so an intersection is tested with the box's SAT axes plus the face normals).
inline double polyhedronOrientedBoxDistance(const Polyhedron& polyhedron,
                                            const std::vector<FacePolygon>& faces,
                                            const std::vector<Eigen::Vector3d>& vertices,
                                            const OrientedBox& box) {
  const BoxFeatures b = boxFeatures(box.center, box.rotation, box.half_extent);
  // Separating axes of two convex polytopes: the face normals of each and the edge cross
  // products; no separating axis -> they intersect.
  std::vector<Eigen::Vector3d> axes;
  for (const FacePolygon& face : faces) axes.push_back(polyhedron.normal(face.face));
  for (int i = 0; i < 3; ++i) axes.push_back(box.rotation.col(i));
  std::vector<Eigen::Vector3d> edge_directions;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> edges;
  for (const FacePolygon& face : faces) {
    for (std::size_t i = 0; i < face.vertices.size(); ++i) {
      edges.emplace_back(face.vertices[i], face.vertices[(i + 1) % face.vertices.size()]);
    }
  }
  for (const auto& edge : edges) {
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d cross = (edge.second - edge.first).cross(box.rotation.col(i));
      if (cross.norm() > 1e-9) axes.push_back(cross.normalized());
    }
  }
  bool separated = false;
  for (const Eigen::Vector3d& axis : axes) {
    double min_a = 1e300, max_a = -1e300, min_b = 1e300, max_b = -1e300;
    for (const Eigen::Vector3d& v : vertices) {
      min_a = std::min(min_a, axis.dot(v));
      max_a = std::max(max_a, axis.dot(v));
    }
    for (const Eigen::Vector3d& c : b.corners) {
      min_b = std::min(min_b, axis.dot(c));
      max_b = std::max(max_b, axis.dot(c));
    }
    if (max_a < min_b || max_b < min_a) {
      separated = true;
      break;
    }
  }
  if (!separated) return 0.0;
  double best = 1e300;
  for (const Eigen::Vector3d& v : vertices) {
    best = std::min(best, pointOrientedBoxDistance(v, box.center, box.rotation, box.half_extent));
  }
  for (const Eigen::Vector3d& c : b.corners)
    best = std::min(best, pointPolyhedronDistance(c, polyhedron, faces));
  for (const auto& edge : edges) {
    for (const auto& [k, l] : b.edges) {
      best = std::min(best, std::sqrt(segmentSegmentSquared(
                                edge.first, edge.second, b.corners[static_cast<std::size_t>(k)],
                                b.corners[static_cast<std::size_t>(l)])));
    }
  }
  return best;
}

/// A lower bound on the distance between a polyhedron and a vertical cylinder from a dense
/// sampling of the cylinder's surface (rings every `step` in height and along each ring): every
/// point of the cylinder's side is within `step` of a sample, so the distance to the side is >=
/// min over samples - step. The end discs are not sampled: in the random worlds every cylinder
/// runs from the floor to the ceiling or higher, so its discs lie outside the free bounds.
/// Capped at 1 m.
inline double polyhedronCylinderDistanceLowerBound(const Polyhedron& polyhedron,
                                                   const std::vector<FacePolygon>& faces,
                                                   const Cylinder& cylinder, double step) {
  double best = 1e300;
  // Only the part of the cylinder within `reach` in height of the polyhedron can be nearer
  // than `reach`; the rest is at least that far.
  double z_low = 1e300, z_high = -1e300;
  for (const FacePolygon& face : faces) {
    for (const Eigen::Vector3d& v : face.vertices) {
      z_low = std::min(z_low, v.z());
      z_high = std::max(z_high, v.z());
    }
  }
  const double reach = 1.0;
  const double bottom = std::max(cylinder.z_min, z_low - reach),
               top = std::min(cylinder.z_max, z_high + reach);
  if (bottom > top) return reach;
  const int rings = std::max(2, static_cast<int>(std::ceil((top - bottom) / step)) + 1);
  const int around =
      std::max(8, static_cast<int>(std::ceil(2.0 * 3.14159265358979 * cylinder.radius / step)));
  for (int i = 0; i < rings; ++i) {
    const double z = bottom + (top - bottom) * i / (rings - 1);
    for (int j = 0; j < around; ++j) {
      const double angle = 2.0 * 3.14159265358979 * j / around;
      const Eigen::Vector3d p(cylinder.center.x() + cylinder.radius * std::cos(angle),
                              cylinder.center.y() + cylinder.radius * std::sin(angle), z);
      best = std::min(best, pointPolyhedronDistance(p, polyhedron, faces));
    }
  }
  return best - step;
}

}  // namespace cmpcc::planning::test
