#pragma once
/// @file
/// The local corridor: a chain of free convex polyhedra cut every control step around the
/// horizon from the latest point cloud, seeded by the previous plan's stage positions.
///
/// One update (update()):
///  1. The local map: a box of map_half_size around the seed's bounding-box centre, cut in cells
///     of voxel_size. The cloud's (and the map's) points inside it are sorted by cell (a
///     counting sort into storage set up once); points outside are ignored, and the polyhedra
///     stay at least robot_radius inside the box, so no ignored point can reach them.
///  2. The spine: the seed, stage by stage, while each segment keeps robot_radius + min_overlap
///     (the clearance) from every point and inside the map (exact: distances to every point
///     near the segment). Where a segment is blocked, an A* search on the map's cells (a cell is
///     passable when its centre keeps the clearance plus half a cell diagonal from every point,
///     so the straight line between neighbouring centres keeps the clearance) joins the last
///     free stage before the obstacle to the first free stage after it (each through the
///     nearest passable cell within two cells in sight of it, backing off to earlier stages when
///     none is); the detour's cells are shortened by line of sight (exact segment checks). When no
///     detour exists in the map, the spine ends at the last free stage and the update reports
///     blocked.
///  3. The polyhedra: the spine in pieces of stages_per_polyhedron segments. Each piece's
///     polyhedron is its bounding box grown by max_half_size (inside the map shrunk by the
///     radius), cut by one plane per point, nearest point first: the plane normal to the line
///     from the point's nearest spine point to the point, at robot_radius (+1 nm) before the
///     point; every point the plane already keeps robot_radius out is dropped. The piece stays
///     inside with margin min_overlap (checked; a piece that would not is halved), so
///     consecutive polyhedra share the ball of min_overlap around their common spine vertex.
///
/// Guarantees of a reported corridor (tests/local/local_corridor_cutter.cpp checks them on
/// seeded random worlds against every point): no point of the cloud (or map) is closer than
/// robot_radius to any polyhedron (each point has a face it is robot_radius beyond); each piece
/// of spine is inside its polyhedron with min_overlap to spare at its vertices; a free seed
/// (every segment with the clearance, inside the map) is the spine itself, so the previous
/// plan's stages stay inside the new polyhedra.
///
/// Real-time use: the constructor sets up all storage from the settings; update() and the
/// accessors (but corridor()) do not allocate (tests/local/local_corridor_allocation.cpp), never
/// throw and are deterministic. Polyhedra have max_faces faces each (unused ones repeat face 0,
/// which buildTube ignores as duplicates), so they are refilled in place.
///
/// Units: metres; all points and the seed in one (world) frame.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/geometry/polyhedron.hpp"
#include "cmpcc/local/local_corridor_settings.hpp"
#include "cmpcc/local/point_span.hpp"

namespace cmpcc::local {

enum class LocalCorridorStatus {
  ok,               ///< the seed is free: the corridor follows it to its last stage.
  detoured,         ///< the seed was blocked; the spine detours and rejoins it (all stages after).
  blocked,          ///< no corridor past blockedStage() in the map: the corridor ends there.
  too_many_points,  ///< cloud + map points exceed max_points: nothing cut.
  invalid_seed,     ///< no stage, more than max_stages + 1, or a non-finite coordinate.
};

/// Why the corridor ends early (status blocked), else none.
enum class BlockCause {
  none,
  obstacle,      ///< points leave no passage (or none the search found) around the seed.
  map_edge,      ///< the seed leaves the local map (map_half_size too small for the horizon).
  search_limit,  ///< the path search expanded max_search_nodes cells without reaching a stage.
  capacity,      ///< the spine or a polyhedron needs more than the storage set up.
};

/// Short English descriptions (static storage, never null).
const char* toString(LocalCorridorStatus status);
const char* toString(BlockCause cause);

class LocalCorridorCutter {
 public:
  /// Validates the settings (std::invalid_argument naming the field) and sets up all storage.
  explicit LocalCorridorCutter(const LocalCorridorSettings& settings = LocalCorridorSettings());

  /// Cuts the corridor for one step. `seed`: stage positions 0..N (N <= max_stages), the
  /// previous plan's (or the reference's over the horizon when there is no plan yet); stage 0
  /// is where the vehicle is. `cloud` and `map_points`: obstacle points (a non-finite point is
  /// ignored). The views are read during the call only. Returns status().
  LocalCorridorStatus update(PointSpan cloud, PointSpan seed, PointSpan map_points = PointSpan());

