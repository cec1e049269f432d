#pragma once
/// @file
/// A simulated scanning range sensor (a LiDAR, or a depth camera with a narrow field of view):
/// a fixed grid of rays in the vehicle's body frame, each returning the first solid surface it
/// meets (occlusion) within range, with seeded Gaussian range noise; scans at its own rate and
/// delivers each cloud, in the world frame, a latency after the instant it shows.
///
/// Defaults: a Livox Mid-360-like LiDAR (10 Hz, 40 m, 360 x 59 deg from -7 to +52 deg, 2 cm
/// range noise, about 200 000 points per second); docs/decisions.md, "Range sensor".

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <vector>

#include "cmpcc/sim/obstacle_field.hpp"
#include "cmpcc/sim/range_sensor_settings.hpp"

namespace cmpcc::sim {

/// One scan: the points (world frame) in ray order, ring by ring; rays without a return are
/// left out.
struct RangeScan {
  double time = 0.0;          ///< the instant the scan shows (s)
  double available_at = 0.0;  ///< time + latency
  long index = 0;             ///< scans since the sensor started (the noise stream)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< sensor position (world)
  std::vector<Eigen::Vector3d> points;
};

class RangeSensor {
 public:
  /// Throws std::invalid_argument on invalid settings.
  explicit RangeSensor(const RangeSensorSettings& settings = {});

  const RangeSensorSettings& settings() const { return settings_; }
  /// The unit ray directions in the body frame (one column per ray).
  const Eigen::Matrix3Xd& rays() const { return rays_; }

  /// Scan `index` of the solids at `time` from a vehicle at `position` with `attitude` (body to
  /// world): exact first hits, noise drawn from a stream of (seed, index) alone, so a scan does
  /// not depend on which scans came before. A noisy range outside [min_range, max_range] is no
  /// return.
  RangeScan scan(const ObstacleField& field, double time, long index,
                 const Eigen::Vector3d& position, const Eigen::Quaterniond& attitude) const;

  /// Advances the sensor to `time` (s, non-decreasing from 0): takes the scans due at or before
  /// it (scan k shows the solids at k / rate) from the given pose, and queues them for delivery.
  /// Called at the simulator's step, the pose is at most a step older than the scan's instant.
  void update(const ObstacleField& field, double time, const Eigen::Vector3d& position,
              const Eigen::Quaterniond& attitude);
  /// The queued scans whose delivery time has come by `time`, oldest first, removed from the
  /// queue.
  std::vector<RangeScan> takeDelivered(double time);

 private:
  RangeSensorSettings settings_;
  Eigen::Matrix3Xd rays_;
  long next_index_ = 0;
  std::deque<RangeScan> queue_;
};

}  // namespace cmpcc::sim
