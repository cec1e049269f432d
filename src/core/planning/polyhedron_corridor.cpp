#include "cmpcc/planning/polyhedron_corridor.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "cmpcc/geometry/chebyshev_center.hpp"
#include "cmpcc/geometry/polyhedron_cleanup.hpp"
#include "cmpcc/planning/convex_distance.hpp"

namespace cmpcc::planning {

void PolyhedronGrowthSettings::validate() const {
  if (!(max_half_size > 0.0) || !std::isfinite(max_half_size)) {
    std::ostringstream message;
    message << "PolyhedronGrowthSettings.max_half_size = " << max_half_size
            << ": must be positive and finite";
    throw std::invalid_argument(message.str());
  }
  if (iterations < 1) {
    throw std::invalid_argument("PolyhedronGrowthSettings.iterations = " +
                                std::to_string(iterations) + ": must be at least 1");
  }
}

namespace {

/// m. Each half-space stays this far inside the tangent to the inflated obstacle, so that the
/// free check (GJK, which must certify distance >= radius) is not decided by rounding.
constexpr double kPlaneMargin = 1e-6;

/// An ellipsoid { center + shape u : |u| <= 1 } (shape invertible).
struct Ellipsoid {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d shape = Eigen::Matrix3d::Identity();
};

/// A convex shape seen in the ellipsoid's unit-ball coordinates y = shape^-1 (x - center).
template <class Shape>
struct InEllipsoidFrame {
  const Shape& shape;
  const Eigen::Matrix3d& inverse;  ///< shape^-1
  const Eigen::Vector3d& center;
  Eigen::Vector3d support(const Eigen::Vector3d& w) const {
    // max over x of w . C^-1 (x - c) = max over x of (C^-T w) . x, shifted.
    return inverse * (shape.support(inverse.transpose() * w) - center);
  }
  Eigen::Vector3d anyPoint() const { return inverse * (shape.anyPoint() - center); }
};

/// One obstacle the polyhedron must keep out (inflated by the radius).
struct Candidate {
  enum class Kind { box, cylinder, point } kind = Kind::point;
  std::size_t index = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // for points
  double metric_distance = 0.0;                     // in the ellipsoid's frame, for the order
};

/// A half-space n . x <= d.
struct HalfSpace {
  Eigen::Vector3d normal;
  double offset = 0.0;
};

class PolyhedronGrower {
 public:
  PolyhedronGrower(const InflatedObstacles& obstacles, const AxisBox& seed,
                   const PolyhedronGrowthSettings& settings)
      : world_(obstacles.world()), seed_(seed), radius_(obstacles.radius()) {
    const Eigen::Vector3d center = seed.center();
    const AxisBox& bounds = obstacles.freeBounds();
    limits_.lower = (center.array() - settings.max_half_size)
                        .matrix()
                        .cwiseMax(bounds.lower)
                        .cwiseMin(seed.lower);
    limits_.upper = (center.array() + settings.max_half_size)
                        .matrix()
                        .cwiseMin(bounds.upper)
                        .cwiseMax(seed.upper);
    const Eigen::Vector3d reach = Eigen::Vector3d::Constant(radius_);
    const AxisBox region{limits_.lower - reach, limits_.upper + reach};
    const auto overlaps = [](const AxisBox& a, const AxisBox& b) {
      return (a.lower.array() <= b.upper.array()).all() &&
             (b.lower.array() <= a.upper.array()).all();
    };
    for (std::size_t i = 0; i < world_.boxes.size(); ++i) {
      if (overlaps(region, obstacles.boxReach(i)))
        candidates_.push_back({Candidate::Kind::box, i, {}, 0.0});
    }
    for (std::size_t i = 0; i < world_.cylinders.size(); ++i) {
      if (overlaps(region, obstacles.cylinderReach(i)))
        candidates_.push_back({Candidate::Kind::cylinder, i, {}, 0.0});
    }
    obstacles.pointGrid().anyInBox(region.lower, region.upper, [&](const Eigen::Vector3d& p) {
      if (region.contains(p)) candidates_.push_back({Candidate::Kind::point, 0, p, 0.0});
      return false;
    });
    for (int i = 0; i < 8; ++i) {
      seed_corners_.emplace_back((i & 1) ? seed.upper.x() : seed.lower.x(),
                                 (i & 2) ? seed.upper.y() : seed.lower.y(),
                                 (i & 4) ? seed.upper.z() : seed.lower.z());
    }
  }

