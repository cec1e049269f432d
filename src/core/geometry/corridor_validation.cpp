#include "cmpcc/geometry/corridor_validation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "cmpcc/geometry/chebyshev_center.hpp"
#include "cmpcc/geometry/polyhedron_distance.hpp"

namespace cmpcc {

void CorridorValidationSettings::validate() const {
  const bool ok = std::isfinite(tolerance) && tolerance > 0.0 && std::isfinite(sample_step) &&
                  sample_step > 0.0 && std::isfinite(time_tolerance) && time_tolerance > 0.0;
  if (!ok) {
    std::ostringstream message;
    message << "CorridorValidationSettings: tolerance, sample_step and time_tolerance must be "
               "positive and finite (got "
            << tolerance << ", " << sample_step << ", " << time_tolerance << ")";
    throw std::invalid_argument(message.str());
  }
}

namespace {

class Validator {
 public:
  Validator(const Corridor& corridor, const Trajectory& reference,
            const CorridorValidationSettings& settings)
      : corridor_(corridor), reference_(reference), settings_(settings) {
    closed_ = reference.isClosed();
    const double lap = reference.duration();
    intervals_ = std::max<long>(1, static_cast<long>(std::ceil(lap / settings.sample_step - 1e-9)));
    step_ = lap / static_cast<double>(intervals_);
    // A closed lap's last sample would repeat the first.
    sample_count_ = closed_ ? intervals_ : intervals_ + 1;
    positions_.reserve(static_cast<std::size_t>(sample_count_));
    for (long k = 0; k < sample_count_; ++k) positions_.push_back(positionAt(sampleTime(k)));
  }

  CorridorValidation run() {
    CorridorValidation result;
    for (std::size_t i = 0; i < corridor_.size(); ++i) {
      result.coverage.push_back(coverageOf(corridor_.polyhedron(i)));
    }
    result.gaps = gapsOf(result.coverage);
    const std::size_t pairs = corridor_.size() < 2 ? 0
                              : closed_            ? corridor_.size()
                                                   : corridor_.size() - 1;
    for (std::size_t i = 0; i < pairs; ++i) {
      const std::size_t j = (i + 1) % corridor_.size();
      const ChebyshevBall ball =
          chebyshevCenterOfIntersection(corridor_.polyhedron(i), corridor_.polyhedron(j));
      const bool overlaps = ball.status == LpStatus::unbounded ||
                            (ball.status == LpStatus::optimal && ball.radius > settings_.tolerance);
      if (!overlaps) {
        result.non_overlapping.push_back(
            {i, j, ball.status == LpStatus::optimal ? ball.radius : -1.0});
      }
    }
    findMinimumClearance(result);
    return result;
  }

 private:
  double sampleTime(long k) const {
    return reference_.startTime() + static_cast<double>(k) * step_;
  }
  Eigen::Vector3d positionAt(double t) const {
    return reference_.position(reference_.normalizeTime(t));
  }
  bool inside(const Polyhedron& polyhedron, double t) const {
    return polyhedron.contains(positionAt(t), settings_.tolerance);
  }
  // Bisects between an inside and an outside time; returns the inside end of the bracket.
  double crossing(const Polyhedron& polyhedron, double t_in, double t_out) const {
    while (std::abs(t_out - t_in) > settings_.time_tolerance) {
      const double middle = 0.5 * (t_in + t_out);
      if (middle == t_in || middle == t_out) break;
      (inside(polyhedron, middle) ? t_in : t_out) = middle;
    }
    return t_in;
  }

  std::vector<TimeInterval> coverageOf(const Polyhedron& polyhedron) const {
    std::vector<bool> in(static_cast<std::size_t>(sample_count_));
    long outside_sample = -1;
    for (long k = 0; k < sample_count_; ++k) {
      in[static_cast<std::size_t>(k)] =
          polyhedron.contains(positions_[static_cast<std::size_t>(k)], settings_.tolerance);
      if (!in[static_cast<std::size_t>(k)] && outside_sample < 0) outside_sample = k;
    }
    std::vector<TimeInterval> intervals;
    if (outside_sample < 0) {
      intervals.push_back({reference_.startTime(), reference_.endTime()});
      return intervals;
    }
    auto at = [&](long k) {
      return in[static_cast<std::size_t>(((k % sample_count_) + sample_count_) % sample_count_)];
    };
    // Closed: walk once round the lap starting just after an outside sample, in unwrapped time.
    const long first = closed_ ? outside_sample + 1 : 0;
    const long last = closed_ ? outside_sample + sample_count_ - 1 : sample_count_ - 1;
    for (long k = first; k <= last; ++k) {
      if (!at(k) || (k > first && at(k - 1))) continue;
      long end = k;
      while (end < last && at(end + 1)) ++end;
      TimeInterval interval;
      interval.begin = (!closed_ && k == 0)
                           ? reference_.startTime()
                           : crossing(polyhedron, sampleTime(k), sampleTime(k - 1));
      interval.end = (!closed_ && end == sample_count_ - 1)
                         ? reference_.endTime()
                         : crossing(polyhedron, sampleTime(end), sampleTime(end + 1));
      if (closed_ && interval.begin >= reference_.endTime()) {
        interval.begin -= reference_.duration();
        interval.end -= reference_.duration();
      }
      intervals.push_back(interval);
      k = end;
    }
    std::sort(intervals.begin(), intervals.end(),
              [](const TimeInterval& a, const TimeInterval& b) { return a.begin < b.begin; });
    return intervals;
  }

