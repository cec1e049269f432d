#pragma once
/// @file
/// Vertex enumeration of a bounded polyhedron and the polygon of each face (for drawing and for
/// brute-force checks; set-up time only, it allocates).

#include <Eigen/Core>
#include <vector>

#include "cmpcc/geometry/polyhedron.hpp"

namespace cmpcc {

struct VertexSettings {
  /// A candidate vertex is kept when it satisfies every face within this (m). Default 1e-9.
  double feasibility_tolerance = 1e-9;
  /// Candidates closer than this (m) are one vertex. Default 1e-7.
  double merge_tolerance = 1e-7;
  /// Plane triples whose normals' determinant is below this are treated as parallel. Default 1e-10.
  double determinant_tolerance = 1e-10;

  /// Throws std::invalid_argument when a tolerance is negative or not finite.
  void validate() const;
};

/// Vertices of a bounded polyhedron: intersections of face-plane triples that satisfy every
/// face, merged. O(F^3 * F) for F faces. Ordered by first discovery over (i < j < k), so the
/// result is deterministic. An empty polyhedron gives no vertices.
std::vector<Eigen::Vector3d> polyhedronVertices(const Polyhedron& polyhedron,
                                                const VertexSettings& settings = {});

/// One face drawn as a convex polygon.
struct FacePolygon {
  Eigen::Index face = 0;  ///< index of the face in the polyhedron
  /// Vertices on the face plane, counter-clockwise when seen from outside (looking along
  /// -normal), i.e. (v1 - v0) x (v2 - v0) points along the outward normal.
  std::vector<Eigen::Vector3d> vertices;
};

/// The polygon of every face that has an area (at least 3 vertices); faces touching the
/// polyhedron only in an edge or a vertex (redundant faces) are left out.
std::vector<FacePolygon> polyhedronFacePolygons(const Polyhedron& polyhedron,
                                                const VertexSettings& settings = {});

}  // namespace cmpcc
