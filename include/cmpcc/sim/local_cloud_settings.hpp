#pragma once
/// @file
/// How a local-corridor flight turns the range sensor's scans into the controller's cloud and
/// sets the cutter's clearance (local_cloud.hpp), described once by their table: apart from the
/// cloud so that the scenario reader can read them without it.

#include "cmpcc/core/setting_fields.hpp"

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
  /// Intersected mode, with prediction_time > 0: every cluster is tracked scan to scan (matched
  /// where it would be), and one whose centroid has gone horizontally faster than moving_speed
  /// since it was first seen (after 0.25 s of tracking) is handed to the controller as a moving
  /// obstacle (CmpccController::setMovingObstacles: its ball, filtered velocity and time), kept
  /// for prediction_time while unseen, instead of being swept into the cloud along its path (a
  /// wall across the reference that blocks the cut where the vehicle is). Only clusters tracked
  /// as static are accumulated. Default false: the stop in front of an unmapped wall is then
  /// not held (docs/decisions.md, "Moving obstacles: one side, one row per stage").
  bool moving_obstacles = false;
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

}  // namespace cmpcc::sim
