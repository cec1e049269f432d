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

#include "cmpcc/local/moving_obstacle.hpp"
#include "cmpcc/mpc/controller_settings.hpp"
#include "cmpcc/planning/world.hpp"
#include "cmpcc/sim/local_cloud_settings.hpp"
#include "cmpcc/sim/range_sensor.hpp"

namespace cmpcc::sim {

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
  /// With LocalCloudSettings::moving_obstacles: the tracks that move, each as the ball around
  /// its latest centroid holding its returns, with its filtered velocity and the time it was
  /// last seen (kept for prediction_time while unseen). Their latest returns stay in points()
  /// (never accumulated): a static solid taken for moving is never left out. Empty otherwise.
  const std::vector<local::MovingObstacle>& movingObstacles() const { return moving_obstacles_; }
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
  /// moving_obstacles: matches the latest scan's clusters to the tracks, classifies them and
  /// hands over the moving tracks. `lower`/`upper`: each cluster's bounding box.
  void trackClusters(double time, const std::vector<Eigen::Vector3d>& lower,
                     const std::vector<Eigen::Vector3d>& upper);
  /// Whether the latest scan's cluster moves (faster than moving_speed, and tracked).
  bool movingCluster(int cluster) const;
  /// How far from a track's predicted centre a cluster is taken for it (m).
  double trackGate(const local::MovingObstacle& track, double time) const;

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
  std::vector<local::MovingObstacle> moving_obstacles_;
  // With moving_obstacles: every cluster seen is a track, matched scan to scan by where it
  // would be; a moving one is kept while unseen (for prediction_time).
  struct Track {
    local::MovingObstacle obstacle;  // latest centre, filtered velocity, radius, stamp
    Eigen::Vector3d first_center = Eigen::Vector3d::Zero();
    double first_stamp = 0.0;
    int updates = 0;
    bool moving = false;
  };
  enum class ClusterState : char { unconfirmed, stationary, moving };
  std::vector<Track> tracks_;
  std::vector<ClusterState> cluster_state_;  // per cluster of the latest scan
};

}  // namespace cmpcc::sim
