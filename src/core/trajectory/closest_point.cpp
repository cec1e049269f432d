#include "cmpcc/trajectory/closest_point.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace cmpcc {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

using S = ProjectionSettings;

// The global table has max(global_samples_per_segment, length / global_sample_spacing) samples
// per piece: both are bounded so that it stays small for any reference.
constexpr SettingField<S> kFields[] = {
    realSetting<S>("window_half_width", &S::window_half_width, "s", closedRange(1e-3, 100.0),
                   "Half-width of the local search window around the previous t: wider "
                   "survives more missed steps, narrower is less likely to jump to a nearby "
                   "branch of the track."),
    integerSetting<S>("window_samples", &S::window_samples, closedRange(3, 10000),
                      "Samples over the whole window: enough that every local minimum of the "
                      "distance has one in its basin."),
    realSetting<S>("ridge_tolerance", &S::ridge_tolerance, "m", closedRange(0.0, 10.0),
                   "Forward ridge crossing: the walk goes on over a rise of at most this when "
                   "the distance then drops below the minimum found; 0 disables."),
    realSetting<S>("time_tolerance", &S::time_tolerance, "s", closedRange(1e-12, 1.0),
                   "Refinement stops when a Newton or bisection step moves t by less than "
                   "this."),
    integerSetting<S>("max_refinement_iterations", &S::max_refinement_iterations,
                      closedRange(1, 1000),
                      "Cap on refinement iterations (each one trajectory evaluation)."),
    realSetting<S>("lost_distance", &S::lost_distance, "m", closedRange(1e-3, 1e6),
                   "A window result farther than this from the position is distrusted and a "
                   "global search is run; a very large value disables the global search."),
    realSetting<S>("global_acceptance_ratio", &S::global_acceptance_ratio, "",
                   openBelowRange(0.0, 1.0),
                   "The global result replaces the distrusted window result only when its "
                   "distance is at most this fraction of the window's."),
    realSetting<S>("global_sample_spacing", &S::global_sample_spacing, "s", closedRange(1e-3, 10.0),
                   "Spacing of the coarse sample table of the global search."),
    integerSetting<S>("global_samples_per_segment", &S::global_samples_per_segment,
                      closedRange(1, 1000),
                      "Least samples per piece in the global table, so that short pieces are "
                      "not skipped."),
};

}  // namespace

SettingFields<ProjectionSettings> projectionSettingFields() {
  return {kFields, sizeof(kFields) / sizeof(kFields[0])};
}

void ProjectionSettings::validate() const {
  checkSettingFields(projectionSettingFields(), *this, "ProjectionSettings.");
}

ClosestPointProjector::ClosestPointProjector(const Trajectory& trajectory,
                                             ProjectionSettings settings)
    : trajectory_(trajectory), settings_(settings) {
  settings_.validate();
  const std::vector<double>& breakpoints = trajectory_.breakpoints();
  std::size_t total = 0;
  std::vector<std::size_t> counts(trajectory_.segmentCount());
  for (std::size_t k = 0; k < counts.size(); ++k) {
    const double length = breakpoints[k + 1] - breakpoints[k];
    const double wanted = std::ceil(length / settings_.global_sample_spacing);
    // Caps the table at 2^20 samples per piece for absurdly long pieces.
    counts[k] =
        std::max<std::size_t>(static_cast<std::size_t>(settings_.global_samples_per_segment),
                              static_cast<std::size_t>(std::min(wanted, 1048576.0)));
    total += counts[k];
  }
  const bool closed = trajectory_.isClosed();
  // A lap's end is its start; an open trajectory keeps its end point as the last sample.
  table_times_.reserve(total + (closed ? 0 : 1));
  for (std::size_t k = 0; k < counts.size(); ++k) {
    const double length = breakpoints[k + 1] - breakpoints[k];
    for (std::size_t j = 0; j < counts[k]; ++j) {
      table_times_.push_back(breakpoints[k] +
                             length * static_cast<double>(j) / static_cast<double>(counts[k]));
    }
  }
  if (!closed) table_times_.push_back(trajectory_.endTime());
  table_positions_.reserve(table_times_.size());
  for (double t : table_times_) table_positions_.push_back(trajectory_.position(t));
}

