#pragma once
/// @file
/// Odometry: noisy, delayed samples of the true state at a fixed rate.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "cmpcc/core/setting_fields.hpp"
#include "cmpcc/sim/quadrotor.hpp"
#include "cmpcc/sim/random.hpp"

namespace cmpcc::sim {

/// One measurement. `stamp` is the time the state was sampled (s), not the time it arrived.
struct OdometrySample {
  double stamp = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();            ///< m, world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();            ///< m/s, world
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  ///< body -> world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();    ///< rad/s, body
};

struct OdometrySettings {
  double rate = 400.0;              ///< Hz: a sample every 1 / rate
  double delay = 0.0;               ///< s: a sample stamped t becomes available at t + delay
  double position_noise_std = 0.0;  ///< m, per axis, white Gaussian
  double velocity_noise_std = 0.0;  ///< m/s, per axis
  double attitude_noise_std = 0.0;  ///< rad, per body axis of a small rotation
  double angular_velocity_noise_std = 0.0;  ///< rad/s, per axis
  std::uint64_t seed = 7;                   ///< not in the table (64-bit)

  /// Throws std::invalid_argument naming the field and the value (odometrySettingFields'
  /// ranges: "OdometrySettings.delay: -1 is not in [0, 10]").
  void validate() const;
};

/// The description of OdometrySettings' numeric fields: the ranges validate() checks (the
/// pending samples' buffer holds 2 delay * rate + 2, so the bounds keep it within memory).
SettingFields<OdometrySettings> odometrySettingFields();

/// Samples the true state on the schedule start + k / rate: sample k is taken at the first
/// update() time at or after its due time (so with a 1 kHz simulation the stamps sit on the
/// 1 ms grid, 400 of them per second), then held in a fixed-capacity ring buffer until its delay
/// has passed. Allocation-free after construction.
class Odometry {
 public:
  /// Until the first sample is available, latest() is the noise-free `initial` state stamped
  /// `start_time` (a prior, not a measurement: sampleCount() stays 0).
  Odometry(const OdometrySettings& settings, double start_time, const QuadrotorState& initial);

  /// Call after each simulation step with its end time (s) and the true state there. Returns
  /// true when a new sample became available.
  bool update(double time, const QuadrotorState& truth);

  /// The newest available sample.
  const OdometrySample& latest() const { return latest_; }
  /// Number of samples made available so far.
  std::uint64_t sampleCount() const { return published_; }
  const OdometrySettings& settings() const { return settings_; }

 private:
  OdometrySample measure(double time, const QuadrotorState& truth);

  OdometrySettings settings_;
  GaussianSampler sampler_;
  std::vector<OdometrySample> pending_;  // ring buffer, capacity fixed at construction
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  double start_time_;
  std::uint64_t next_index_ = 0;
  std::uint64_t published_ = 0;
  OdometrySample latest_;
};

}  // namespace cmpcc::sim
