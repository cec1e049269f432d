#include "cmpcc/geometry/polyhedron.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "cmpcc/core/number_text.hpp"

namespace cmpcc {

Polyhedron::Polyhedron(const Normals& normals, const Eigen::VectorXd& offsets)
    : normals_(normals), offsets_(offsets) {
  if (normals_.rows() != offsets_.size()) {
    throw std::invalid_argument("polyhedron: " + std::to_string(normals_.rows()) + " normals but " +
                                std::to_string(offsets_.size()) + " offsets");
  }
  for (Eigen::Index face = 0; face < normals_.rows(); ++face) {
    const double length = normals_.row(face).norm();
    if (!std::isfinite(length) || !std::isfinite(offsets_(face))) {
      throw std::invalid_argument("polyhedron: face " + std::to_string(face) +
                                  " has a non-finite normal or offset");
    }
    if (length < 1e-12) {
      throw std::invalid_argument("polyhedron: face " + std::to_string(face) +
                                  " has a zero normal (length " + shortestNumberText(length) + ")");
    }
    normals_.row(face) /= length;
    offsets_(face) /= length;
  }
}

double Polyhedron::signedDistance(const Eigen::Vector3d& point) const {
  if (normals_.rows() == 0) {
    return -std::numeric_limits<double>::infinity();
  }
  // A loop rather than an Eigen product expression: no temporary, so no allocation per call.
  double worst = -std::numeric_limits<double>::infinity();
  for (Eigen::Index face = 0; face < normals_.rows(); ++face) {
    const double violation = normals_.row(face).dot(point) - offsets_(face);
    worst = violation > worst ? violation : worst;
  }
  return worst;
}

bool Polyhedron::contains(const Eigen::Vector3d& point, double tolerance) const {
  for (Eigen::Index face = 0; face < normals_.rows(); ++face) {
    if (normals_.row(face).dot(point) > offsets_(face) + tolerance) {
      return false;
    }
  }
  return true;
}

bool Polyhedron::setFace(Eigen::Index face, const Eigen::Vector3d& normal, double offset) {
  const double length = normal.norm();
  if (face < 0 || face >= normals_.rows() || !std::isfinite(length) || !std::isfinite(offset) ||
      length < 1e-12) {
    return false;
  }
  normals_.row(face) = normal.transpose() / length;
  offsets_(face) = offset / length;
  return true;
}

}  // namespace cmpcc
