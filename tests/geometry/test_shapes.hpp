#pragma once
// Small polyhedra shared by the geometry tests.

#include <Eigen/Core>
#include <random>

#include "cmpcc/geometry/polyhedron.hpp"

namespace cmpcc::test {

/// Axis-aligned box [lo, hi].
inline Polyhedron box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Polyhedron::Normals normals(6, 3);
  Eigen::VectorXd offsets(6);
  for (int axis = 0; axis < 3; ++axis) {
    normals.row(2 * axis) = Eigen::Vector3d::Unit(axis).transpose();
    offsets(2 * axis) = hi(axis);
    normals.row(2 * axis + 1) = -Eigen::Vector3d::Unit(axis).transpose();
    offsets(2 * axis + 1) = -lo(axis);
  }
  return Polyhedron(normals, offsets);
}

/// Uniform in [-1, 1) from the raw 64-bit stream: bit-identical on every platform.
inline double uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-52 - 1.0;
}

/// Appends faces (rows [n, d]) to a polyhedron.
inline Polyhedron withFaces(const Polyhedron& polyhedron, const Polyhedron::Normals& normals,
                            const Eigen::VectorXd& offsets) {
  Polyhedron::Normals all(polyhedron.faceCount() + normals.rows(), 3);
  all << polyhedron.normals(), normals;
  Eigen::VectorXd all_offsets(all.rows());
  all_offsets << polyhedron.offsets(), offsets;
  return Polyhedron(all, all_offsets);
}

}  // namespace cmpcc::test
