#pragma once
/// @file
/// A local plan: the predicted states and jerk inputs of one MPC solve, stamped with the time it
/// starts. Between stages the motion is the exact cubic under the planned constant jerk, so a
/// command sampled at any time is consistent with the predicted states.

#include <Eigen/Core>
#include <vector>

#include "cmpcc/mpc/vehicle_envelope.hpp"

namespace cmpcc {

/// [x, vx, ax, y, vy, ay, z, vz, az, t, vt, at]; t is absolute reference time (s).
using MpcState = Eigen::Matrix<double, 12, 1>;
/// [jx, jy, jz, jt].
using MpcInput = Eigen::Vector4d;

/// Index of each axis' position in MpcState; velocity and acceleration follow it.
enum MpcAxis : int { kAxisX = 0, kAxisY = 3, kAxisZ = 6, kAxisT = 9 };

struct PlanSample {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  Eigen::Vector3d jerk = Eigen::Vector3d::Zero();
  /// The acceleration to command: the planned acceleration, led by the inner-loop lag times the
  /// planned jerk, minus the estimated external acceleration of the plan (see
  /// DisturbanceObserver), bounded to the plan's vehicle envelope when it is enabled. Equal to
  /// `acceleration` without any of these.
  Eigen::Vector3d feedforward_acceleration = Eigen::Vector3d::Zero();
  /// True when the envelope changed the feed-forward (the vehicle cannot fly the plan there).
  bool feedforward_limited = false;
  /// Re-timing t, its rate vt and acceleration at (reference time, unwrapped).
  double reference_time = 0.0;
  double progress_rate = 0.0;
  double progress_acceleration = 0.0;
};

class TrajectoryPlan {
 public:
  TrajectoryPlan() = default;
  /// Sizes the plan for `horizon` stages of `dt`; the only allocation of a plan.
  TrajectoryPlan(int horizon, double dt);

  int horizon() const { return static_cast<int>(inputs_.size()); }
  double dt() const { return dt_; }
  double startTime() const { return start_time_; }
  double endTime() const { return start_time_ + dt_ * horizon(); }
  void setStartTime(double time) { start_time_ = time; }
  /// External acceleration (m/s^2) the plan expects to act on the vehicle; the feed-forward of
  /// every sample compensates it.
  const Eigen::Vector3d& disturbanceAcceleration() const { return disturbance_; }
  void setDisturbanceAcceleration(const Eigen::Vector3d& acceleration) {
    disturbance_ = acceleration;
  }

  /// Per-axis lag (s) of the vehicle's acceleration behind the command; the feed-forward of
  /// every sample leads the plan by it (ControllerSettings::acceleration_lag).
  const Eigen::Vector3d& accelerationLag() const { return acceleration_lag_; }
  void setAccelerationLag(const Eigen::Vector3d& lag) { acceleration_lag_ = lag; }

  /// The vehicle's envelope (ControllerSettings::envelope); when enabled, every sample's
  /// feed-forward is bounded to it (VehicleEnvelope::limit).
  const VehicleEnvelope& envelope() const { return envelope_; }
  void setEnvelope(const VehicleEnvelope& envelope) { envelope_ = envelope; }

  /// Stage k = 0..N (state 0 is the initial state of the solve).
  MpcState& state(int k) { return states_[k]; }
  const MpcState& state(int k) const { return states_[k]; }
  /// Stage k = 0..N-1.
  MpcInput& input(int k) { return inputs_[k]; }
  const MpcInput& input(int k) const { return inputs_[k]; }

  /// The planned motion at `time` (s, same clock as startTime()). Before the start it holds the
  /// initial state; after the end it continues from the last state with zero jerk.
  PlanSample sample(double time) const;
  /// The full 12-state at `time` under the same rules.
  MpcState stateAt(double time) const;

  /// True when every state and input is finite.
  bool isFinite() const;

 private:
  double start_time_ = 0.0;
  double dt_ = 0.05;
  Eigen::Vector3d disturbance_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_lag_ = Eigen::Vector3d::Zero();
  VehicleEnvelope envelope_;
  std::vector<MpcState> states_;
  std::vector<MpcInput> inputs_;
};

}  // namespace cmpcc
