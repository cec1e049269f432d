#include "cmpcc/geometry/corridor_validation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "cmpcc/geometry/chebyshev_center.hpp"
#include "cmpcc/geometry/polyhedron_distance.hpp"
#include "cmpcc/geometry/union_clearance.hpp"

namespace cmpcc {

void CorridorValidationSettings::validate() const {
  const bool ok = std::isfinite(tolerance) && tolerance > 0.0 && std::isfinite(sample_step) &&
                  sample_step > 0.0 && std::isfinite(time_tolerance) && time_tolerance > 0.0;
  if (!(std::isfinite(clearance_margin) && clearance_margin >= 0.0)) {
    std::ostringstream message;
    message << "CorridorValidationSettings: clearance_margin must be finite and non-negative (got "
            << clearance_margin << ")";
    throw std::invalid_argument(message.str());
  }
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
    clearanceProfile(result);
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
  // Bisects between a time where `holds` and one where it does not; returns the end where it
  // holds.
  template <typename Predicate>
  double crossing(const Predicate& holds, double t_in, double t_out) const {
    while (std::abs(t_out - t_in) > settings_.time_tolerance) {
      const double middle = 0.5 * (t_in + t_out);
      if (middle == t_in || middle == t_out) break;
      (holds(middle) ? t_in : t_out) = middle;
    }
    return t_in;
  }
  double crossing(const Polyhedron& polyhedron, double t_in, double t_out) const {
    return crossing([&](double t) { return inside(polyhedron, t); }, t_in, t_out);
  }

  std::vector<TimeInterval> coverageOf(const Polyhedron& polyhedron) const {
    std::vector<bool> in(static_cast<std::size_t>(sample_count_));
    for (long k = 0; k < sample_count_; ++k) {
      in[static_cast<std::size_t>(k)] =
          polyhedron.contains(positions_[static_cast<std::size_t>(k)], settings_.tolerance);
    }
    return intervalsWhere(
        [&](long k) { return static_cast<bool>(in[static_cast<std::size_t>(k)]); },
        [&](double t) { return inside(polyhedron, t); });
  }

  // The time intervals where a property holds, from its value at every sample (`at_sample(k)`,
  // k in [0, sample_count_)) and at any time (`holds(t)`): runs of samples where it holds, their
  // ends bisected between samples. A closed lap is walked once round from just after a sample
  // where it fails, in unwrapped time; intervals come sorted by their start.
  template <typename AtSample, typename Holds>
  std::vector<TimeInterval> intervalsWhere(AtSample at_sample, Holds holds) const {
    const long n = sample_count_;
    long failing_sample = -1;
    for (long k = 0; k < n && failing_sample < 0; ++k) {
      if (!at_sample(k)) failing_sample = k;
    }
    std::vector<TimeInterval> intervals;
    if (failing_sample < 0) {
      intervals.push_back({reference_.startTime(), reference_.endTime()});
      return intervals;
    }
    auto at = [&](long k) { return at_sample(((k % n) + n) % n); };
    const long first = closed_ ? failing_sample + 1 : 0;
    const long last = closed_ ? failing_sample + n - 1 : n - 1;
    for (long k = first; k <= last; ++k) {
      if (!at(k) || (k > first && at(k - 1))) continue;
      long end = k;
      while (end < last && at(end + 1)) ++end;
      TimeInterval interval;
      interval.begin = (!closed_ && k == 0) ? reference_.startTime()
                                            : crossing(holds, sampleTime(k), sampleTime(k - 1));
      interval.end = (!closed_ && end == n - 1)
                         ? reference_.endTime()
                         : crossing(holds, sampleTime(end), sampleTime(end + 1));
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

  ClearancePoint clearanceAt(double t) const {
    const UnionClearance clearance = unionClearance(corridor_, positionAt(t), clearance_settings_);
    ClearancePoint point;
    point.time = closed_ ? reference_.normalizeTime(t) : t;
    point.clearance = clearance.clearance;
    point.polyhedron = clearance.polyhedron;
    point.face = clearance.face;
    point.exact = clearance.exact;
    return point;
  }

  // Golden-section search for the smallest clearance in [lo, hi] (unwrapped times): the
  // clearance is continuous (1-Lipschitz in p) and, at the sampling step, locally unimodal.
  ClearancePoint refineMinimum(double lo, double hi, const ClearancePoint& sample) const {
    const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
    double a = hi - ratio * (hi - lo);
    double b = lo + ratio * (hi - lo);
    ClearancePoint fa = clearanceAt(a);
    ClearancePoint fb = clearanceAt(b);
    while (hi - lo > settings_.time_tolerance) {
      if (fa.clearance < fb.clearance) {
        hi = b;
        b = a;
        fb = fa;
        a = hi - ratio * (hi - lo);
        fa = clearanceAt(a);
      } else {
        lo = a;
        a = b;
        fa = fb;
        b = lo + ratio * (hi - lo);
        fb = clearanceAt(b);
      }
    }
    const ClearancePoint middle = clearanceAt(0.5 * (lo + hi));
    return middle.clearance < sample.clearance ? middle : sample;
  }

  void clearanceProfile(CorridorValidation& result) const {
    const long n = sample_count_;
    auto& profile = result.clearance_profile;
    profile.reserve(static_cast<std::size_t>(n));
    for (long k = 0; k < n; ++k) profile.push_back(clearanceAt(sampleTime(k)));
    auto value = [&](long k) {
      return profile[static_cast<std::size_t>(((k % n) + n) % n)].clearance;
    };
    // Local minima of the samples: no larger than the previous sample, smaller than the next
    // (a plateau counts once, at its end); the ends of an open reference count one-sided.
    std::vector<long> minima;
    for (long k = 0; k < n; ++k) {
      const bool before = (!closed_ && k == 0) || value(k) <= value(k - 1);
      const bool after = (!closed_ && k == n - 1) || value(k) < value(k + 1);
      if (before && after && n > 1) minima.push_back(k);
    }
    // The smallest sample always counts (a plateau at the minimum has no strict minimum).
    long smallest = 0;
    for (long k = 1; k < n; ++k) {
      if (value(k) < value(smallest)) smallest = k;
    }
    if (std::find(minima.begin(), minima.end(), smallest) == minima.end()) {
      minima.push_back(smallest);
    }
    std::stable_sort(minima.begin(), minima.end(),
                     [&](long a, long b) { return value(a) < value(b); });
    result.clearance_minima_found = minima.size();
    if (minima.size() > CorridorValidation::kMaxClearanceMinima) {
      minima.resize(CorridorValidation::kMaxClearanceMinima);
    }
    for (long k : minima) {
      double lo = sampleTime(k - 1);
      double hi = sampleTime(k + 1);
      if (!closed_) {
        lo = std::max(lo, reference_.startTime());
        hi = std::min(hi, reference_.endTime());
      }
      result.clearance_minima.push_back(
          refineMinimum(lo, hi, profile[static_cast<std::size_t>(k)]));
    }
    std::stable_sort(
        result.clearance_minima.begin(), result.clearance_minima.end(),
        [](const ClearancePoint& a, const ClearancePoint& b) { return a.clearance < b.clearance; });
    const ClearancePoint& minimum = result.clearance_minima.front();
    result.min_clearance = minimum.clearance;
    result.min_clearance_time = minimum.time;
    result.min_clearance_polyhedron = minimum.polyhedron;
    for (const ClearancePoint& point : profile) result.clearance_exact &= point.exact;
    for (const ClearancePoint& point : result.clearance_minima) {
      result.clearance_exact &= point.exact;
    }
    result.below_margin = stretchesBelowMargin(result);
  }

  // Stretches with clearance < margin, located like coverage intervals (by bisection between
  // samples; ends are the last (first) time below the margin).
  std::vector<ClearanceStretch> stretchesBelowMargin(const CorridorValidation& result) const {
    const double margin = settings_.clearance_margin;
    const auto& profile = result.clearance_profile;
    auto below = [&](long k) { return profile[static_cast<std::size_t>(k)].clearance < margin; };
    auto holds = [&](double t) { return clearanceAt(t).clearance < margin; };
    const std::vector<TimeInterval> intervals = intervalsWhere(below, holds);
    // Each stretch's minimum: the smallest refined minimum inside it, else its smallest sample.
    auto within = [&](const TimeInterval& interval, double t) {
      const double lap = reference_.duration();
      return (t >= interval.begin && t <= interval.end) ||
             (closed_ && t + lap >= interval.begin && t + lap <= interval.end);
    };
    std::vector<ClearanceStretch> stretches;
    for (const TimeInterval& interval : intervals) {
      ClearanceStretch stretch;
      stretch.interval = interval;
      stretch.minimum.clearance = std::numeric_limits<double>::infinity();
      for (const ClearancePoint& point : result.clearance_minima) {
        if (within(interval, point.time) && point.clearance < stretch.minimum.clearance) {
          stretch.minimum = point;
        }
      }
      if (!std::isfinite(stretch.minimum.clearance)) {
        for (const ClearancePoint& point : profile) {
          if (within(interval, point.time) && point.clearance < stretch.minimum.clearance) {
            stretch.minimum = point;
          }
        }
      }
      if (!std::isfinite(stretch.minimum.clearance)) stretch.minimum = clearanceAt(interval.begin);
      stretches.push_back(stretch);
    }
    return stretches;
  }

  const Corridor& corridor_;
  const Trajectory& reference_;
  const CorridorValidationSettings& settings_;
  UnionClearanceSettings clearance_settings_{settings_.tolerance};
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
