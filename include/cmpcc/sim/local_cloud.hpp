#pragma once
/// @file
/// The simulator's side of a local-corridor flight: how each delivered range scan becomes the
/// cloud the controller cuts its corridor from, and the clearance the cutter keeps so that an
/// obstacle moving until the next scan is still covered. docs/decisions.md, "Local corridor
/// flights: the cloud and the clearance".

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "cmpcc/core/setting_fields.hpp"
#include "cmpcc/mpc/controller_settings.hpp"
#include "cmpcc/planning/world.hpp"
#include "cmpcc/sim/range_sensor.hpp"

namespace cmpcc::sim {

struct LocalCloudSettings {
  /// Intersected mode only (corridor_source 2): returns within this distance of a surface of the
  /// known map (the mapped solids and the floor, which the global corridor already keeps the
  /// vehicle off) are left out of the cloud; 0 keeps them. Default 0.1 m (5 sigma of the default
  /// 2 cm range noise).
  double known_map_band = 0.1;
  /// The fastest unmapped obstacle the clearance must cover (m/s): the cutter's robot_radius is
  /// vehicle_radius + obstacle_speed x (1 / rate + latency) of the range sensor. Default 1 m/s.
  double obstacle_speed = 1.0;
  /// Set the cutter's robot_radius by that rule (else ControllerSettings::local_corridor's own
  /// robot_radius is kept). Default true.
  bool match_robot_radius = true;
  /// With match_robot_radius: the cutter's fallback_robot_radius is vehicle_radius, so a vehicle
  /// that comes within the allowance for the points' motion steers away keeping its own size
  /// instead of holding position blind (LocalCorridorSettings::fallback_robot_radius). Default
  /// false: in a sparse scan the smaller radius lets the search pass between a wall's points
  /// (docs/decisions.md, "Obstacle studies").
  bool steer_within_allowance = false;
  /// Intersected mode: the returns left (what the map does not know) are grouped into clusters
  /// (points within cluster_distance of each other), each cluster's centroid is matched to the
  /// nearest of the previous scan's, and a cluster moving faster than moving_speed is swept
  /// along its velocity over prediction_time (copies of its points every 0.1 m of its path), so
  /// the corridor keeps out of where it is going, not only of where it was. 0 turns it off.
  /// Default 2 s.
  double prediction_time = 2.0;
  /// Default 0.3 m (a cell of the cutter's map and a half).
  double cluster_distance = 0.3;
  /// Default 0.3 m/s: the drift of a static obstacle's visible centroid while the vehicle flies
  /// past it stays below it (measured in decisions).
  double moving_speed = 0.3;
  /// Intersected mode: the cloud holds the returns of the clusters that do not move from this
  /// many latest scans (what the map does not know), so that what the sensor saw from afar and
  /// no longer sees near (below its lowest ray, -7 deg for the Mid-360) still bounds the
  /// corridor; a moving cluster is in it from the latest scan only, with its sweep. Default 10
  /// (1 s at 10 Hz).
  int accumulated_scans = 10;

  /// Throws std::invalid_argument naming the field and value (localCloudSettingFields' ranges).
  void validate() const;
};

/// Every field's name, unit, help and valid range.
SettingFields<LocalCloudSettings> localCloudSettingFields();

/// How far an obstacle moving at `speed` can get between the instant a scan shows and the
/// instant the next scan is delivered: speed x (1 / rate + latency) (m).
double scanAgeReach(const RangeSensorSettings& sensor, double speed);

/// The controller settings a local-corridor flight flies with: `controller` with the cutter's
/// robot_radius = vehicle_radius + scanAgeReach(sensor, obstacle_speed) and its
/// fallback_robot_radius = vehicle_radius when match_robot_radius (and steer_within_allowance),
/// and its z_min / z_max the known
/// world's floor and ceiling (bounds_min.z, bounds_max.z) when `world` is given. The global mode's
/// settings unchanged.
ControllerSettings localFlightControllerSettings(const ControllerSettings& controller,
                                                 const LocalCloudSettings& cloud,
                                                 const RangeSensorSettings& sensor,
                                                 double vehicle_radius,
                                                 const planning::World* world = nullptr);

/// The cloud handed to a local-corridor controller: the latest delivered scan's returns, with
/// those on the known map's surfaces left out when asked (intersected mode). Keeps its buffer
/// between scans: the controller holds a view of points() until the next take().
class LocalCloud {
 public:
  /// `known_map`: the mapped solids (boxes, cylinders) and the floor z = bounds_min.z; null or
  /// `subtract_known_map` false (or a zero band): every return is kept. The map is indexed once
  /// here (a grid of 1 m columns over the solids' footprints).
  LocalCloud(const LocalCloudSettings& settings, const planning::World* known_map,
             bool subtract_known_map);

  /// Replaces the cloud by the returns of `scan` that are not on the known map, with the swept
  /// copies of the clusters that move (intersected mode).
  void take(const RangeScan& scan);
  /// Clusters of the latest scan and how many of them were swept as moving.
  int clusters() const { return static_cast<int>(centroids_.size()); }
  int movingClusters() const { return moving_; }
  /// The latest scan's cluster velocities (m/s; zero for a cluster without a match).
  const std::vector<Eigen::Vector3d>& clusterVelocities() const { return velocities_; }
  const std::vector<Eigen::Vector3d>& points() const { return points_; }
  /// Returns of the latest scan left out as known map.
  long dropped() const { return dropped_; }

  /// Whether `point` lies within the band of a known surface (or inside a known solid).
  bool onKnownMap(const Eigen::Vector3d& point) const;

 private:
  std::size_t cellIndex(long ix, long iy) const;

  double band_ = 0.0;
  bool subtract_ = false;
  bool has_floor_ = false;
  double floor_z_ = 0.0;
  std::vector<planning::OrientedBox> boxes_;
  std::vector<planning::Cylinder> cylinders_;
  // Column grid over the solids' footprints (grown by the band): per cell, the solids whose
  // footprint touches it, boxes as their index, cylinders as boxes_.size() + index.
  Eigen::Vector2d grid_origin_ = Eigen::Vector2d::Zero();
  long grid_x_ = 0;
  long grid_y_ = 0;
  std::vector<std::size_t> cell_start_;
  std::vector<std::size_t> cell_solids_;
  void sweepMovingClusters(double time);

  LocalCloudSettings settings_;
  std::vector<Eigen::Vector3d> points_;
  // The latest accumulated_scans scans' kept returns, oldest first (the newest is scan_).
  std::deque<std::vector<Eigen::Vector3d>> history_;
  std::vector<Eigen::Vector3d> scan_;
  long dropped_ = 0;
  // Clusters of the latest scan (cluster_ of each kept point) and of the one before.
  std::vector<int> cluster_;
  std::vector<Eigen::Vector3d> centroids_;
  std::vector<Eigen::Vector3d> velocities_;
  std::vector<Eigen::Vector3d> previous_centroids_;
  double previous_time_ = 0.0;
  bool has_previous_ = false;
  int moving_ = 0;
  std::size_t swept_ = 0;  // copies appended to points_ by the latest sweep
};

}  // namespace cmpcc::sim
