#include "cmpcc/geometry/polyhedron_distance.hpp"

namespace cmpcc {

double distanceToBoundary(const Polyhedron& polyhedron, const Eigen::Vector3d& point) {
  return -polyhedron.signedDistance(point);
}

}  // namespace cmpcc
