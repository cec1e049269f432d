#pragma once
/// @file
/// The polygon tube of the paper: the safety constraint C pos <= b on one stage's position.
///
/// The normal plane through a reference point p (normal: the unit tangent tau) cuts a convex
/// polyhedron in a convex polygon Omega (the slice). Sweeping each edge of Omega along tau gives
/// one half-space per edge; their intersection (the tube) is the prism Omega + R tau. For the
/// polyhedron face (n, d) that carries an edge, with m = n - (n.tau) tau, the row is
///     (m/|m|) . pos <= (d - (n.tau)(tau.p)) / |m|.
/// Faces whose line misses Omega or only touches it at a vertex, duplicated faces and faces
/// parallel to the normal plane contribute no row.
///
/// Real-time use: the functions here do not allocate; all storage is inside PolygonTube with a
/// fixed capacity of PolygonTube::kMaxFaces faces. Reuse one PolygonTube per stage.
///
/// Units: metres for positions, offsets and tolerances; the tangent is unitless (any non-zero
/// length, normalised inside). Frames: all 3-D quantities are in the frame of the polyhedra.

#include <Eigen/Core>

#include "cmpcc/core/setting_fields.hpp"
#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/geometry/face_handover.hpp"
#include "cmpcc/geometry/polyhedron.hpp"

namespace cmpcc {

/// Outcome of a tube construction. Only ok and outside can come with rows (see PolygonTube).
enum class TubeStatus {
  ok,                ///< p inside (within tolerance), slice bounded with positive area.
  outside,           ///< p outside the polyhedron (corridor: outside every one) by more than
                     ///< the tolerance; rows filled when the slice is still a polygon.
  empty_slice,       ///< p inside, but the plane only touches the polyhedron (point or segment).
  unbounded_slice,   ///< the slice is unbounded (the polyhedron is unbounded); no rows.
  zero_tangent,      ///< the tangent is the zero vector.
  non_finite_input,  ///< the point or the tangent has a NaN or infinite component.
  too_many_faces,    ///< a polyhedron has more than PolygonTube::kMaxFaces faces.
  empty_corridor,    ///< the corridor has no polyhedra.
  invalid_settings,  ///< TubeSettings::invalidField() is not null.
};

/// A short English description of the status (static storage, never null).
const char* toString(TubeStatus status);

/// Tolerances and corridor search options. Validate once at set-up.
struct TubeSettings {
  /// p counts as inside a polyhedron when max_i (n_i . p - d_i) <= this (m). Default 1e-9.
  double containment_tolerance = 1e-9;
  /// A face whose |m| = |n - (n.tau) tau| (the sine of the angle between n and tau) is at most
  /// this is parallel to the normal plane: vacuous there if p is on its inner side within
  /// containment_tolerance, otherwise the slice is empty. The same bound on the sine of the
  /// angle between two slice lines makes them parallel. Unitless, in [0, 1). Default 1e-9.
  double parallel_tolerance = 1e-9;
  /// Slice edges not longer than this (m) are dropped: their face touches Omega at a vertex
  /// only, and parallel lines closer than this are duplicates. Default 1e-9.
  double edge_tolerance = 1e-9;
  /// Corridor search with a hint: polyhedra hint-window .. hint+window are tried first. [0, 1000].
  int window = 2;
  /// Corridor search with a hint: the window wraps around the ends (closed-loop corridors).
  bool wrap_window = false;
  /// Corridor: when p is outside every polyhedron, return the tube of the nearest one (by
  /// signed distance) with status outside instead of no rows.
  bool fallback_to_nearest = true;
  /// Corridor with face-only hand-overs (face_handover.hpp): near one, also try the bridge
  /// through the shared face and keep the slice that leaves p the most of the margin
  /// (buildTube with FaceHandovers). Off: the polyhedra alone, as on corridors with overlaps.
  bool face_handovers = true;

  /// The first field that breaks its rule, or nullptr: the check of validate() without a throw
  /// (buildTube runs it on every call and answers invalid_settings).
  const char* invalidField() const;
  /// Throws std::invalid_argument naming the offending field and its value (the ranges of
  /// tubeSettingFields()).
  void validate() const;
};

/// Every field's name, unit, help and valid range, in declaration order (the ranges validate()
/// and invalidField() check; settings_description.hpp lists them as "tube.<name>").
SettingFields<TubeSettings> tubeSettingFields();

/// The result of a tube construction; fixed capacity (about 5 KB), so reusing it never
/// allocates.
///
/// Rows, faces and vertices share one ordering: counter-clockwise around tau (right-handed:
/// looking against tau, i.e. from its tip). Row i is the edge from vertex i to vertex i+1
/// (mod vertexCount), so row i holds with equality at exactly those two vertices.
struct PolygonTube {
  static constexpr int kMaxFaces = 64;
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor, kMaxFaces, 3>;
  using Offsets = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxFaces, 1>;
  using Points2 = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor, kMaxFaces, 2>;
  using Indices = Eigen::Matrix<int, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxFaces, 1>;

