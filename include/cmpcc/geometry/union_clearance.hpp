#pragma once
/// @file
/// Clearance of a point in a corridor: the distance to the boundary of the UNION of the
/// corridor's polyhedra (a point on a face shared by two polyhedra, or inside their overlap, is
/// deep inside, not at 0). docs/formats.md ("Clearance") describes the computation.

#include <Eigen/Core>
#include <cstddef>

#include "cmpcc/geometry/corridor.hpp"

namespace cmpcc {

struct UnionClearanceSettings {
  /// m. A point at most this far outside every face plane of some polyhedron counts as inside
  /// (as in CorridorValidationSettings). Pieces of the outside of the union that contain no
  /// ball of this radius (slits between faces that coincide within the tolerance) are treated
  /// as closed. Default 1e-6.
  double tolerance = 1e-6;

  /// Throws std::invalid_argument unless tolerance is positive and finite.
  void validate() const;
};

struct UnionClearance {
  /// m. Inside the union: the distance from the point to the union's boundary (>= 0; 0 on the
  /// boundary). Outside: minus the distance to the nearest polyhedron (< 0).
  double clearance = 0.0;
  /// The point lies in some polyhedron within the tolerance.
  bool inside = false;
  /// False when a search limit was hit: `clearance` is then a lower bound (inside) of the true
  /// value, never above it. See docs/formats.md.
  bool exact = true;
  /// Inside: the polyhedron whose face holds the nearest boundary point (a polyhedron that
  /// contains the point when one of the active faces belongs to one). Outside: the nearest
  /// polyhedron.
  std::size_t polyhedron = 0;
  /// That polyhedron's face (row index) through the nearest point; -1 when the point itself is
  /// on the boundary of no single face (e.g. clearance 0 outside every polyhedron).
  Eigen::Index face = -1;
  /// The nearest point of the union's boundary (inside) or of the nearest polyhedron
  /// (outside), world frame, m.
  Eigen::Vector3d nearest = Eigen::Vector3d::Zero();
};

/// Clearance of `point` in the union of `corridor`'s polyhedra. Deterministic. Exact (to
/// rounding) in every case the search limits allow (up to 8 polyhedra within reach of the
/// point: a chain corridor has 2-4 unless its polyhedra are much smaller than the clearance);
/// a lower bound, flagged by `exact`, otherwise.
/// Throws std::invalid_argument on an empty corridor or invalid settings.
UnionClearance unionClearance(const Corridor& corridor, const Eigen::Vector3d& point,
                              const UnionClearanceSettings& settings = {});

}  // namespace cmpcc