  std::vector<TimeInterval> gapsOf(const std::vector<std::vector<TimeInterval>>& coverage) const {
    std::vector<TimeInterval> all;
    for (const auto& intervals : coverage)
      all.insert(all.end(), intervals.begin(), intervals.end());
    std::sort(all.begin(), all.end(),
              [](const TimeInterval& a, const TimeInterval& b) { return a.begin < b.begin; });
    const double start = reference_.startTime();
    const double end = reference_.endTime();
    // Bisection leaves each end up to time_tolerance short of the crossing: intervals closer
    // than twice that are contiguous.
    const double join = 2.0 * settings_.time_tolerance;
    std::vector<TimeInterval> gaps;
    if (all.empty()) {
      gaps.push_back({start, end});
      return gaps;
    }
    double reach = all.front().begin;
    if (!closed_ && reach > start + join) gaps.push_back({start, reach});
    reach = all.front().end;
    for (std::size_t k = 1; k < all.size(); ++k) {
      if (all[k].begin > reach + join) gaps.push_back({reach, all[k].begin});
      reach = std::max(reach, all[k].end);
    }
    if (!closed_) {
      if (reach < end - join) gaps.push_back({reach, end});
      return gaps;
    }
    // Closed: the stretch from the furthest reach round to the first begin, and whatever part
    // of the early gaps the intervals running across the seam already cover.
    const double lap = reference_.duration();
    const double wrapped_reach = reach - lap;
    if (all.front().begin + lap > reach + join) gaps.push_back({reach, all.front().begin + lap});
    std::vector<TimeInterval> kept;
    for (TimeInterval gap : gaps) {
      if (gap.end <= wrapped_reach + join) continue;
      if (gap.begin < wrapped_reach) gap.begin = wrapped_reach;
      if (gap.begin >= end) {
        gap.begin -= lap;
        gap.end -= lap;
      }
      kept.push_back(gap);
    }
    std::sort(kept.begin(), kept.end(),
              [](const TimeInterval& a, const TimeInterval& b) { return a.begin < b.begin; });
    return kept;
  }

  // max over polyhedra of the distance to the boundary, and which polyhedron gives it.
  double clearanceAt(const Eigen::Vector3d& position, std::size_t& best) const {
    double clearance = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < corridor_.size(); ++i) {
      const double distance = distanceToBoundary(corridor_.polyhedron(i), position);
      if (distance > clearance) {
        clearance = distance;
        best = i;
      }
    }
    return clearance;
  }

  void findMinimumClearance(CorridorValidation& result) const {
    long worst = 0;
    for (long k = 0; k < sample_count_; ++k) {
      std::size_t which = 0;
      const double clearance = clearanceAt(positions_[static_cast<std::size_t>(k)], which);
      if (clearance < result.min_clearance) {
        result.min_clearance = clearance;
        result.min_clearance_time = sampleTime(k);
        result.min_clearance_polyhedron = which;
        worst = k;
      }
    }
    // Golden-section refinement between the neighbouring samples: the clearance is piecewise
    // smooth, and at the sampling step locally unimodal.
    double lo = sampleTime(worst - 1);
    double hi = sampleTime(worst + 1);
    if (!closed_) {
      lo = std::max(lo, reference_.startTime());
      hi = std::min(hi, reference_.endTime());
    }
    const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
    auto f = [&](double t) {
      std::size_t which = 0;
      return clearanceAt(positionAt(t), which);
    };
    double a = hi - ratio * (hi - lo);
    double b = lo + ratio * (hi - lo);
    double fa = f(a);
    double fb = f(b);
    while (hi - lo > settings_.time_tolerance) {
      if (fa < fb) {
        hi = b;
        b = a;
        fb = fa;
        a = hi - ratio * (hi - lo);
        fa = f(a);
      } else {
        lo = a;
        a = b;
        fa = fb;
        b = lo + ratio * (hi - lo);
        fb = f(b);
      }
    }
    const double t = 0.5 * (lo + hi);
    std::size_t which = 0;
    const double clearance = clearanceAt(positionAt(t), which);
    if (clearance < result.min_clearance) {
      result.min_clearance = clearance;
      result.min_clearance_time = closed_ ? reference_.normalizeTime(t) : t;
      result.min_clearance_polyhedron = which;
    }
  }

  const Corridor& corridor_;
  const Trajectory& reference_;
  const CorridorValidationSettings& settings_;
  bool closed_ = false;
  long intervals_ = 1;
  long sample_count_ = 1;
  double step_ = 0.0;
  std::vector<Eigen::Vector3d> positions_;
};

}  // namespace

CorridorValidation validateCorridor(const Corridor& corridor, const Trajectory& reference,
                                    const CorridorValidationSettings& settings) {
  settings.validate();
  if (corridor.empty()) throw std::invalid_argument("validateCorridor: the corridor is empty");
  return Validator(corridor, reference, settings).run();
}

}  // namespace cmpcc
