#pragma once
/// @file
/// Chebyshev centre of a polyhedron: the centre and radius of the largest inscribed ball.

#include <Eigen/Core>
#include <vector>

#include "cmpcc/geometry/linear_program.hpp"
#include "cmpcc/geometry/polyhedron.hpp"

namespace cmpcc {

/// Largest ball inside { x : n_i . x <= d_i }.
struct ChebyshevBall {
  /// optimal: centre/radius valid. unbounded: balls of any radius fit (e.g. a half-space).
  LpStatus status = LpStatus::optimal;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< m
  /// m. Negative when the polyhedron is empty (then -radius is the least uniform inward shift
  /// of the faces that makes them consistent); ~0 for a flat (degenerate) polyhedron.
  double radius = 0.0;
  /// Faces (indices into the polyhedron) that touch the ball and pin its size.
  std::vector<Eigen::Index> touching_faces;
};

/// Solves max r s.t. n_i . x + r <= d_i (unit normals, as Polyhedron stores them) with the
/// dense simplex of linear_program.hpp. Deterministic. A polyhedron without faces gives
/// status unbounded.
ChebyshevBall chebyshevCenter(const Polyhedron& polyhedron);

/// The Chebyshev ball of the intersection a ∩ b (faces of a, then faces of b). The
/// intersection has an interior iff the radius is positive.
ChebyshevBall chebyshevCenterOfIntersection(const Polyhedron& a, const Polyhedron& b);

}  // namespace cmpcc
