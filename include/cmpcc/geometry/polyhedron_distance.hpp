#pragma once
/// @file
/// Distance from a point inside a polyhedron to its boundary.

#include <Eigen/Core>

#include "cmpcc/geometry/polyhedron.hpp"

namespace cmpcc {

/// min_i (d_i - n_i . x) (m), with the unit normals Polyhedron stores. For a point inside it is
/// the exact Euclidean distance to the boundary, whether or not the H-representation has
/// redundant faces (the complement of a convex set is the union of its faces' open
/// half-spaces). For a point outside it is negative: minus the largest face violation, whose
/// magnitude is a lower bound on the distance to the polyhedron. Equals -signedDistance(x).
/// Allocation-free.
double distanceToBoundary(const Polyhedron& polyhedron, const Eigen::Vector3d& point);

}  // namespace cmpcc
