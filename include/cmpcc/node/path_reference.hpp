#pragma once
/// @file
/// A reference trajectory from a stamped path (a `nav_msgs/Path` whose pose stamps are the
/// times, or any list of timed waypoints): the C2 cubic spline through every pose.

#include <Eigen/Core>
#include <vector>

#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::node {

struct StampedPath {
  std::vector<double> times;  ///< s, strictly increasing (any origin: the fit starts at 0)
  std::vector<Eigen::Vector3d> positions;
};

/// The C2 cubic spline through the poses, its time starting at 0 (the first stamp). A path
/// whose last pose repeats the first (within 1e-6 m) is a closed lap (periodic spline), any
/// other path is open (not-a-knot ends). Throws std::invalid_argument saying what is wrong and
/// where (pose index and value): fewer than 4 poses, sizes that differ, a non-finite value,
/// stamps that do not increase, or two poses less than 1e-4 s apart.
Trajectory referenceFromPath(const StampedPath& path);

}  // namespace cmpcc::node
