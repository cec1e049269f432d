#pragma once
/// @file
/// A separate time profile along a reference's path, as the authors' planner hands over: the
/// path parameter s (the reference's own time, so the path is reference.position(s)) advanced
/// with a piecewise-constant d2s/dt2 on a grid of s, as fast as per-axis speed and acceleration
/// limits allow (the classic two-pass time-optimal profile on x = (ds/dt)^2, which is linear in
/// s on a cell of constant d2s/dt2). The re-timed motion p(t) = r(s(t)) is C1, not C2: its
/// acceleration jumps where d2s/dt2 does, which is why planTrack keeps the C2 reference and
/// returns this alongside.

#include <vector>

#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::planning {

struct TimeProfile {
  /// Grid nodes k = 0..K: time t_k (s), path parameter s_k (s of reference time) and rate
  /// ds/dt at the node (1 = the reference's own speed).
  std::vector<double> time;
  std::vector<double> parameter;
  std::vector<double> rate;
  /// d2s/dt2 (1/s) held on cell k = [t_k, t_{k+1}] (size K).
  std::vector<double> acceleration;

  double duration() const { return time.back() - time.front(); }
  /// s(t), ds/dt, d2s/dt2 at time t (clamped, or wrapped for a periodic profile).
  void evaluate(double t, double& s, double& rate_at, double& acceleration_at) const;
};

struct TimeProfileSettings {
  double max_speed = 4.0;         ///< m/s per axis
  double max_acceleration = 5.0;  ///< m/s^2 per axis
  /// s (of reference time) between grid nodes; the limits are enforced at the nodes (the
  /// acceleration of a cell at both of its nodes).
  double parameter_step = 0.01;

  /// Throws std::invalid_argument naming the field and value unless positive and finite.
  void validate() const;
};

/// Open reference: rest to rest (ds/dt = 0 at both ends). Closed reference: periodic (the rate
/// at the seam is the one the passes settle on over two laps). Throws std::invalid_argument on
/// invalid settings.
TimeProfile optimizeTimeProfile(const Trajectory& reference, const TimeProfileSettings& settings);

}  // namespace cmpcc::planning
