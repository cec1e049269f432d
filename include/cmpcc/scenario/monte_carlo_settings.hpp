#pragma once
/// @file
/// The ranges a Monte Carlo study (`cmpcc montecarlo`) draws each run's disturbances from: a
/// scenario file's optional `montecarlo:` section (docs/formats.md), else these defaults, chosen
/// for a 4 m/s indoor drone of about 1 kg (docs/formats.md says why each range).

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
  /// Keep the scenario's own disturbances (fans, hits, wind, gusts, mismatch) under the drawn
  /// ones (true), or fly the drawn ones alone (false).
  bool keep_scenario_disturbances = true;

  /// Throws std::invalid_argument naming the field and the value: non-finite numbers,
  /// min > max, negative magnitudes, factors <= 0 (drag < 0), hit_time outside [0, 1] or off,
  /// hit_duration or gust_correlation_time <= 0.
  void validate() const;
};

}  // namespace cmpcc::scenario