double ClosestPointProjector::squaredDistance(const Eigen::Vector3d& position, double t) const {
  return (trajectory_.position(t) - position).squaredNorm();
}

Projection ClosestPointProjector::refine(const Eigen::Vector3d& position, double lower,
                                         double start, double upper) const {
  // Safeguarded Newton on g(t) = (p(t) - x) . p'(t), half of d/dt |p - x|^2: the sign of g
  // shrinks the bracket, a Newton step that leaves it (or has non-positive curvature) is replaced
  // by bisection. The best point evaluated is returned, so the result is never worse than the
  // starting sample (which is evaluated first).
  double a = lower;
  double b = upper;
  double t = start;
  double best_t = start;
  double best_f = kInfinity;
  for (int iteration = 0; iteration < settings_.max_refinement_iterations; ++iteration) {
    const TrajectorySample sample = trajectory_.evaluate(t);
    const Eigen::Vector3d offset = sample.position - position;
    const double f = offset.squaredNorm();
    // On ties the later iterate wins: it is the more refined one (near the minimum f is flat
    // to rounding over ~sqrt(eps) of t, while the Newton iterate is accurate far below that).
    if (f <= best_f) {
      best_f = f;
      best_t = t;
    }
    const double g = offset.dot(sample.velocity);
    const double curvature = sample.velocity.squaredNorm() + offset.dot(sample.acceleration);
    if (g > 0.0) {
      b = t;
    } else if (g < 0.0) {
      a = t;
    } else {
      break;
    }
    double next = curvature > 0.0 ? t - g / curvature : std::numeric_limits<double>::quiet_NaN();
    if (!(next > a && next < b)) next = 0.5 * (a + b);
    const bool converged = std::abs(next - t) <= settings_.time_tolerance;
    t = next;
    if (converged || b - a <= settings_.time_tolerance) {
      const double last = squaredDistance(position, t);
      if (last <= best_f) {
        best_f = last;
        best_t = t;
      }
      break;
    }
  }
  Projection result;
  result.t = best_t;
  result.distance = std::sqrt(best_f);
  return result;
}

Projection ClosestPointProjector::projectWindow(const Eigen::Vector3d& position,
                                                double previous_t) const {
  const bool closed = trajectory_.isClosed();
  const double center =
      std::isfinite(previous_t) ? trajectory_.normalizeTime(previous_t) : trajectory_.startTime();
  // A window wider than the lap would see the same point twice.
  const double half = closed ? std::min(settings_.window_half_width, 0.5 * trajectory_.duration())
                             : settings_.window_half_width;
  double lower = center - half;
  double upper = center + half;
  if (!closed) {
    lower = std::max(lower, trajectory_.startTime());
    upper = std::min(upper, trajectory_.endTime());
  }
  const int last = settings_.window_samples - 1;
  const double step = (upper - lower) / last;
  auto sampleTime = [&](int k) { return k == last ? upper : lower + step * k; };

  int index = static_cast<int>(std::lround((center - lower) / step));
  index = std::min(std::max(index, 0), last);
  double f = squaredDistance(position, sampleTime(index));
  // Walk downhill from the sample nearest the previous t; once a direction is taken the
  // sample behind is higher, so only the one ahead needs evaluating.
  const double f_left = index > 0 ? squaredDistance(position, sampleTime(index - 1)) : kInfinity;
  const double f_right =
      index < last ? squaredDistance(position, sampleTime(index + 1)) : kInfinity;
  int direction = 0;
  if (f_right < f && f_right <= f_left) {
    direction = 1;
    f = f_right;
  } else if (f_left < f) {
    direction = -1;
    f = f_left;
  }
  if (direction != 0) {
    index += direction;
    while (index + direction >= 0 && index + direction <= last) {
      const double ahead = squaredDistance(position, sampleTime(index + direction));
      if (!(ahead < f)) break;
      f = ahead;
      index += direction;
    }
  }
  if (settings_.ridge_tolerance > 0.0) {
    // On towards larger t while the distance stays within ridge_tolerance of the minimum so
    // far; a lower sample becomes the minimum.
    double minimum_distance = std::sqrt(f);
    for (int ahead = index + 1; ahead <= last; ++ahead) {
      const double f_ahead = squaredDistance(position, sampleTime(ahead));
      if (f_ahead < f) {
        index = ahead;
        f = f_ahead;
        minimum_distance = std::sqrt(f);
      } else if (std::sqrt(f_ahead) > minimum_distance + settings_.ridge_tolerance) {
        break;
      }
    }
  }
  const double bracket_lower = sampleTime(std::max(index - 1, 0));
  const double bracket_upper = sampleTime(std::min(index + 1, last));
  Projection result = refine(position, bracket_lower, sampleTime(index), bracket_upper);

  const double edge_slack = 2.0 * settings_.time_tolerance;
  const bool lower_is_edge = closed || lower > trajectory_.startTime();
  const bool upper_is_edge = closed || upper < trajectory_.endTime();
  result.at_window_edge = (lower_is_edge && result.t - lower <= edge_slack) ||
                          (upper_is_edge && upper - result.t <= edge_slack);
  result.t = trajectory_.normalizeTime(result.t);
  return result;
}

