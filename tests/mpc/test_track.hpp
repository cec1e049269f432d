#pragma once
// The procedural test track of the controller tests: the built-in figure-eight lap and its
// corridor of 40 oriented (partly chamfered) boxes.

#include <algorithm>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"

namespace cmpcc::test {

constexpr double kLapTime = 20.0;

// Largest margin by which `point` is inside some polyhedron (> 0 inside, m).
inline double corridorClearance(const Corridor& corridor, const Eigen::Vector3d& point) {
  double best = -1e300;
  for (const Polyhedron& polyhedron : corridor.polyhedra()) {
    best = std::max(best, -polyhedron.signedDistance(point));
  }
  return best;
}

}  // namespace cmpcc::test