  /// Whether the following updates keep fallback_robot_radius (true) or robot_radius (false,
  /// the default) from the points; false when the settings have no fallback radius. Does not
  /// allocate (both radii's look-up tables are set up by the constructor).
  void useFallbackRadius(bool fallback);
  bool hasFallbackRadius() const { return settings_.fallback_robot_radius > 0.0; }
  /// The radius the latest update kept (robot_radius or fallback_robot_radius).
  double activeRadius() const { return radius_; }

  const LocalCorridorSettings& settings() const { return settings_; }
  LocalCorridorStatus status() const { return status_; }
  BlockCause blockCause() const { return cause_; }
  /// Status blocked: the last stage the corridor reaches (its spine ends there); stage 0 blocked
  /// gives no polyhedra. -1 otherwise.
  int blockedStage() const { return blocked_stage_; }
  /// Status blocked: arc length (m) along the seed from stage 0 to its first point closer than
  /// robot_radius + min_overlap to a point, or leaving the map (where to stop short of). The
  /// seed's length otherwise.
  double blockedArc() const { return blocked_arc_; }

  int polyhedronCount() const { return polyhedron_count_; }
  /// Polyhedron i (< polyhedronCount()), max_faces faces of which faceCount(i) distinct.
  const Polyhedron& polyhedron(int i) const { return polyhedra_[static_cast<std::size_t>(i)]; }
  int faceCount(int i) const { return face_count_[static_cast<std::size_t>(i)]; }
  /// Spine vertices polyhedron i was cut around: pieceFirst(i) .. pieceLast(i), both inside
  /// it; pieceLast(i) == pieceFirst(i + 1) (the shared vertex).
  int pieceFirst(int i) const { return piece_first_[static_cast<std::size_t>(i)]; }
  int pieceLast(int i) const { return piece_last_[static_cast<std::size_t>(i)]; }

  int spineSize() const { return spine_size_; }
  const Eigen::Vector3d& spineVertex(int v) const { return spine_[static_cast<std::size_t>(v)]; }
  /// The seed stage a spine vertex is (-1 for a detour vertex).
  int spineStage(int v) const { return spine_stage_[static_cast<std::size_t>(v)]; }
  /// The polyhedron holding seed stage k on the spine (the piece starting at it; the last one
  /// for the spine's end), -1 for a stage the spine skips or does not reach: the stages a
  /// detour goes around, including free ones just before the obstacle when the detour has to
  /// leave the seed earlier (the last free stage connects to no passable cell), and the stages
  /// past a blocked one.
  int stagePolyhedron(int stage) const {
    return stage_polyhedron_[static_cast<std::size_t>(stage)];
  }
  /// The polyhedron in which the point is deepest (least signed distance; ties to the lower
  /// index), -1 when there is none: for points off the seed, such as a detoured stage's
  /// reference point. Does not allocate.
  int deepestPolyhedron(const Eigen::Vector3d& point) const;
  /// Detours in the latest update.
  int detourCount() const { return detour_count_; }

  /// The local map box of the latest update (m).
  const Eigen::Vector3d& mapLower() const { return map_lower_; }
  Eigen::Vector3d mapUpper() const { return map_upper_; }
  /// Points of the latest update inside the map.
  std::size_t mapPointCount() const { return point_count_; }

  /// A copy of the polyhedra with their distinct faces only, as a Corridor. Allocates: for
  /// tests, logs and offline use, not the control step.
  Corridor corridor() const;

 private:
  struct Candidate {
    Eigen::Vector3d point;
    double distance_squared;
  };
  enum class CutResult { ok, split, blocked };

