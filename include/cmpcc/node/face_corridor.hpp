#pragma once
/// @file
/// A corridor from polyhedra given face by face as a point on the face's plane and its outward
/// normal (`decomp_ros_msgs/Polyhedron`, the authors' planner's message).

#include <Eigen/Core>
#include <vector>

#include "cmpcc/geometry/corridor.hpp"

namespace cmpcc::node {

struct FacePolyhedron {
  std::vector<Eigen::Vector3d> points;   ///< one point on each face's plane
  std::vector<Eigen::Vector3d> normals;  ///< the face's outward normal (any length > 0)
};

/// Face j of polyhedron i is {q : n_j . (q - p_j) <= 0}. Every polyhedron is cleaned as the file
/// loaders clean theirs (duplicated and redundant faces dropped). Throws std::invalid_argument
/// naming the polyhedron (and face) when: there are none, sizes differ, a value is not finite, a
/// normal is zero, or a polyhedron is empty, flat or unbounded.
Corridor corridorFromFaces(const std::vector<FacePolyhedron>& polyhedra);

}  // namespace cmpcc::node
