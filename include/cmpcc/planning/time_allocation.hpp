#pragma once
/// @file
/// The first guess of the timing along a taught path: a speed profile on the polyline (slower at
/// corners, accelerations limited, rest at the ends of an open path), integrated to a time law
/// arc(t). The reference optimiser scales it and assigns its stages to polyhedra with it.

#include <vector>

#include "cmpcc/planning/taught_polyline.hpp"

namespace cmpcc::planning {

struct GuessTiming {
  std::vector<double> arc;   ///< m, increasing, from 0 to the path length
  std::vector<double> time;  ///< s, increasing, from 0
  double duration() const { return time.back(); }
  /// Arc length at time t (linear between samples; clamped to [0, duration]).
  double arcAt(double t) const;
};

/// Speed at most `speed` (m/s); at a vertex turning by angle theta at most
/// speed * max(0.15, (1 + cos theta) / 2) (a right angle halves it); speed changes limited by
/// `acceleration` (m/s^2, forward and backward passes); rest at the ends of an open path,
/// periodic for a closed one. Throws std::invalid_argument on a non-positive speed,
/// acceleration or step.
GuessTiming guessTiming(const TaughtPolyline& path, double speed, double acceleration,
                        double sample_step);

}  // namespace cmpcc::planning
