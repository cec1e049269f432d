#pragma once
/// @file
/// Face-only hand-overs: consecutive corridor polyhedra A and B that meet face to face, without
/// an overlap (A has the face n . x <= d, B the face -n . x <= -d on the same plane H, and the
/// shared face F = A ∩ B has an area), as box-inflation planners hand them over.
///
/// For such a pair the bridge K is A without its face on H intersected with B without its face
/// on H. K is convex, lies in A ∪ B (a point of K on A's side of H meets every face of A, one on
/// B's side every face of B), contains F, and is bounded (each side of it lies in A or in B).
/// Where a normal plane crosses H through F, the union's cross-section there is A's slice and
/// B's slice glued along F's trace, and K's slice is the convex piece of it that reaches across:
/// the room the union really has through the shared face, bounded by walls of the union only
/// (no row on H). docs/decisions.md, "Face-only hand-overs".
///
/// Units: metres. Set-up only (allocates); the tube construction that uses the bridges does not.

#include <Eigen/Core>
#include <vector>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/geometry/polyhedron.hpp"

namespace cmpcc {

/// One face-only hand-over of a corridor.
struct FaceHandover {
  int first = -1;   ///< index of A in the corridor
  int second = -1;  ///< index of B: first + 1, or 0 for the pair (last, first)
  /// K = (A without its face on H) ∩ (B without its face on H), redundant faces removed.
  Polyhedron bridge;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< unit normal of H, from A to B
  double offset = 0.0;                               ///< H: normal . x = offset (m)
};

/// Tolerances of the search. Defaults match the corridor validation's.
struct FaceHandoverSettings {
  /// Two faces lie on one plane, facing each other, when their unit normals sum to at most this
  /// (componentwise) and their offsets to at most `offset_tolerance` in magnitude. Default 1e-9.
  double normal_tolerance = 1e-9;
  /// m. Default 1e-6: a gap or overlap this thin counts as touching (corridor validation counts
  /// points this far outside as inside).
  double offset_tolerance = 1e-6;
  /// m. The shared face must hold a disc of at least this radius (smaller is a touching edge or
  /// corner, not a face to pass through). Default 1e-4.
  double min_face_radius = 1e-4;
};

/// The face-only hand-overs of a corridor, in order of `first`.
struct FaceHandovers {
  std::vector<FaceHandover> handovers;

  bool empty() const { return handovers.empty(); }
  /// Largest face count over the bridges (0 without any): the tube rows a stage may need.
  Eigen::Index maxFaceCount() const;
};

/// Finds the consecutive pairs (i, i + 1), and (last, first) for three or more polyhedra, that
/// meet face to face, and builds their bridges. Pairs that overlap are never face-only (their
/// intersection is not flat). A bridge with more than `max_faces` faces is left out (the tube
/// could not slice it). Deterministic; allocates (set-up).
FaceHandovers findFaceHandovers(const Corridor& corridor, const FaceHandoverSettings& settings = {},
                                Eigen::Index max_faces = 64);

}  // namespace cmpcc
