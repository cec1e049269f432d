#include "cmpcc/trajectory/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cmpcc/core/number_text.hpp"

namespace cmpcc {

namespace {

/// Position and derivatives up to order `kOrder` of one polynomial piece at local time s, by the
/// derivative-carrying Horner scheme (one pass over the coefficients, no powers of s formed).
template <int kOrder>
void hornerDerivatives(const Eigen::Matrix<double, 3, Eigen::Dynamic>& c, double s,
                       Eigen::Vector3d (&out)[kOrder + 1]) {
  for (int j = 0; j <= kOrder; ++j) out[j].setZero();
  const Eigen::Index degree = c.cols() - 1;
  for (Eigen::Index i = degree; i >= 0; --i) {
    // Bounds known at compile time keep the loop empty for kOrder == 0.
    for (int j = kOrder; j >= 1; --j) {
      if (j <= degree - i) out[j] = out[j] * s + out[j - 1];
    }
    out[0] = out[0] * s + c.col(i);
  }
  // The scheme yields p^(j) / j!; restore the factorials.
  double factorial = 1.0;
  for (int j = 2; j <= kOrder; ++j) {
    factorial *= j;
    out[j] *= factorial;
  }
}

std::string vectorText(const Eigen::Vector3d& v) {
  return "(" + shortestNumberText(v.x()) + ", " + shortestNumberText(v.y()) + ", " +
         shortestNumberText(v.z()) + ")";
}

}  // namespace

Trajectory::Trajectory(double start_time, std::vector<PolynomialSegment> segments,
                       TrajectoryTopology topology)
    : start_time_(start_time),
      end_time_(start_time),
      topology_(topology),
      segments_(std::move(segments)) {
  if (!std::isfinite(start_time_)) {
    throw std::invalid_argument("trajectory: start time is not finite");
  }
  if (segments_.empty()) {
    throw std::invalid_argument("trajectory: no segments");
  }
  breakpoints_.reserve(segments_.size() + 1);
  breakpoints_.push_back(start_time_);
  for (std::size_t k = 0; k < segments_.size(); ++k) {
    const PolynomialSegment& piece = segments_[k];
    const std::string name = "trajectory: segment " + std::to_string(k);
    if (!std::isfinite(piece.duration) || piece.duration <= 0.0) {
      throw std::invalid_argument(name + " has a non-positive or non-finite duration (" +
                                  shortestNumberText(piece.duration) + ")");
    }
    if (piece.coefficients.cols() == 0) {
      throw std::invalid_argument(name + " has no coefficients");
    }
    if (!piece.coefficients.allFinite()) {
      throw std::invalid_argument(name + " has non-finite coefficients");
    }
    const double next = breakpoints_.back() + piece.duration;
    // A duration below the spacing of doubles at this time would give two equal breakpoints and
    // a piece that no time maps to.
    if (!(next > breakpoints_.back()) || !std::isfinite(next)) {
      throw std::invalid_argument(name + " is too short to be represented at time " +
                                  shortestNumberText(breakpoints_.back()));
    }
    breakpoints_.push_back(next);
  }
  end_time_ = breakpoints_.back();

  if (topology_ == TrajectoryTopology::closed) {
    Eigen::Vector3d at_start[3];
    Eigen::Vector3d at_end[3];
    hornerDerivatives<2>(segments_.front().coefficients, 0.0, at_start);
    hornerDerivatives<2>(segments_.back().coefficients, segments_.back().duration, at_end);
    const char* names[3] = {"position", "velocity", "acceleration"};
    for (int order = 0; order < 3; ++order) {
      const double scale = std::max({1.0, at_start[order].lpNorm<Eigen::Infinity>(),
                                     at_end[order].lpNorm<Eigen::Infinity>()});
      if ((at_start[order] - at_end[order]).lpNorm<Eigen::Infinity>() > 1e-6 * scale) {
        throw std::invalid_argument(std::string("trajectory: closed lap does not join: ") +
                                    names[order] + " at the end " + vectorText(at_end[order]) +
                                    " differs from the start " + vectorText(at_start[order]));
      }
    }
  }
}

double Trajectory::normalizeTime(double t) const {
  if (topology_ == TrajectoryTopology::open) {
    return std::clamp(t, start_time_, end_time_);
  }
  if (t >= start_time_ && t < end_time_) return t;
  const double lap = end_time_ - start_time_;
  double offset = std::fmod(t - start_time_, lap);
  if (offset < 0.0) offset += lap;
  // offset + lap may round up to exactly lap for a tiny negative offset.
  if (offset >= lap) offset = 0.0;
  return start_time_ + offset;
}

double Trajectory::lapOffset(double t, double from) const {
  double offset = t - normalizeTime(from);
  if (topology_ == TrajectoryTopology::closed) {
    const double lap = end_time_ - start_time_;
    offset -= lap * std::round(offset / lap);
  }
  return offset;
}

std::size_t Trajectory::segmentIndex(double t) const {
  const double u = normalizeTime(t);
  // Interior breakpoints only: a time on breakpoint k starts piece k, the end time stays in the
  // last piece.
  const auto first = breakpoints_.begin() + 1;
  const auto last = breakpoints_.end() - 1;
  return static_cast<std::size_t>(std::upper_bound(first, last, u) - first);
}

template <int kOrder>
void Trajectory::derivativesAt(double t, Eigen::Vector3d (&out)[kOrder + 1]) const {
  const double u = normalizeTime(t);
  // NaN compares false everywhere: upper_bound then returns piece 0 and the NaN propagates.
  const auto first = breakpoints_.begin() + 1;
  const auto last = breakpoints_.end() - 1;
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(first, last, u) - first);
  hornerDerivatives<kOrder>(segments_[k].coefficients, u - breakpoints_[k], out);
}

Eigen::Vector3d Trajectory::position(double t) const {
  Eigen::Vector3d out[1];
  derivativesAt<0>(t, out);
  return out[0];
}

Eigen::Vector3d Trajectory::velocity(double t) const {
  Eigen::Vector3d out[2];
  derivativesAt<1>(t, out);
  return out[1];
}

Eigen::Vector3d Trajectory::acceleration(double t) const {
  Eigen::Vector3d out[3];
  derivativesAt<2>(t, out);
  return out[2];
}

Eigen::Vector3d Trajectory::jerk(double t) const {
  Eigen::Vector3d out[4];
  derivativesAt<3>(t, out);
  return out[3];
}

TrajectorySample Trajectory::evaluate(double t) const {
  Eigen::Vector3d out[4];
  derivativesAt<3>(t, out);
  TrajectorySample sample;
  sample.position = out[0];
  sample.velocity = out[1];
  sample.acceleration = out[2];
  sample.jerk = out[3];
  return sample;
}

}  // namespace cmpcc