  /// IRIS step: half-spaces keeping every candidate out, tangent to the candidate's nearest
  /// point in the ellipsoid's metric (so they open the polyhedron along the ellipsoid's long
  /// axes), nearest candidates first, a candidate already outside some half-space skipped.
  std::vector<HalfSpace> separate(const Ellipsoid& ellipsoid) {
    const Eigen::Matrix3d inverse = ellipsoid.shape.inverse();
    for (Candidate& candidate : candidates_) {
      candidate.metric_distance = metricNearest(candidate, ellipsoid, inverse).norm();
    }
    std::stable_sort(candidates_.begin(), candidates_.end(),
                     [](const Candidate& a, const Candidate& b) {
                       return a.metric_distance < b.metric_distance;
                     });
    std::vector<HalfSpace> planes;
    for (const Candidate& candidate : candidates_) {
      bool excluded = false;
      for (const HalfSpace& plane : planes) {
        if (lowest(candidate, plane.normal) >= plane.offset + radius_) {
          excluded = true;
          break;
        }
      }
      if (excluded) continue;
      const Eigen::Vector3d nearest = metricNearest(candidate, ellipsoid, inverse);
      Eigen::Vector3d normal = (inverse.transpose() * nearest).normalized();
      HalfSpace plane{normal, lowest(candidate, normal) - radius_ - kPlaneMargin};
      if (!holdsSeed(plane)) {
        // The metric's plane would cut the seed: take the plane through the middle of the
        // seed's and the obstacle's nearest pair instead, which keeps the seed (the seed is at
        // least the radius away from every obstacle).
        normal = seedSeparation(candidate);
        plane = {normal, lowest(candidate, normal) - radius_ - kPlaneMargin};
      }
      planes.push_back(plane);
    }
    return planes;
  }

  Polyhedron assemble(const std::vector<HalfSpace>& planes) const {
    const Eigen::Index faces = static_cast<Eigen::Index>(planes.size()) + 6;
    Polyhedron::Normals normals(faces, 3);
    Eigen::VectorXd offsets(faces);
    for (int axis = 0; axis < 3; ++axis) {
      normals.row(2 * axis) = Eigen::RowVector3d::Unit(axis);
      offsets(2 * axis) = limits_.upper(axis);
      normals.row(2 * axis + 1) = -Eigen::RowVector3d::Unit(axis);
      offsets(2 * axis + 1) = -limits_.lower(axis);
    }
    for (std::size_t i = 0; i < planes.size(); ++i) {
      normals.row(6 + static_cast<Eigen::Index>(i)) = planes[i].normal.transpose();
      offsets(6 + static_cast<Eigen::Index>(i)) = planes[i].offset;
    }
    return cleanPolyhedron(Polyhedron(normals, offsets));
  }

  /// The next ellipsoid: centred at the polyhedron's Chebyshev centre, the Chebyshev radius
  /// across, and as long as fits along `axis` (the seed's direction).
  Ellipsoid inscribed(const Polyhedron& polyhedron, const Eigen::Vector3d& axis) const {
    const ChebyshevBall ball = chebyshevCenter(polyhedron);
    Ellipsoid ellipsoid;
    ellipsoid.center = ball.center;
    const Eigen::Matrix3d frame = frameAlong(axis);
    double major = std::numeric_limits<double>::infinity();
    const double minor = ball.radius;
    for (Eigen::Index f = 0; f < polyhedron.faceCount(); ++f) {
      const Eigen::Vector3d local = frame.transpose() * polyhedron.normal(f);
      const double slack = polyhedron.offset(f) - polyhedron.normal(f).dot(ball.center);
      if (std::abs(local(0)) < 1e-9) continue;
      // major^2 m1^2 + minor^2 (1 - m1^2) <= slack^2 keeps the face out of the ellipsoid.
      const double room = slack * slack - minor * minor * (1.0 - local(0) * local(0));
      major = std::min(major, std::sqrt(std::max(room, 0.0)) / std::abs(local(0)));
    }
    major = std::max(minor, std::min(major, 1e3));
    ellipsoid.shape = frame * Eigen::Vector3d(major, minor, minor).asDiagonal();
    return ellipsoid;
  }

  static Eigen::Matrix3d frameAlong(const Eigen::Vector3d& axis) {
    Eigen::Matrix3d frame;
    frame.col(0) = axis.normalized();
    const Eigen::Vector3d helper =
        std::abs(frame(2, 0)) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
    frame.col(1) = helper.cross(frame.col(0)).normalized();
    frame.col(2) = frame.col(0).cross(frame.col(1));
    return frame;
  }

  const AxisBox& limits() const { return limits_; }

 private:
  /// min over the obstacle of n . y (its support in -n).
  double lowest(const Candidate& candidate, const Eigen::Vector3d& normal) const {
    switch (candidate.kind) {
      case Candidate::Kind::box: {
        const OrientedBox& b = world_.boxes[candidate.index];
        return normal.dot(BoxShape{b.center, b.rotation, b.half_extent}.support(-normal));
      }
      case Candidate::Kind::cylinder: {
        const Cylinder& c = world_.cylinders[candidate.index];
        return normal.dot(CylinderShape{c.center, c.radius, c.z_min, c.z_max}.support(-normal));
      }
      case Candidate::Kind::point:
        return normal.dot(candidate.point);
    }
    return 0.0;
  }

