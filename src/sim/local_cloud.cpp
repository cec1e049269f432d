#include "cmpcc/sim/local_cloud.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "cmpcc/sim/obstacle_field.hpp"

namespace cmpcc::sim {
namespace {

// Columns of 1 m: a forest pillar or a room's box touches a few, so a point is tested against
// a handful of solids instead of all of them.
constexpr double kCell = 1.0;

// A cluster larger than this (m, its bounding box's longest side) is not tracked: the visible
// part of a wall or a long obstacle moves with the viewpoint, not with the obstacle.
constexpr double kMaxTrackedSize = 2.0;

// Farthest a cluster's centroid may move between scans and still be matched (m/s), plus the
// cluster distance: twice the fastest obstacle of the studies.
constexpr double kMatchSpeed = 4.0;
// Spacing of a swept cluster's copies along its path (m): half a cutter cell.
constexpr double kSweepStep = 0.1;
// A track's velocity moves this fraction of the way to each new scan's estimate (about three
// scans' average).
constexpr double kTrackVelocityGain = 0.35;
// How fast (m/s) a track's position is let drift from its prediction and still be matched.
constexpr double kTrackDrift = 1.0;
// A cluster tracked this long (s, three scans at 10 Hz) is static or moving by the distance its
// centroid went; before, neither (it is in the latest scan's cloud only).
constexpr double kMinTrackAge = 0.25;

// The xy footprint of a solid.
void footprint(const planning::OrientedBox& box, Eigen::Vector2d& low, Eigen::Vector2d& high) {
  const Eigen::Vector3d reach = box.rotation.cwiseAbs() * box.half_extent;
  low = box.center.head<2>() - reach.head<2>();
  high = box.center.head<2>() + reach.head<2>();
}

void footprint(const planning::Cylinder& cylinder, Eigen::Vector2d& low, Eigen::Vector2d& high) {
  low = cylinder.center.array() - cylinder.radius;
  high = cylinder.center.array() + cylinder.radius;
}

}  // namespace

double scanAgeReach(const RangeSensorSettings& sensor, double speed) {
  return speed * (1.0 / sensor.rate + sensor.latency);
}

ControllerSettings localFlightControllerSettings(const ControllerSettings& controller,
                                                 const LocalCloudSettings& cloud,
                                                 const RangeSensorSettings& sensor,
                                                 double vehicle_radius,
                                                 const planning::World* world) {
  ControllerSettings matched = controller;
  if (controller.corridorSource() == CorridorSource::global) return matched;
  if (cloud.match_robot_radius) {
    matched.local_corridor.robot_radius =
        vehicle_radius + scanAgeReach(sensor, cloud.obstacle_speed);
    // Within the allowance for the points' motion the vehicle still steers, keeping its size.
    if (cloud.steer_within_allowance) {
      matched.local_corridor.fallback_robot_radius =
          std::min(vehicle_radius, matched.local_corridor.robot_radius);
    }
  }
  if (world) {
    matched.local_corridor.z_min = world->bounds_min.z();
    matched.local_corridor.z_max = world->bounds_max.z();
  }
  return matched;
}

LocalCloud::LocalCloud(const LocalCloudSettings& settings, const planning::World* known_map,
                       bool subtract_known_map)
    : band_(settings.known_map_band),
      subtract_(known_map != nullptr && subtract_known_map && settings.known_map_band > 0.0),
      settings_(settings) {
  settings.validate();
  if (!subtract_) return;
  has_floor_ = true;
  floor_z_ = known_map->bounds_min.z();
  boxes_ = known_map->boxes;
  cylinders_ = known_map->cylinders;
  const std::size_t solids = boxes_.size() + cylinders_.size();
  std::vector<Eigen::Vector2d> low(solids);
  std::vector<Eigen::Vector2d> high(solids);
  for (std::size_t i = 0; i < boxes_.size(); ++i) footprint(boxes_[i], low[i], high[i]);
  for (std::size_t i = 0; i < cylinders_.size(); ++i) {
    footprint(cylinders_[i], low[boxes_.size() + i], high[boxes_.size() + i]);
  }
  if (solids == 0) return;
  Eigen::Vector2d all_low = low[0];
  Eigen::Vector2d all_high = high[0];
  for (std::size_t i = 0; i < solids; ++i) {
    low[i].array() -= band_;
    high[i].array() += band_;
    all_low = all_low.cwiseMin(low[i]);
    all_high = all_high.cwiseMax(high[i]);
  }
  grid_origin_ = all_low;
  grid_x_ = static_cast<long>(std::floor((all_high.x() - all_low.x()) / kCell)) + 1;
  grid_y_ = static_cast<long>(std::floor((all_high.y() - all_low.y()) / kCell)) + 1;
  const auto cellRange = [&](std::size_t i, long& x0, long& x1, long& y0, long& y1) {
    x0 = static_cast<long>(std::floor((low[i].x() - grid_origin_.x()) / kCell));
    x1 = std::min(grid_x_ - 1,
                  static_cast<long>(std::floor((high[i].x() - grid_origin_.x()) / kCell)));
    y0 = static_cast<long>(std::floor((low[i].y() - grid_origin_.y()) / kCell));
    y1 = std::min(grid_y_ - 1,
                  static_cast<long>(std::floor((high[i].y() - grid_origin_.y()) / kCell)));
  };
  // Counting sort of (cell, solid) pairs: one pass to count, one to place.
  cell_start_.assign(static_cast<std::size_t>(grid_x_ * grid_y_) + 1, 0);
  long x0, x1, y0, y1;
  for (std::size_t i = 0; i < solids; ++i) {
    cellRange(i, x0, x1, y0, y1);
    for (long x = x0; x <= x1; ++x) {
      for (long y = y0; y <= y1; ++y) ++cell_start_[cellIndex(x, y) + 1];
    }
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  cell_solids_.resize(cell_start_.back());
  std::vector<std::size_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < solids; ++i) {
    cellRange(i, x0, x1, y0, y1);
    for (long x = x0; x <= x1; ++x) {
      for (long y = y0; y <= y1; ++y) cell_solids_[fill[cellIndex(x, y)]++] = i;
    }
  }
}

std::size_t LocalCloud::cellIndex(long ix, long iy) const {
  return static_cast<std::size_t>(ix * grid_y_ + iy);
}

bool LocalCloud::onKnownMap(const Eigen::Vector3d& point) const {
  if (!subtract_) return false;
  if (has_floor_ && point.z() - floor_z_ <= band_) return true;
  if (grid_x_ == 0) return false;
  const long ix = static_cast<long>(std::floor((point.x() - grid_origin_.x()) / kCell));
  const long iy = static_cast<long>(std::floor((point.y() - grid_origin_.y()) / kCell));
  if (ix < 0 || iy < 0 || ix >= grid_x_ || iy >= grid_y_) return false;
  const std::size_t cell = cellIndex(ix, iy);
  for (std::size_t s = cell_start_[cell]; s < cell_start_[cell + 1]; ++s) {
    const std::size_t solid = cell_solids_[s];
    const double distance = solid < boxes_.size()
                                ? signedDistance(boxes_[solid], point)
                                : signedDistance(cylinders_[solid - boxes_.size()], point);
    if (distance <= band_) return true;
  }
  return false;
}

void LocalCloud::take(const RangeScan& scan) {
  points_.clear();
  dropped_ = 0;
  swept_ = 0;
  for (const Eigen::Vector3d& point : scan.points) {
    if (onKnownMap(point)) {
      ++dropped_;
    } else {
      points_.push_back(point);
    }
  }
  moving_obstacles_.clear();
  if (!subtract_) return;
  if (settings_.prediction_time > 0.0) sweepMovingClusters(scan.time);
  if (settings_.accumulated_scans <= 1) return;
  // The scan's own returns of the clusters that do not move join the history (a moving one's
  // would leave a trail behind it); the cloud is the history plus this scan's moving clusters
  // and their sweep.
  const std::size_t own = points_.size() - swept_;
  const bool tracked = settings_.prediction_time > 0.0;
  const auto moving = [&](std::size_t i) { return tracked && movingCluster(cluster_[i]); };
  history_.emplace_back();
  scan_.clear();
  // With moving obstacles, only a cluster tracked as static joins the history: one tracked for
  // less than kMinTrackAge may move, and would otherwise stay where it was seen for
  // accumulated_scans scans, in front of the vehicle.
  const auto confirmed_static = [&](std::size_t i) {
    return !settings_.moving_obstacles ||
           cluster_state_[static_cast<std::size_t>(cluster_[i])] == ClusterState::stationary;
  };
  for (std::size_t i = 0; i < own; ++i) {
    (!moving(i) && confirmed_static(i) ? history_.back() : scan_).push_back(points_[i]);
  }
  scan_.insert(scan_.end(), points_.begin() + static_cast<std::ptrdiff_t>(own), points_.end());
  while (history_.size() > static_cast<std::size_t>(settings_.accumulated_scans)) {
    history_.pop_front();
  }
  points_.clear();
  for (const std::vector<Eigen::Vector3d>& old : history_) {
    points_.insert(points_.end(), old.begin(), old.end());
  }
  points_.insert(points_.end(), scan_.begin(), scan_.end());
}

double LocalCloud::trackGate(const local::MovingObstacle& track, double time) const {
  return settings_.cluster_distance + track.radius + kTrackDrift * (time - track.stamp);
}

bool LocalCloud::movingCluster(int cluster) const {
  const auto c = static_cast<std::size_t>(cluster);
  if (settings_.moving_obstacles) return cluster_state_[c] == ClusterState::moving;
  const Eigen::Vector3d& velocity = velocities_[c];
  return velocity.norm() > settings_.moving_speed && !velocity.isZero();
}

void LocalCloud::trackClusters(double time, const std::vector<Eigen::Vector3d>& lower,
                               const std::vector<Eigen::Vector3d>& upper) {
  const std::size_t clusters = centroids_.size();
  std::vector<double> reach(clusters, 0.0);
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const auto c = static_cast<std::size_t>(cluster_[i]);
    reach[c] = std::max(reach[c], (points_[i] - centroids_[c]).norm());
  }
  cluster_state_.assign(clusters, ClusterState::unconfirmed);
  std::vector<char> seen(tracks_.size(), 0);
  const std::size_t old_tracks = tracks_.size();
  for (std::size_t c = 0; c < clusters; ++c) {
    // A wall or a long obstacle: its visible part moves with the viewpoint, not with it.
    if ((upper[c] - lower[c]).maxCoeff() > kMaxTrackedSize) {
      cluster_state_[c] = ClusterState::stationary;
      continue;
    }
    int best = -1;
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < old_tracks; ++t) {
      const local::MovingObstacle& last = tracks_[t].obstacle;
      const double distance = (centroids_[c] - last.centerAt(time)).norm();
      if (seen[t] == 0 && distance < trackGate(last, time) && distance < nearest) {
        nearest = distance;
        best = static_cast<int>(t);
      }
    }
    if (best < 0) {
      Track track;
      track.obstacle.center = centroids_[c];
      track.obstacle.radius = reach[c];
      track.obstacle.stamp = time;
      track.first_center = centroids_[c];
      track.first_stamp = time;
      tracks_.push_back(track);
      seen.push_back(1);
      continue;
    }
    seen[static_cast<std::size_t>(best)] = 1;
    Track& track = tracks_[static_cast<std::size_t>(best)];
    local::MovingObstacle& obstacle = track.obstacle;
    const double dt = time - obstacle.stamp;
    if (dt > 0.0) {
      // The visible side's centroid jumps with the viewpoint and the noise (decimetres between
      // scans): the velocity is filtered, and the ball only grows.
      const Eigen::Vector3d measured = (centroids_[c] - obstacle.center) / dt;
      obstacle.velocity =
          track.updates == 0
              ? measured
              : obstacle.velocity + kTrackVelocityGain * (measured - obstacle.velocity);
      ++track.updates;
    }
    obstacle.center = centroids_[c];
    obstacle.radius = std::max(obstacle.radius, reach[c]);
    obstacle.stamp = time;
    // Moving or not by how far it went since it was first seen, horizontally: a static solid's
    // visible side shifts with the viewpoint by a fraction of its size (up and down by metres
    // per second near a pillar, with the sensor's lowest ray), a ball by its path.
    const double age = time - track.first_stamp;
    if (age >= kMinTrackAge) {
      const double speed = (centroids_[c] - track.first_center).head<2>().norm() / age;
      if (speed > settings_.moving_speed) track.moving = true;
      cluster_state_[c] = track.moving ? ClusterState::moving : ClusterState::stationary;
    }
    if (track.moving) {
      velocities_[c] = obstacle.velocity;
      ++moving_;
    }
  }
  // A moving track this scan does not see (below the sensor's lowest ray, behind another
  // obstacle) is kept, moving on at its velocity, for prediction_time after it was last seen;
  // any other unseen track is dropped.
  std::size_t kept = 0;
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    const Track& track = tracks_[t];
    const bool keep =
        seen[t] != 0 || (track.moving && time - track.obstacle.stamp <= settings_.prediction_time);
    if (keep) tracks_[kept++] = track;
  }
  tracks_.resize(kept);
  for (const Track& track : tracks_) {
    if (track.moving) moving_obstacles_.push_back(track.obstacle);
  }
}