  void clearResult();
  void indexPoints(PointSpan cloud, PointSpan map_points);
  int cellOf(const Eigen::Vector3d& point) const;
  /// The cell holding the point (-1 outside the map or non-finite); `inverse` = 1 / voxel_size.
  int cellOfScaled(const Eigen::Vector3d& point, double inverse) const {
    int index[3];
    for (int axis = 0; axis < 3; ++axis) {
      // Written so that a NaN fails the range test (and never reaches the conversion).
      const double scaled = (point(axis) - map_lower_(axis)) * inverse;
      if (!(scaled >= 0.0 && scaled < dims_(axis))) return -1;
      index[axis] = static_cast<int>(scaled);
    }
    return (index[2] * dims_(1) + index[1]) * dims_(0) + index[0];
  }
  Eigen::Vector3d cellCenter(int cell) const;
  /// Calls visit(point) for the points of the cells overlapping [lower, upper].
  template <class Visit>
  void forEachPoint(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper,
                    Visit&& visit) const;
  bool insideMap(const Eigen::Vector3d& point, double margin) const;
  /// The least segment parameter in [0, 1] at which a + t (b - a) comes closer than `clearance`
  /// to a point or leaves the map shrunk by `clearance`; 2 when it never does. `map_first`
  /// tells which of the two came first.
  double firstBlocked(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double clearance,
                      bool* map_first) const;
  bool segmentClear(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  bool cellPassable(int cell);
  /// The passable cell within two cells of `point` whose centre is nearest to it and in sight
  /// of it (the segment keeps the clearance), or -1: where a detour leaves or rejoins the seed.
  int connectingCell(const Eigen::Vector3d& point);
  /// A* from cell `start` to cell `goal`; the path (start .. goal) in path_.
  bool search(int start, int goal, bool* limit_hit);
  bool appendSpine(const Eigen::Vector3d& point, int stage);
  CutResult cutPiece(int first, int last, double half_size);
  void cutPieces();

  LocalCorridorSettings settings_;
  double radius_;     ///< the active radius: robot_radius, or fallback_robot_radius
  double clearance_;  ///< radius_ + min_overlap
  double half_diagonal_;
  Eigen::Array3i dims_;
  std::size_t cells_;
  Eigen::Vector3d map_lower_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d map_upper_ = Eigen::Vector3d::Zero();
  // The map box cut off at z_min and z_max: what the spine, the search and the cuts stay inside.
  Eigen::Vector3d free_lower_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d free_upper_ = Eigen::Vector3d::Zero();

  /// Points inside the map sorted by cell; cell c's are [cell_start_[c], cell_start_[c + 1]).
  std::vector<Eigen::Vector3d> points_;
  std::size_t point_count_ = 0;
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_cursor_;  ///< the scatter's write position per cell
  std::vector<std::uint32_t> point_cell_;   ///< per input point: its cell, or cells_ (outside)
  std::vector<Candidate> candidates_;
  /// The segments of the piece being cut: direction and inverse squared length.
  std::vector<Eigen::Vector3d> piece_direction_;
  std::vector<double> piece_inverse_;

  /// Search state, valid where the stamp is the current search's.
  std::uint32_t search_id_ = 0;
  std::uint32_t update_id_ = 0;
  std::vector<std::uint32_t> open_stamp_, closed_stamp_, passable_stamp_;
  std::vector<std::uint8_t> passable_;
  std::vector<float> cost_;
  std::vector<std::int32_t> parent_;
  struct HeapEntry {
    float priority;
    std::int32_t cell;
  };
  std::vector<HeapEntry> heap_;
  /// Index offsets of the cells within a passability check's reach: wholly (a point there
  /// blocks) or partly (its points are measured).
  struct ReachOffsets {
    std::vector<int> sure, maybe;
  };
  ReachOffsets full_offsets_, fallback_offsets_;
  const std::vector<int>* sure_offsets_ = nullptr;
  const std::vector<int>* maybe_offsets_ = nullptr;
  std::vector<std::int32_t> path_;
  int path_length_ = 0;
  std::vector<Eigen::Vector3d> detour_;

  std::vector<double> seed_arc_;
  std::vector<Eigen::Vector3d> spine_;
  std::vector<int> spine_stage_;
  int spine_size_ = 0;
  std::vector<Polyhedron> polyhedra_;
  std::vector<int> face_count_, piece_first_, piece_last_;
  int polyhedron_count_ = 0;
  std::vector<int> stage_polyhedron_;
  int stage_count_ = 0;
  int detour_count_ = 0;

  LocalCorridorStatus status_ = LocalCorridorStatus::invalid_seed;
  BlockCause cause_ = BlockCause::none;
  int blocked_stage_ = -1;
  double blocked_arc_ = 0.0;
};

}  // namespace cmpcc::local
