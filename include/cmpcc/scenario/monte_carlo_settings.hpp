#pragma once
/// @file
/// The ranges a Monte Carlo study (`cmpcc montecarlo`) draws each run's disturbances from: a
/// scenario file's optional `montecarlo:` section (docs/formats.md), else these defaults, chosen
/// for a 4 m/s indoor drone of about 1 kg (docs/formats.md says why each range).

#include <cstddef>

#include "cmpcc/core/setting_fields.hpp"

namespace cmpcc::scenario {

/// One drawn quantity: uniform on [min, max] (fixed when min == max), or off (not applied: no
/// hit, no wind, factor 1, ...).
struct DrawRange {
  bool enabled = true;
  double min = 0.0;
  double max = 0.0;
};

/// How a drawn direction is distributed.
enum class DirectionDistribution {
  horizontal,  ///< uniform on the circle in the world x-y plane
  sphere       ///< uniform on the unit sphere
};
const char* toString(DirectionDistribution distribution);

struct MonteCarloSettings {
  /// Impulse of one hit (N s), delivered as a constant force over hit_duration.
  DrawRange hit_impulse{true, 0.0, 3.0};
  double hit_duration = 0.1;  ///< s, > 0
  /// Start of the hit as a fraction of the flight's nominal length (the reference's duration
  /// times the laps, or `duration`), within [0, 1]; cannot be off (turn hit_impulse off).
  DrawRange hit_time{true, 0.0, 0.8};
  DirectionDistribution hit_direction = DirectionDistribution::horizontal;
  /// Constant wind speed (m/s), added to the scenario's.
  DrawRange wind_speed{true, 0.0, 4.0};
  DirectionDistribution wind_direction = DirectionDistribution::horizontal;
  /// Gust intensity (m/s, stationary standard deviation per axis).
  DrawRange gust_intensity{true, 0.0, 1.5};
  double gust_correlation_time = 0.5;  ///< s, > 0
  /// Odometry noise standard deviations per axis (m, m/s) and the odometry delay (s).
  DrawRange position_noise{true, 0.0, 0.01};
  DrawRange velocity_noise{true, 0.0, 0.02};
  DrawRange odometry_delay{true, 0.0, 0.02};
  /// True vehicle / nominal: mass, drag coefficient, thrust coefficient (sim::ModelMismatch),
  /// multiplying the scenario's own mismatch.
  DrawRange mass_factor{true, 0.9, 1.1};
  DrawRange drag_factor{true, 0.8, 1.2};
  DrawRange motor_factor{true, 0.95, 1.05};
  /// Distance (m) of the initial position from the reference's start, direction uniform on the
  /// sphere.
  DrawRange start_offset{true, 0.0, 0.1};
  /// Speed (m/s) of a ball that is not in the global map and crosses the reference horizontally
  /// at right angles (scenario::crossingBall): on it exactly when a vehicle on time is there; 0
  /// stands on the reference. Off by default (a study adds no obstacle).
  DrawRange obstacle_speed{false, 0.0, 2.0};
  /// Where and when the ball crosses, as a fraction of the reference's duration, within [0, 1];
  /// used only with obstacle_speed and cannot be off.
  DrawRange obstacle_crossing{true, 0.3, 0.8};
  /// The ball's radius (m); used only with obstacle_speed and cannot be off.
  DrawRange obstacle_radius{true, 0.2, 0.5};
  /// Keep the scenario's own disturbances (fans, hits, wind, gusts, mismatch) under the drawn
  /// ones (true), or fly the drawn ones alone (false).
  bool keep_scenario_disturbances = true;

  /// Throws std::invalid_argument naming the field and the value: a bound of an enabled range
  /// outside its monteCarloRangeFields() range ("MonteCarloSettings.wind_speed.min: -1 is not
  /// in [0, 100]"), min > max, hit_time, obstacle_crossing or obstacle_radius off, a field
  /// outside its monteCarloSettingFields() range.
  void validate() const;
};

/// The description of one drawn quantity (a DrawRange of MonteCarloSettings): its key (the
/// field's name, the scenario file's key under `montecarlo:`), unit, help and the range both
/// its min and its max must lie in (kind real), and where it is.
struct DrawRangeField {
  SettingDescription description;
  DrawRange MonteCarloSettings::*range;
};

/// The drawn quantities, in declaration order (a view of a static table).
struct DrawRangeFields {
  const DrawRangeField* first;
  std::size_t count;
  const DrawRangeField* begin() const { return first; }
  const DrawRangeField* end() const { return first + count; }
  std::size_t size() const { return count; }
};
DrawRangeFields monteCarloRangeFields();

/// The numeric fields besides the ranges (hit_duration, gust_correlation_time,
/// keep_scenario_disturbances; the directions are enums).
SettingFields<MonteCarloSettings> monteCarloSettingFields();

}  // namespace cmpcc::scenario
