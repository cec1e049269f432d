#pragma once
/// @file
/// A flight corridor: an ordered chain of convex polyhedra, consecutive ones overlapping.

#include <cstddef>
#include <utility>
#include <vector>

#include "cmpcc/geometry/polyhedron.hpp"

namespace cmpcc {

class Corridor {
 public:
  Corridor() = default;
  explicit Corridor(std::vector<Polyhedron> polyhedra) : polyhedra_(std::move(polyhedra)) {}

  std::size_t size() const { return polyhedra_.size(); }
  bool empty() const { return polyhedra_.empty(); }
  const Polyhedron& polyhedron(std::size_t index) const { return polyhedra_[index]; }
  const std::vector<Polyhedron>& polyhedra() const { return polyhedra_; }
  /// Largest face count over the polyhedra (sizes per-step buffers).
  Eigen::Index maxFaceCount() const {
    Eigen::Index faces = 0;
    for (const Polyhedron& polyhedron : polyhedra_) {
      faces = polyhedron.faceCount() > faces ? polyhedron.faceCount() : faces;
    }
    return faces;
  }

 private:
  std::vector<Polyhedron> polyhedra_;
};

}  // namespace cmpcc
