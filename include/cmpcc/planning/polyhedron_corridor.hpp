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

/// A free polyhedron containing the free `seed` box (and so the seed points inside it), IRIS
/// style: round 0 takes an ellipsoid around the seed, long along the seed points; each round
/// adds, nearest obstacle first (in the ellipsoid's metric), the half-space tangent to that
/// obstacle's nearest point in the metric, pulled back by the radius (plus 1e-6 m), skipping
/// obstacles some half-space already keeps out; a half-space that would cut the seed is replaced
/// by the one through the seed's and the obstacle's nearest pair. The next round's ellipsoid is
/// centred at the polyhedron's Chebyshev centre, that radius across and as long as fits along
/// the seed. Bounded by the free bounds and the cube of max_half_size around the seed centre;
/// redundant faces removed. Throws std::invalid_argument when the seed is not free.
Polyhedron growPolyhedron(const InflatedObstacles& obstacles, const AxisBox& seed,
                          const std::vector<Eigen::Vector3d>& seed_points,
                          const PolyhedronGrowthSettings& settings);

}  // namespace cmpcc::planning
