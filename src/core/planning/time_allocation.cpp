#include "cmpcc/planning/time_allocation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace cmpcc::planning {

double GuessTiming::arcAt(double t) const {
  if (t <= time.front()) return arc.front();
  if (t >= time.back()) return arc.back();
  const std::size_t upper =
      static_cast<std::size_t>(std::upper_bound(time.begin(), time.end(), t) - time.begin());
  const std::size_t lower = upper - 1;
  const double fraction = (t - time[lower]) / (time[upper] - time[lower]);
  return arc[lower] + fraction * (arc[upper] - arc[lower]);
}

GuessTiming guessTiming(const TaughtPolyline& path, double speed, double acceleration,
                        double sample_step) {
  const auto check = [](const char* field, double value) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      std::ostringstream message;
      message << "guessTiming: " << field << " = " << value << ": must be positive and finite";
      throw std::invalid_argument(message.str());
    }
  };
  check("speed", speed);
  check("acceleration", acceleration);
  check("sample_step", sample_step);
  GuessTiming timing;
  timing.arc = path.sampleArcs(sample_step);
  const std::size_t count = timing.arc.size();
  std::vector<double> limit(count, speed);
  // Corner limits at the vertices (sampleArcs includes every vertex arc exactly).
  const std::vector<double>& vertex_arc = path.vertexArc();
  const std::size_t vertices = path.vertices().size();
  for (std::size_t v = 0; v < vertices; ++v) {
    if (!path.closed() && (v == 0 || v + 1 == vertices)) continue;
    const double s = vertex_arc[v];
    const Eigen::Vector3d incoming = path.direction(v == 0 ? path.length() - 1e-9 : s - 1e-9);
    const Eigen::Vector3d outgoing = path.direction(s + 1e-9);
    const double cosine = std::clamp(incoming.dot(outgoing), -1.0, 1.0);
    const double corner = speed * std::max(0.15, 0.5 * (1.0 + cosine));
    const std::size_t index = static_cast<std::size_t>(
        std::lower_bound(timing.arc.begin(), timing.arc.end(), s - 1e-12) - timing.arc.begin());
    limit[std::min(index, count - 1)] = std::min(limit[std::min(index, count - 1)], corner);
    if (v == 0) limit[count - 1] = std::min(limit[count - 1], corner);
  }
  if (!path.closed()) {
    limit.front() = 0.0;
    limit.back() = 0.0;
  }
  std::vector<double> v = limit;
  // Forward and backward passes: v_{j+1}^2 <= v_j^2 + 2 a ds. A closed path wraps (its last
  // sample is its first), twice round so the wrap settles.
  const int laps = path.closed() ? 2 : 1;
  for (int lap = 0; lap < laps; ++lap) {
    for (std::size_t j = 0; j + 1 < count; ++j) {
      const double ds = timing.arc[j + 1] - timing.arc[j];
      v[j + 1] = std::min(v[j + 1], std::sqrt(v[j] * v[j] + 2.0 * acceleration * ds));
    }
    if (path.closed()) v.front() = v.back() = std::min(v.front(), v.back());
  }
  for (int lap = 0; lap < laps; ++lap) {
    for (std::size_t j = count - 1; j > 0; --j) {
      const double ds = timing.arc[j] - timing.arc[j - 1];
      v[j - 1] = std::min(v[j - 1], std::sqrt(v[j] * v[j] + 2.0 * acceleration * ds));
    }
    if (path.closed()) v.front() = v.back() = std::min(v.front(), v.back());
  }
  timing.time.assign(count, 0.0);
  for (std::size_t j = 0; j + 1 < count; ++j) {
    const double ds = timing.arc[j + 1] - timing.arc[j];
    // Constant acceleration between samples: dt = 2 ds / (v_j + v_{j+1}).
    timing.time[j + 1] = timing.time[j] + 2.0 * ds / (v[j] + v[j + 1]);
  }
  return timing;
}

}  // namespace cmpcc::planning