  TubeStatus status = TubeStatus::empty_slice;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< p (m).
  Eigen::Vector3d tangent = Eigen::Vector3d::Zero();  ///< unit tau.
  /// Orthonormal basis of the normal plane; (e1, e2, tau) is right-handed. e1 is tau crossed
  /// with the coordinate axis least aligned with tau (lowest index on ties), normalised.
  Eigen::Vector3d e1 = Eigen::Vector3d::Zero();
  Eigen::Vector3d e2 = Eigen::Vector3d::Zero();

  Rows C;             ///< unit rows of C pos <= b, each parallel to the normal plane.
  Offsets b;          ///< right-hand sides (m).
  Indices faces;      ///< faces(i): the polyhedron face that row i came from.
  Rows vertices;      ///< slice vertices in 3-D (m), on the normal plane.
  Points2 vertices2;  ///< the same vertices as p + x e1 + y e2: row (x, y) (m).
  double area = 0.0;  ///< area of the slice (m^2); 0 when there are no rows.
  /// max_i (n_i . p - d_i) of the chosen polyhedron (m): negative inside.
  double signed_distance = 0.0;
  /// Corridor: index of the chosen polyhedron; with outside the nearest one (least signed
  /// distance). -1 for single polyhedra and for input errors. With a bridge: the polyhedron
  /// of its pair that holds p (the first one when both do).
  int polyhedron = -1;
  /// Index into FaceHandovers::handovers of the bridge whose slice this is; -1 otherwise.
  /// `faces` then index the bridge's faces.
  int handover = -1;

  int rowCount() const { return static_cast<int>(C.rows()); }
  int vertexCount() const { return static_cast<int>(vertices.rows()); }
  /// True when the rows describe a bounded slice of positive area (usable as a constraint).
  bool hasRows() const { return C.rows() > 0; }
};

/// Sentinel for "no hint" in the corridor search.
constexpr int kNoTubeHint = -1;

/// The tube of one polyhedron at p with tangent direction `tangent`. Fills `out` and returns
/// out.status. When p is outside (outside) the slice is still computed, so the rows are there
/// if the plane still cuts the polyhedron in a polygon. Never allocates, never throws.
TubeStatus buildTube(const Polyhedron& polyhedron, const Eigen::Vector3d& point,
                     const Eigen::Vector3d& tangent, PolygonTube& out,
                     const TubeSettings& settings = TubeSettings());

/// The tube of a corridor at p: among the polyhedra that contain p (within
/// containment_tolerance), the one whose slice has the largest area (the paper's rule; ties go
/// to the lowest index). With a hint in [0, size), only the window around the hint is searched
/// first, and all polyhedra only if none in the window contains p: the choice can then differ
/// from the global rule, which is intended where the corridor passes near itself. A hint out of
/// range means no hint. If p is outside every polyhedron the status is outside and, with
/// fallback_to_nearest, `out` holds the tube of the polyhedron of least signed distance.
/// Never allocates, never throws.
TubeStatus buildTube(const Corridor& corridor, const Eigen::Vector3d& point,
                     const Eigen::Vector3d& tangent, PolygonTube& out,
                     const TubeSettings& settings = TubeSettings(), int hint = kNoTubeHint);

/// The tube of a corridor with face-only hand-overs (`handovers` = findFaceHandovers(corridor)).
/// First the polyhedron of the rule above. If its slice leaves p less than the margin and
/// face_handovers is on, each bridge of a pair that polyhedron belongs to and that holds p
/// (within containment_tolerance) is sliced too, and the slice kept is the one whose room at p,
/// min(distance from p to the slice's nearest edge, margin), is largest; on a tie the larger
/// area, then the polyhedron's. A slice that keeps p the full margin is as good as any, so away
/// from the shared face nothing changes; next to it the polyhedron's slice ends on the shared
/// plane (a row the margin would push the plan away from, although the union goes on there) and
/// the bridge's does not. Without hand-overs (no pair
/// touches, e.g. every corridor with overlaps), or with face_handovers off, this is exactly the
/// overload above. `margin` (m, >= 0): the one the tube's rows are moved in by. Never allocates,
/// never throws.
TubeStatus buildTube(const Corridor& corridor, const FaceHandovers& handovers,
                     const Eigen::Vector3d& point, const Eigen::Vector3d& tangent, PolygonTube& out,
                     const TubeSettings& settings, int hint, double margin);

}  // namespace cmpcc
