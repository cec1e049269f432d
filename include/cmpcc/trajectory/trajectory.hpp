#pragma once
/// @file
/// The global reference trajectory p(t): a piecewise polynomial in R^3.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace cmpcc {

/// One polynomial piece. Row a of `coefficients` holds axis a (x, y, z) in ascending powers of
/// the local time s = t - (start of the piece), s in [0, duration]. Units: m, s.
struct PolynomialSegment {
  double duration = 0.0;
  Eigen::Matrix<double, 3, Eigen::Dynamic> coefficients;
};

/// Position and its first three time derivatives at one reference time.
struct TrajectorySample {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  Eigen::Vector3d jerk = Eigen::Vector3d::Zero();
};

enum class TrajectoryTopology {
  open,   ///< t is clamped to [start, end]
  closed  ///< a lap: t wraps modulo the duration, p(t + T) = p(t)
};

/// Piecewise polynomial reference p(t) over [start_time, start_time + sum(durations)].
/// Evaluation is exact (Horner on the stored coefficients) and allocation-free; pieces are found
/// by binary search over the breakpoints. For a closed lap, evaluation is continuous in p, p', p''
/// across the seam (checked at construction); p''' may jump there and at any breakpoint.
class Trajectory {
 public:
  /// Throws std::invalid_argument on no segments, a non-positive or non-finite duration,
  /// non-finite coefficients, or (closed) a seam where p, p', p'' do not match within 1e-6.
  Trajectory(double start_time, std::vector<PolynomialSegment> segments,
             TrajectoryTopology topology = TrajectoryTopology::open);

  double startTime() const { return start_time_; }
  double endTime() const { return end_time_; }
  double duration() const { return end_time_ - start_time_; }
  bool isClosed() const { return topology_ == TrajectoryTopology::closed; }
  TrajectoryTopology topology() const { return topology_; }

  /// Maps any t into [start, end]: modulo the lap for closed (result in [start, end)), clamped
  /// for open. A NaN stays NaN.
  double normalizeTime(double t) const;
  /// t - normalizeTime(from), on a closed trajectory moved by whole laps to the nearest: `from`
  /// plus this is the unwrapped time (continuous over laps) of a wrapped time t near `from`.
  double lapOffset(double t, double from) const;

  Eigen::Vector3d position(double t) const;
  Eigen::Vector3d velocity(double t) const;
  Eigen::Vector3d acceleration(double t) const;
  Eigen::Vector3d jerk(double t) const;
  TrajectorySample evaluate(double t) const;

  /// Index of the piece that evaluates normalizeTime(t): binary search over the breakpoints,
  /// O(log n). A time exactly on breakpoint k belongs to piece k; the end time of an open
  /// trajectory belongs to the last piece.
  std::size_t segmentIndex(double t) const;

  std::size_t segmentCount() const { return segments_.size(); }
  const PolynomialSegment& segment(std::size_t index) const { return segments_[index]; }
  /// Absolute start time of each segment, plus the end time (size segmentCount() + 1).
  const std::vector<double>& breakpoints() const { return breakpoints_; }

 private:
  /// p and its derivatives up to kOrder at t (normalised first); out[j] = d^j p / dt^j.
  template <int kOrder>
  void derivativesAt(double t, Eigen::Vector3d (&out)[kOrder + 1]) const;

  double start_time_;
  double end_time_;
  TrajectoryTopology topology_;
  std::vector<PolynomialSegment> segments_;
  std::vector<double> breakpoints_;
};

}  // namespace cmpcc
