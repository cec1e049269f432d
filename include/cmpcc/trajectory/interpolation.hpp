#pragma once
/// @file
/// Building a Trajectory from samples: quintic Hermite pieces and C2 interpolating splines.
/// Units: s for times, m for positions, m/s and m/s^2 for the derivatives.

#include <Eigen/Core>
#include <vector>

#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc {

/// The quintic on s in [0, duration] with p, p', p'' equal to (p0, v0, a0) at s = 0 and to
/// (p1, v1, a1) at s = duration. Throws std::invalid_argument on a non-positive duration.
PolynomialSegment quinticHermiteSegment(double duration, const Eigen::Vector3d& p0,
                                        const Eigen::Vector3d& v0, const Eigen::Vector3d& a0,
                                        const Eigen::Vector3d& p1, const Eigen::Vector3d& v1,
                                        const Eigen::Vector3d& a1);

/// Samples of a reference at strictly increasing times. `velocities` and `accelerations` are
/// either empty or the size of `times`; accelerations require velocities.
///
/// For a closed lap the last sample repeats the first (its time is the lap end): its position,
/// and its velocity and acceleration where given, must equal the first sample's within
/// 1e-6 * max(1, |value|) (infinity norm). The fit then uses the first sample's values at the seam.
struct TrajectorySamples {
  std::vector<double> times;
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3d> velocities;
  std::vector<Eigen::Vector3d> accelerations;
};

/// Which interpolant fitSamples() builds, by what the samples carry.
enum class SampleFit {
  cubic_spline,    ///< positions only: C2 cubic spline (not-a-knot ends; periodic when closed)
  quintic_spline,  ///< positions and velocities: quintic Hermite pieces with the knot
                   ///< accelerations solved for C3 (ends: see fitSamples)
  quintic_hermite  ///< positions, velocities and accelerations: quintic Hermite pieces
};

/// The fit fitSamples() uses for these samples.
SampleFit sampleFitFor(const TrajectorySamples& samples);

/// Fewest samples (a closed lap's repeated last sample included) each fit accepts: 4 for the
/// cubic spline (not-a-knot needs three pieces), 3 for the quintic spline (its end condition
/// spans three knots), 2 for quintic Hermite pieces.
int minimumSampleCount(SampleFit fit);

/// A C2 piecewise polynomial through every sample, one piece per sample interval, matching the
/// given velocities and accelerations exactly:
/// - positions only: cubic spline; open ends use the not-a-knot condition (p''' continuous at
///   the second and the second-to-last knot), a closed lap is periodic (C2 across the seam).
/// - positions and velocities: quintic Hermite pieces whose knot accelerations are solved so
///   that p''' is continuous at every interior knot (a C3 quintic spline). Open ends take the
///   acceleration of the single quintic through (p, p') at the first (last) three knots; a
///   closed lap is periodic. Both reproduce any quintic polynomial exactly.
/// - all three: quintic Hermite pieces (C2 by construction).
/// Throws std::invalid_argument on size mismatches, non-finite values, times not strictly
/// increasing, too few samples, or a closed lap whose last sample does not repeat the first.
Trajectory fitSamples(const TrajectorySamples& samples, TrajectoryTopology topology);

}  // namespace cmpcc