  /// The obstacle's point nearest the ellipsoid centre in the ellipsoid's frame.
  Eigen::Vector3d metricNearest(const Candidate& candidate, const Ellipsoid& ellipsoid,
                                const Eigen::Matrix3d& inverse) const {
    const PointShape origin{Eigen::Vector3d::Zero()};
    const double infinity = std::numeric_limits<double>::infinity();
    switch (candidate.kind) {
      case Candidate::Kind::box: {
        const OrientedBox& b = world_.boxes[candidate.index];
        const BoxShape shape{b.center, b.rotation, b.half_extent};
        return convexDistance(InEllipsoidFrame<BoxShape>{shape, inverse, ellipsoid.center}, origin,
                              infinity, 1e-9)
            .closest;
      }
      case Candidate::Kind::cylinder: {
        const Cylinder& c = world_.cylinders[candidate.index];
        const CylinderShape shape{c.center, c.radius, c.z_min, c.z_max};
        return convexDistance(InEllipsoidFrame<CylinderShape>{shape, inverse, ellipsoid.center},
                              origin, infinity, 1e-9)
            .closest;
      }
      case Candidate::Kind::point:
        return inverse * (candidate.point - ellipsoid.center);
    }
    return Eigen::Vector3d::UnitX();
  }

  /// Unit normal from the seed's nearest point towards the obstacle's.
  Eigen::Vector3d seedSeparation(const Candidate& candidate) const {
    const BoxShape seed{seed_.center(), Eigen::Matrix3d::Identity(), seed_.halfExtent()};
    const double infinity = std::numeric_limits<double>::infinity();
    Eigen::Vector3d difference = Eigen::Vector3d::UnitX();  // seed point - obstacle point
    switch (candidate.kind) {
      case Candidate::Kind::box: {
        const OrientedBox& b = world_.boxes[candidate.index];
        difference =
            convexDistance(seed, BoxShape{b.center, b.rotation, b.half_extent}, infinity, 1e-12)
                .closest;
        break;
      }
      case Candidate::Kind::cylinder: {
        const Cylinder& c = world_.cylinders[candidate.index];
        difference = convexDistance(seed, CylinderShape{c.center, c.radius, c.z_min, c.z_max},
                                    infinity, 1e-12)
                         .closest;
        break;
      }
      case Candidate::Kind::point:
        difference = candidate.point.cwiseMax(seed_.lower).cwiseMin(seed_.upper) - candidate.point;
        break;
    }
    return (-difference).normalized();
  }

  bool holdsSeed(const HalfSpace& plane) const {
    for (const Eigen::Vector3d& corner : seed_corners_) {
      if (plane.normal.dot(corner) > plane.offset) return false;
    }
    return true;
  }

  const World& world_;
  AxisBox seed_;
  double radius_;
  AxisBox limits_;
  std::vector<Candidate> candidates_;
  std::vector<Eigen::Vector3d> seed_corners_;
};

}  // namespace

Polyhedron growPolyhedron(const InflatedObstacles& obstacles, const AxisBox& seed,
                          const std::vector<Eigen::Vector3d>& seed_points,
                          const PolyhedronGrowthSettings& settings) {
  settings.validate();
  if (!obstacles.isBoxFree(seed))
    throw std::invalid_argument("growPolyhedron: the seed box is not free");
  PolyhedronGrower grower(obstacles, seed, settings);
  // The seed's direction: from its first to its last point (a point seed: along x).
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  if (seed_points.size() >= 2 && (seed_points.back() - seed_points.front()).norm() > 1e-9) {
    axis = seed_points.back() - seed_points.front();
  }
  // First ellipsoid: around the seed box, long along the seed (FIRI starts from the seed).
  Ellipsoid ellipsoid;
  ellipsoid.center = seed.center();
  const Eigen::Matrix3d frame = PolyhedronGrower::frameAlong(axis);
  const double minor = seed.halfExtent().minCoeff();
  const double major = std::max(
      minor, 0.5 * (seed_points.empty() ? 0.0 : (seed_points.back() - seed_points.front()).norm()) +
                 minor);
  ellipsoid.shape = frame * Eigen::Vector3d(major, minor, minor).asDiagonal();
  Polyhedron polyhedron = grower.assemble(grower.separate(ellipsoid));
  for (int round = 1; round < settings.iterations; ++round) {
    ellipsoid = grower.inscribed(polyhedron, axis);
    polyhedron = grower.assemble(grower.separate(ellipsoid));
  }
  return polyhedron;
}

}  // namespace cmpcc::planning
