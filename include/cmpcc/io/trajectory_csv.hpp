#pragma once
/// @file
/// Sampled reference trajectories as CSV, fitted by a C2 interpolant (see docs/formats.md):
///
///     t,x,y,z[,vx,vy,vz[,ax,ay,az]]
///     0.00,0.0,0.0,2.0,...
///
/// Units: s, m, m/s, m/s^2. Times strictly increase (any spacing). Blank lines and lines
/// starting with '#' are ignored. The fit passes through every sample and matches the given
/// velocities and accelerations: positions only -> C2 cubic spline (not-a-knot ends);
/// with velocities -> C3 quintic spline; with accelerations -> quintic Hermite pieces
/// (cmpcc/trajectory/interpolation.hpp).

#include <iosfwd>
#include <string>

#include "cmpcc/trajectory/interpolation.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::io {

/// How the loader decides between an open trajectory and a closed lap.
enum class CsvClosure {
  automatic,  ///< closed when the last position equals the first within closure_tolerance
  open,       ///< always open, even if the ends meet
  closed      ///< always a lap: the last position must equal the first within closure_tolerance
};

struct TrajectoryCsvOptions {
  CsvClosure closure = CsvClosure::automatic;
  /// Largest |p_last - p_first| (infinity norm, m) for the ends to count as one point. 1e-9 m
  /// is far below any sampling precision that matters, far above printing round-off.
  double closure_tolerance = 1e-9;
};

/// Reads and fits a sampled trajectory. For a lap the last row repeats the first (its time is
/// the lap end); the fit is periodic and uses the first row's values at the seam, and given
/// velocities/accelerations of the last row must match the first row's within
/// 1e-6 * max(1, |value|). Throws LoadError naming the file, the line and column, and the value:
/// missing or empty file, wrong or missing header columns, ragged rows, non-numbers, NaN/Inf,
/// times not strictly increasing, too few rows for the fit, a forced lap whose ends differ.
Trajectory loadTrajectoryCsv(const std::string& path, const TrajectoryCsvOptions& options = {});

/// Same on text in memory; `source_name` stands for the file in errors.
Trajectory parseTrajectoryCsv(const std::string& text, const std::string& source_name,
                              const TrajectoryCsvOptions& options = {});

/// Writes samples as CSV: the columns present in `samples` (velocities and accelerations when
/// non-empty), numbers in shortest exact form.
void saveTrajectoryCsv(std::ostream& out, const TrajectorySamples& samples);

}  // namespace cmpcc::io