void LocalCloud::sweepMovingClusters(double time) {
  // Clusters: flood fill over cells of cluster_distance (26 neighbours), which joins points up
  // to 2 sqrt(3) cells apart and never splits points closer than a cell.
  const double cell = settings_.cluster_distance;
  const auto key = [](long x, long y, long z) {
    return (static_cast<std::uint64_t>(x & 0x1FFFFF) << 42) |
           (static_cast<std::uint64_t>(y & 0x1FFFFF) << 21) |
           static_cast<std::uint64_t>(z & 0x1FFFFF);
  };
  const std::size_t count = points_.size();
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells;
  std::vector<Eigen::Vector3i> index(count);
  for (std::size_t i = 0; i < count; ++i) {
    index[i] = (points_[i] / cell).array().floor().cast<int>();
    cells[key(index[i].x(), index[i].y(), index[i].z())].push_back(i);
  }
  cluster_.assign(count, -1);
  centroids_.clear();
  std::vector<std::size_t> stack;
  for (std::size_t seed = 0; seed < count; ++seed) {
    if (cluster_[seed] >= 0) continue;
    const int id = static_cast<int>(centroids_.size());
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int size = 0;
    stack.assign(1, seed);
    cluster_[seed] = id;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      sum += points_[i];
      ++size;
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dz = -1; dz <= 1; ++dz) {
            const auto found =
                cells.find(key(index[i].x() + dx, index[i].y() + dy, index[i].z() + dz));
            if (found == cells.end()) continue;
            for (const std::size_t j : found->second) {
              if (cluster_[j] >= 0) continue;
              cluster_[j] = id;
              stack.push_back(j);
            }
          }
        }
      }
    }
    centroids_.push_back(sum / size);
  }
  velocities_.assign(centroids_.size(), Eigen::Vector3d::Zero());
  moving_ = 0;
  std::vector<Eigen::Vector3d> lower(centroids_.size(), Eigen::Vector3d::Constant(1e300));
  std::vector<Eigen::Vector3d> upper(centroids_.size(), Eigen::Vector3d::Constant(-1e300));
  for (std::size_t i = 0; i < count; ++i) {
    const auto c = static_cast<std::size_t>(cluster_[i]);
    lower[c] = lower[c].cwiseMin(points_[i]);
    upper[c] = upper[c].cwiseMax(points_[i]);
  }
  if (settings_.moving_obstacles) {
    trackClusters(time, lower, upper);
    return;
  }
  const double dt = time - previous_time_;
  if (has_previous_ && dt > 0.0) {
    const double gate = kMatchSpeed * dt + cell;
    for (std::size_t c = 0; c < centroids_.size(); ++c) {
      double best = gate;
      int match = -1;
      for (std::size_t p = 0; p < previous_centroids_.size(); ++p) {
        const double distance = (centroids_[c] - previous_centroids_[p]).norm();
        if (distance < best) {
          best = distance;
          match = static_cast<int>(p);
        }
      }
      if (match >= 0) {
        velocities_[c] =
            (centroids_[c] - previous_centroids_[static_cast<std::size_t>(match)]) / dt;
      }
    }
  }
  previous_centroids_ = centroids_;
  previous_time_ = time;
  has_previous_ = true;
  swept_ = 0;
  std::vector<int> copies(centroids_.size(), 0);
  for (std::size_t c = 0; c < centroids_.size(); ++c) {
    if ((upper[c] - lower[c]).maxCoeff() > kMaxTrackedSize) velocities_[c].setZero();
    if (!movingCluster(static_cast<int>(c))) continue;
    ++moving_;
    copies[c] = static_cast<int>(
        std::ceil(velocities_[c].norm() * settings_.prediction_time / kSweepStep - 1e-9));
  }
  if (moving_ == 0) return;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t c = static_cast<std::size_t>(cluster_[i]);
    const int n = copies[c];
    for (int k = 1; k <= n; ++k) {
      points_.push_back(points_[i] + velocities_[c] * (settings_.prediction_time * k / n));
    }
    swept_ += static_cast<std::size_t>(n);
  }
}

}  // namespace cmpcc::sim
