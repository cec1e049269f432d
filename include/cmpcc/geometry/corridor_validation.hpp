#pragma once
/// @file
/// Does a corridor contain a reference trajectory? Coverage intervals per polyhedron, gaps,
/// consecutive polyhedra that do not overlap, and the clearance profile: the distance from the
/// reference to the boundary of the union of the polyhedra (geometry/union_clearance.hpp), its
/// local minima and the stretches closer to the boundary than a margin.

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
  /// m. Stretches of the reference whose clearance is below this are reported
  /// (CorridorValidation::below_margin). Meant to be the controller's tube safety margin: a
  /// vehicle that tracks the reference with that error must still fit. Default 0.05; 0 reports
  /// only the stretches outside the corridor.
  double clearance_margin = 0.05;

  /// Throws std::invalid_argument unless tolerance, sample_step and time_tolerance are positive
  /// and finite and clearance_margin is finite and non-negative.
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

/// The clearance of the reference at one time (UnionClearance at p(t)).
struct ClearancePoint {
  double time = 0.0;       ///< s; for a closed reference in [startTime, endTime)
  double clearance = 0.0;  ///< m; negative outside the corridor
  /// Inside: the polyhedron whose face is nearest (UnionClearance::polyhedron); outside: the
  /// nearest polyhedron.
  std::size_t polyhedron = 0;
  Eigen::Index face = -1;  ///< that polyhedron's face, -1 when none
  bool exact = true;       ///< false: clearance is a lower bound (UnionClearance::exact)
};

/// A stretch of reference time during which the clearance is below the margin.
struct ClearanceStretch {
  TimeInterval interval;   ///< same conventions as coverage intervals
  ClearancePoint minimum;  ///< the smallest clearance found inside the stretch
};

struct CorridorValidation {
  /// coverage[i]: the times during which the reference is inside polyhedron i, ascending.
  /// Interval ends are the last (first) inside time, within time_tolerance of the crossing.
  std::vector<std::vector<TimeInterval>> coverage;
  /// Times inside no polyhedron, ascending (same conventions).
  std::vector<TimeInterval> gaps;
  std::vector<PolyhedronPair> non_overlapping;
  /// The clearance at every sample time (uniform, at most sample_step apart; for a closed
  /// reference the seam is sampled once), ascending in time.
  std::vector<ClearancePoint> clearance_profile;
  /// The local minima of the profile, each refined by golden-section search between its
  /// neighbouring samples, ascending by clearance (the first is the minimum). At most
  /// kMaxClearanceMinima; at least one.
  std::vector<ClearancePoint> clearance_minima;
  /// How many local minima the profile has (clearance_minima keeps the smallest of them).
  std::size_t clearance_minima_found = 0;
  /// The stretches below clearance_margin, ascending in time.
  std::vector<ClearanceStretch> below_margin;
  /// m. The smallest clearance found: clearance_minima.front(); negative when some p(t) lies
  /// outside every polyhedron (minus its distance to the nearest polyhedron).
  double min_clearance = std::numeric_limits<double>::infinity();
  double min_clearance_time = 0.0;  ///< s, where min_clearance occurs
  /// The polyhedron whose face is nearest at min_clearance_time (outside: the nearest one).
  std::size_t min_clearance_polyhedron = 0;
  /// False when some clearance is only a lower bound (UnionClearance::exact).
  bool clearance_exact = true;

  /// Local minima kept (the smallest ones).
  static constexpr std::size_t kMaxClearanceMinima = 64;

  /// True iff the reference is inside the corridor at every time (no gaps).
  bool covered() const { return gaps.empty(); }
};

/// Checks `corridor` against `reference`. A closed reference is treated as periodic: coverage
/// wraps across the seam and the last polyhedron must overlap the first. Deterministic.
/// Throws std::invalid_argument on an empty corridor or invalid settings.
CorridorValidation validateCorridor(const Corridor& corridor, const Trajectory& reference,
                                    const CorridorValidationSettings& settings = {});

}  // namespace cmpcc
