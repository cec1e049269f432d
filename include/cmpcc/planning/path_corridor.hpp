#pragma once
/// @file
/// A chain of free convex polyhedra along a taught path: each grown from a seed around a piece of
/// the path, consecutive ones sharing a ball of at least min_overlap, the chain covering the
/// path. Also where the reference should hand over from one polyhedron to the next.

#include <cstddef>
#include <vector>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/planning/global_planner.hpp"
#include "cmpcc/planning/obstacle_inflation.hpp"
#include "cmpcc/planning/taught_polyline.hpp"

namespace cmpcc::planning {

struct PathCorridorSettings {
  CorridorKind kind = CorridorKind::box;
  double max_half_size = 3.0;  ///< m, see PlannerSettings
  double min_overlap = 0.1;    ///< m, see PlannerSettings
  double growth_step = 0.1;    ///< m, box faces move by this per round
  /// m. The path is checked at samples this far apart (vertices included; the chord between two
  /// samples is on the path, so a convex polyhedron holding both holds the chord).
  double sample_step = 0.05;
};

struct PathCorridor {
  Corridor corridor;
  /// handover_arc[i]: arc length (m) along the path at which the reference passes from
  /// polyhedron i to polyhedron i + 1 (closed: the last entry hands the last polyhedron over to
  /// the first, and may exceed the path length: read modulo it). Chosen where the path is
  /// deepest inside both. Size: polyhedra - 1 (open) or polyhedra (closed), increasing.
  std::vector<double> handover_arc;
  /// Each polyhedron's seed began at this arc length (m).
  std::vector<double> seed_arc;
};

/// Throws std::invalid_argument when a path point is not free (a waypoint inside an inflated
/// obstacle, or the path leaving the free bounds: the message names the point, its arc length
/// and the obstacle), or when the free space at some point is too narrow for a ball of
/// min_overlap (no overlap could be guaranteed there).
PathCorridor buildPathCorridor(const InflatedObstacles& obstacles, const TaughtPolyline& path,
                               const PathCorridorSettings& settings);

/// The polyhedron a reference at arc length `arc` should be in (the handover rules above).
std::size_t activePolyhedron(const PathCorridor& corridor, double arc, double path_length,
                             bool closed);

}  // namespace cmpcc::planning
