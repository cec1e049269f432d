#pragma once
/// @file
/// Estimate of the external acceleration (wind, a push, model mismatch) acting on the vehicle,
/// from how far the measured velocity drifts from the plan between two controller steps.
///
/// The plan of a step starts at the measured position and velocity, so any velocity the vehicle
/// gains beyond the plan by the next step was caused by something the plan did not contain: its
/// mean over the interval is the residual acceleration. The estimate integrates that residual
/// (a discrete integral action); the flight stack subtracts the estimate from the acceleration
/// feed-forward (PlanSample::feedforward_acceleration), so the planned motion is flown while the
/// commanded thrust absorbs the disturbance. The MPC keeps planning the vehicle's motion, which
/// its jerk and acceleration bounds limit; the compensation is not rate-limited by them.
///
/// At odometry rate (DisturbanceObserverSettings::odometry_rate, CmpccController::observe) the
/// same residual is taken per odometry sample, over the interval since the previous one, and
/// enters at a gain per sample that keeps the per-step gain's time constant (updateSample).

#include <Eigen/Core>

#include "cmpcc/core/setting_fields.hpp"

namespace cmpcc {

struct DisturbanceObserverSettings {
  /// Off: the estimate stays zero and the feed-forward is the planned acceleration (the paper).
  bool enabled = true;
  /// Fraction of the residual acceleration added per update, in (0, 1]. The position loop of the
  /// flight controller removes about 20 % of the drift within one 50 ms step, so 0.5 converges
  /// to 10 % of a step change in about 5 steps without overshoot (see docs/decisions.md).
  double gain = 0.5;
  /// Bound on the norm of the estimate (m/s^2): a wrong estimate can push at most this hard.
  double max_acceleration = 10.0;
  /// An update needs a plan no older than this (s); older predictions are skipped. Per sample:
  /// two samples further apart than this are not compared (the later one starts anew).
  double max_interval = 0.25;
  /// Update at every odometry sample (CmpccController::observe), not once per step: each
  /// sample's residual against the plan flown since the previous one, at the gain per sample
  /// updateSample() derives from `gain`, so the time constant is the per-step one's while the
  /// estimate reacts within one sample instead of one step (docs/decisions.md, "Disturbance
  /// observer at odometry rate").
  bool odometry_rate = false;

  /// Throws std::invalid_argument naming the field and the value (the ranges of
  /// disturbanceObserverSettingFields()).
  void validate() const;
};

/// Every field's name, unit, help and valid range, in declaration order (the ranges validate()
/// checks; settings_description.hpp lists them as "disturbance_observer.<name>").
SettingFields<DisturbanceObserverSettings> disturbanceObserverSettingFields();

class DisturbanceObserver {
 public:
  explicit DisturbanceObserver(const DisturbanceObserverSettings& settings = {});

  /// One update from the measured velocity and the velocity the plan predicted for the same time,
  /// `interval` seconds after the plan started from a measured state. Returns false (and keeps
  /// the estimate) when disabled, when the interval is not in (0, max_interval] or when the
  /// inputs are not finite.
  bool update(const Eigen::Vector3d& measured_velocity, const Eigen::Vector3d& predicted_velocity,
              double interval);
  /// One update from one odometry sample: `gained` is the velocity (m/s) the vehicle gained
  /// beyond the prediction over the `interval` (s) since the previous sample, the prediction
  /// already containing the current estimate's compensation. The residual gained / interval
  /// enters at the gain per sample g_s = 1 - (1 - gain)^(interval / period), `period` (s) being
  /// the step the per-step gain is meant for: against a constant disturbance d whose residual is
  /// d - estimate the error decays as exp(-t / tau), tau = -period / ln(1 - gain), whatever the
  /// samples' spacing (72 ms at gain 0.5 and 50 ms steps). Returns false (and keeps the
  /// estimate) under update()'s conditions or a period that is not positive and finite.
  bool updateSample(const Eigen::Vector3d& gained, double interval, double period);
  /// The time constant (s) of updateSample() for `period` (0 at gain 1).
  double timeConstant(double period) const;
  /// Estimated external acceleration, m/s^2, world frame.
  const Eigen::Vector3d& estimate() const { return estimate_; }
  void reset() { estimate_.setZero(); }
  const DisturbanceObserverSettings& settings() const { return settings_; }

 private:
  void add(const Eigen::Vector3d& increment);

  DisturbanceObserverSettings settings_;
  Eigen::Vector3d estimate_ = Eigen::Vector3d::Zero();
};

}  // namespace cmpcc
