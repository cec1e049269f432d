#pragma once
/// @file
/// The settings of the simulated range sensor (range_sensor.hpp), described once by their table:
/// apart from the sensor so that the scenario reader can read them without the sensor.

#include <Eigen/Core>
#include <cstdint>

#include "cmpcc/core/setting_fields.hpp"

namespace cmpcc::sim {

struct RangeSensorSettings {
  double rate = 10.0;       ///< scans per second (Hz)
  double latency = 0.05;    ///< s from a scan's instant to its delivery
  double max_range = 40.0;  ///< m; farther surfaces give no return
  double min_range = 0.1;   ///< m; nearer surfaces (the vehicle's own frame) give no return
  /// Field of view, degrees: horizontal centred on the body x axis, vertical from the body xy
  /// plane (positive up).
  double horizontal_fov = 360.0;
  double vertical_min = -7.0;
  double vertical_max = 52.0;
  double horizontal_resolution = 0.5;  ///< deg between rays of a ring
  double vertical_resolution = 2.0;    ///< deg between rings
  double range_noise_std = 0.02;       ///< m, 1 sigma, along the ray
  /// Sensor origin in the body frame (m); the rays turn with the vehicle's attitude.
  Eigen::Vector3d mount_offset = Eigen::Vector3d::Zero();
  std::uint64_t seed = 1;

  /// Throws std::invalid_argument naming the field (rangeSensorSettingFields' ranges, then
  /// min_range < max_range, vertical_min < vertical_max, at most kMaxRangeSensorRays rays).
  void validate() const;
};

/// Rays per scan the settings may ask for (16 M: a 100 k-point scan with room to spare).
inline constexpr long kMaxRangeSensorRays = 16L * 1024L * 1024L;

/// The numeric fields of RangeSensorSettings with their ranges (seed is not among them: it is
/// a 64-bit integer).
SettingFields<RangeSensorSettings> rangeSensorSettingFields();

/// Rays of a ring and rings of a scan for `settings` (a full 360 deg ring does not repeat its
/// first ray).
int rangeSensorColumns(const RangeSensorSettings& settings);
int rangeSensorRings(const RangeSensorSettings& settings);

}  // namespace cmpcc::sim
