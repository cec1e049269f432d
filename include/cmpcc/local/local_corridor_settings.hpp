#pragma once
/// @file
/// Settings of the local corridor cutter (local_corridor_cutter.hpp): capacities fixed at
/// set-up, the local map, the vehicle and the polyhedra. Every field is described once in
/// localCorridorSettingFields() (name, unit, help, range); validate() checks that table and the
/// rules between fields.

#include <Eigen/Core>

#include "cmpcc/core/setting_fields.hpp"

namespace cmpcc::local {

struct LocalCorridorSettings {
  /// Most stages a seed may have beyond the first (the controller's horizon N). Default 40.
  int max_stages = 40;
  /// Most points one update may pass (cloud plus map points). Default 500000.
  int max_points = 500000;
  /// Edge of the local voxel map's cells (m): the path search's resolution. Default 0.2 m.
  double voxel_size = 0.2;
  /// Half size of the local map box (m) around the seed's bounding-box centre; points outside
  /// it are ignored and the polyhedra stay inside it. Default (6, 6, 3) m.
  Eigen::Vector3d map_half_size = Eigen::Vector3d(6.0, 6.0, 3.0);
  /// Vehicle radius (m): every point is kept this far from every polyhedron. Default 0.3 m.
  double robot_radius = 0.3;
  /// A second, smaller radius (m) for when the vehicle itself (seed stage 0) is within
  /// robot_radius + min_overlap of a point: the cut is tried again keeping this radius
  /// (LocalCorridorCutter::useFallbackRadius), so that a vehicle whose clearance beyond its own
  /// size (the allowance for the points' motion) is used up steers away rather than stopping
  /// blind. 0 (default): none, at most robot_radius.
  double fallback_robot_radius = 0.0;
  /// Radius of the ball consecutive polyhedra share (m), and the spine's clearance beyond the
  /// radius. Default 0.1 m.
  double min_overlap = 0.1;
  /// The polyhedron of a piece of spine stays inside the piece's bounding box grown by this (m).
  /// Default 2 m.
  double max_half_size = 2.0;
  /// Seed segments (stage to stage) per polyhedron. Default 4.
  int stages_per_polyhedron = 4;
  /// Face capacity of every polyhedron (unused faces repeat face 0); at most the tube's
  /// PolygonTube::kMaxFaces. Default 40.
  int max_faces = 40;
  /// Cells the path search may expand before it reports the reference blocked. Default 20000.
  int max_search_nodes = 20000;
  /// Heights (m, world z) of a known floor and ceiling: the local map is cut off below z_min and
  /// above z_max, so the polyhedra and the search stay robot_radius inside them like inside
  /// the map's sides. Default -10000 and 10000 (none).
  double z_min = -1e4;
  double z_max = 1e4;

  /// Throws std::invalid_argument naming the field and value ("LocalCorridorSettings.voxel_size:
  /// 0 is not in [0.05, 2]"): the ranges of localCorridorSettingFields(), then min_overlap <
  /// max_half_size, z_min < z_max, fallback_robot_radius <= robot_radius and the map's cell
  /// count (at most 16 million).
  void validate() const;
};

/// Every field's name, unit, help and valid range, in declaration order.
SettingFields<LocalCorridorSettings> localCorridorSettingFields();

}  // namespace cmpcc::local