Projection ClosestPointProjector::projectGlobal(const Eigen::Vector3d& position) const {
  constexpr std::size_t kCandidates = 4;
  std::array<std::pair<double, std::size_t>, kCandidates> best;
  best.fill({kInfinity, 0});
  std::size_t found = 0;

  const bool closed = trajectory_.isClosed();
  const std::size_t n = table_times_.size();
  auto f = [&](std::size_t i) { return (table_positions_[i] - position).squaredNorm(); };
  double f_previous = closed ? f(n - 1) : kInfinity;
  double f_here = f(0);
  for (std::size_t i = 0; i < n; ++i) {
    const double f_next = i + 1 < n ? f(i + 1) : (closed ? f(0) : kInfinity);
    if (f_here <= f_previous && f_here <= f_next) {
      // Insert into the short list, kept sorted by sampled distance (earlier index on ties).
      std::size_t slot = std::min(found, kCandidates);
      while (slot > 0 && best[slot - 1].first > f_here) {
        if (slot < kCandidates) best[slot] = best[slot - 1];
        --slot;
      }
      if (slot < kCandidates) best[slot] = {f_here, i};
      found = std::min(found + 1, kCandidates);
    }
    f_previous = f_here;
    f_here = f_next;
  }

  Projection result;
  result.distance = kInfinity;
  result.t = trajectory_.startTime();
  const double lap = trajectory_.duration();
  for (std::size_t c = 0; c < found; ++c) {
    const std::size_t i = best[c].second;
    const double lower =
        i > 0 ? table_times_[i - 1] : (closed ? table_times_[n - 1] - lap : table_times_[0]);
    const double upper =
        i + 1 < n ? table_times_[i + 1] : (closed ? trajectory_.endTime() : table_times_[n - 1]);
    const Projection candidate = refine(position, lower, table_times_[i], upper);
    if (candidate.distance < result.distance) result = candidate;
  }
  result.t = trajectory_.normalizeTime(result.t);
  result.used_global_search = true;
  return result;
}

Projection ClosestPointProjector::project(const Eigen::Vector3d& position,
                                          double previous_t) const {
  if (!std::isfinite(previous_t)) return projectGlobal(position);
  const Projection window = projectWindow(position, previous_t);
  if (window.distance > settings_.lost_distance) {
    const Projection global = projectGlobal(position);
    if (global.distance <= settings_.global_acceptance_ratio * window.distance) return global;
  }
  return window;
}

}  // namespace cmpcc
