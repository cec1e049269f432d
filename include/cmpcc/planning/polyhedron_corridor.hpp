#pragma once
/// @file
/// General convex polyhedra around a seed (IRIS/FIRI-like): the largest inscribed ellipsoid,
/// then separating half-spaces that keep the inflated obstacles out, iterated.

#include <Eigen/Core>
#include <vector>

#include "cmpcc/geometry/polyhedron.hpp"
#include "cmpcc/planning/obstacle_inflation.hpp"

namespace cmpcc::planning {

struct PolyhedronGrowthSettings {
  /// m. The polyhedron stays inside the cube of this half size around the seed's centre.
  double max_half_size = 3.0;
  /// Rounds of (ellipsoid, half-spaces).
  int iterations = 3;

  /// Throws std::invalid_argument naming the field and value when out of range.
  void validate() const;
};

/// A free polyhedron containing the free `seed` box (and so the seed points, which it holds).
/// Throws std::invalid_argument when the seed is not free.
Polyhedron growPolyhedron(const InflatedObstacles& obstacles, const AxisBox& seed,
                          const std::vector<Eigen::Vector3d>& seed_points,
                          const PolyhedronGrowthSettings& settings);

}  // namespace cmpcc::planning
