#pragma once
/// @file
/// Does a corridor contain a reference trajectory? Coverage intervals per polyhedron, gaps,
/// consecutive polyhedra that do not overlap, and the smallest clearance to the boundary.

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <vector>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc {

struct CorridorValidationSettings {
  /// m. A point at most this far outside a face plane counts as inside (so a reference lying
  /// on a shared face is covered). Also the smallest Chebyshev radius (m) of P_i ∩ P_{i+1} that
  /// counts as an overlap. Default 1e-6.
  double tolerance = 1e-6;
  /// s. The reference is sampled uniformly at (at most) this step; in/out changes between
  /// samples are located by bisection. Excursions shorter than the step can be missed.
  /// Default 0.01.
  double sample_step = 0.01;
  /// s. Bisection stops when the in/out bracket is this short. Default 1e-9.
  double time_tolerance = 1e-9;

  /// Throws std::invalid_argument unless all three are positive and finite.
  void validate() const;
};

/// Reference times [begin, end] (s). For a closed reference begin lies in
/// [startTime, endTime) and end may exceed endTime when the interval runs across the seam
/// (read times modulo the lap).
struct TimeInterval {
  double begin = 0.0;
  double end = 0.0;
  double length() const { return end - begin; }
};

/// Consecutive polyhedra (in corridor order; last-to-first too for a closed reference) whose
/// intersection has no interior.
struct PolyhedronPair {
  std::size_t first = 0;
  std::size_t second = 0;
  /// m. Chebyshev radius of the intersection: <= 0 touching or apart (-radius is how far
  /// every face of both would have to move out for them to meet).
  double intersection_radius = 0.0;
};

struct CorridorValidation {
  /// coverage[i]: the times during which the reference is inside polyhedron i, ascending.
  /// Interval ends are the last (first) inside time, within time_tolerance of the crossing.
  std::vector<std::vector<TimeInterval>> coverage;
  /// Times inside no polyhedron, ascending (same conventions).
  std::vector<TimeInterval> gaps;
  std::vector<PolyhedronPair> non_overlapping;
  /// m. min over reference time of (max over polyhedra of the distance from p(t) to that
  /// polyhedron's boundary); negative when some p(t) lies outside every polyhedron.
  double min_clearance = std::numeric_limits<double>::infinity();
  double min_clearance_time = 0.0;  ///< s, where min_clearance occurs
  /// The polyhedron giving the clearance at min_clearance_time.
  std::size_t min_clearance_polyhedron = 0;

  /// True iff the reference is inside the corridor at every time (no gaps).
  bool covered() const { return gaps.empty(); }
};

/// Checks `corridor` against `reference`. A closed reference is treated as periodic: coverage
/// wraps across the seam and the last polyhedron must overlap the first. Deterministic.
/// Throws std::invalid_argument on an empty corridor or invalid settings.
CorridorValidation validateCorridor(const Corridor& corridor, const Trajectory& reference,
                                    const CorridorValidationSettings& settings = {});

}  // namespace cmpcc
