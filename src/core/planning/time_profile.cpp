#include "cmpcc/planning/time_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace cmpcc::planning {

void TimeProfileSettings::validate() const {
  const auto positive = [](const char* field, double value) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      std::ostringstream message;
      message << "TimeProfileSettings." << field << " = " << value
              << ": must be positive and finite";
      throw std::invalid_argument(message.str());
    }
  };
  positive("max_speed", max_speed);
  positive("max_acceleration", max_acceleration);
  positive("parameter_step", parameter_step);
}

void TimeProfile::evaluate(double t, double& s, double& rate_at, double& acceleration_at) const {
  t = std::clamp(t, time.front(), time.back());
  const std::size_t upper =
      static_cast<std::size_t>(std::upper_bound(time.begin(), time.end(), t) - time.begin());
  const std::size_t cell = std::min(upper == 0 ? 0 : upper - 1, acceleration.size() - 1);
  const double local = t - time[cell];
  acceleration_at = acceleration[cell];
  rate_at = rate[cell] + acceleration_at * local;
  s = parameter[cell] + rate[cell] * local + 0.5 * acceleration_at * local * local;
}

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Path derivatives r'(s), r''(s) at the nodes, and the bounds they put on u = d2s/dt2 for a
/// given x = (ds/dt)^2: per axis -a <= r''_j x + r'_j u <= a.
struct Node {
  Eigen::Vector3d first;
  Eigen::Vector3d second;
  double x_limit = kInfinity;  // the speed limit and the axes with r'_j = 0
};

void rateBounds(const Node& node, double x, double limit, double& lower, double& upper) {
  lower = -kInfinity;
  upper = kInfinity;
  for (int j = 0; j < 3; ++j) {
    if (std::abs(node.first(j)) < 1e-12) continue;
    const double a = (-limit - node.second(j) * x) / node.first(j);
    const double b = (limit - node.second(j) * x) / node.first(j);
    lower = std::max(lower, std::min(a, b));
    upper = std::min(upper, std::max(a, b));
  }
}

/// Largest x in [0, cap] with a non-empty u interval (bisection; the set is an interval from 0).
double feasibleLimit(const Node& node, double cap, double limit) {
  double lower, upper;
  rateBounds(node, cap, limit, lower, upper);
  if (lower <= upper) return cap;
  double good = 0.0, bad = cap;
  for (int i = 0; i < 60; ++i) {
    const double middle = 0.5 * (good + bad);
    rateBounds(node, middle, limit, lower, upper);
    (lower <= upper ? good : bad) = middle;
  }
  return good;
}

}  // namespace

TimeProfile optimizeTimeProfile(const Trajectory& reference, const TimeProfileSettings& settings) {
  settings.validate();
  const double length = reference.duration();
  const int cells = std::max(2, static_cast<int>(std::ceil(length / settings.parameter_step)));
  const double ds = length / cells;
  const bool closed = reference.isClosed();
  std::vector<Node> nodes(static_cast<std::size_t>(cells) + 1);
  std::vector<double> x_max(nodes.size());
  for (int k = 0; k <= cells; ++k) {
    const TrajectorySample sample = reference.evaluate(reference.startTime() + k * ds);
    Node& node = nodes[static_cast<std::size_t>(k)];
    node.first = sample.velocity;
    node.second = sample.acceleration;
    const double speed = node.first.cwiseAbs().maxCoeff();
    node.x_limit = speed > 1e-12 ? std::pow(settings.max_speed / speed, 2) : 1e6;
    for (int j = 0; j < 3; ++j) {
      if (std::abs(node.first(j)) < 1e-12 && std::abs(node.second(j)) > 1e-12) {
        node.x_limit = std::min(node.x_limit, settings.max_acceleration / std::abs(node.second(j)));
      }
    }
    x_max[static_cast<std::size_t>(k)] =
        feasibleLimit(node, node.x_limit, settings.max_acceleration);
  }
  const std::size_t last = nodes.size() - 1;
  // Bounds on the d2s/dt2 u of cell k from x = x_k: the limit at node k, and at its far node,
  // where x = x_k + 2 u ds: per axis |r''_j (x_k + 2 u ds) + r'_j u| <= a. Without the far node
  // the ends of a rest-to-rest reference (r' = r'' = 0 there) would allow any u.
  const auto cellBounds = [&](std::size_t k, double x_k, double& lower, double& upper) {
    rateBounds(nodes[k], x_k, settings.max_acceleration, lower, upper);
    const Node& far = nodes[k + 1];
    for (int j = 0; j < 3; ++j) {
      const double slope = 2.0 * ds * far.second(j) + far.first(j);
      if (std::abs(slope) < 1e-15) continue;
      const double a = (-settings.max_acceleration - far.second(j) * x_k) / slope;
      const double b = (settings.max_acceleration - far.second(j) * x_k) / slope;
      lower = std::max(lower, std::min(a, b));
      upper = std::min(upper, std::max(a, b));
    }
  };
  if (!closed) x_max.front() = x_max.back() = 0.0;
  // Backward pass: the largest x_k from which x_{k+1} (backward-reachable) can be reached with
  // the hardest allowed braking: x_k + 2 u_min(x_k) ds <= x_{k+1}.
  std::vector<double> backward = x_max;
  const int laps = closed ? 2 : 1;
  for (int lap = 0; lap < laps; ++lap) {
    for (std::size_t k = last; k-- > 0;) {
      const auto reaches = [&](double x) {
        double lower, upper;
        cellBounds(k, x, lower, upper);
        return lower <= upper && x + 2.0 * lower * ds <= backward[k + 1] + 1e-12;
      };
      if (!reaches(backward[k])) {
        double good = 0.0, bad = backward[k];
        for (int i = 0; i < 60; ++i) {
          const double middle = 0.5 * (good + bad);
          (reaches(middle) ? good : bad) = middle;
        }
        backward[k] = good;
      }
    }
    if (closed) backward[last] = backward[0] = std::min(backward[0], backward[last]);
  }
  // Forward pass: accelerate as hard as allowed without leaving the backward-reachable set.
  std::vector<double> x(nodes.size(), 0.0);
  std::vector<double> u(static_cast<std::size_t>(cells), 0.0);
  x[0] = closed ? backward[0] : 0.0;
  for (int lap = 0; lap < laps; ++lap) {
    for (std::size_t k = 0; k < last; ++k) {
      double lower, upper;
      cellBounds(k, x[k], lower, upper);
      const double next = std::max(0.0, std::min(backward[k + 1], x[k] + 2.0 * upper * ds));
      u[k] = (next - x[k]) / (2.0 * ds);
      x[k + 1] = next;
    }
    if (closed) x[0] = x[last] = std::min(x[0], x[last]);
  }
  TimeProfile profile;
  profile.time.push_back(0.0);
  for (std::size_t k = 0; k <= last; ++k) {
    profile.parameter.push_back(reference.startTime() + static_cast<double>(k) * ds);
    profile.rate.push_back(std::sqrt(std::max(0.0, x[k])));
  }
  for (std::size_t k = 0; k < last; ++k) {
    const double rates = profile.rate[k] + profile.rate[k + 1];
    // Constant d2s/dt2 on the cell: dt = 2 ds / (rate_k + rate_{k+1}).
    const double dt =
        rates > 0.0 ? 2.0 * ds / rates : std::sqrt(2.0 * ds / std::max(std::abs(u[k]), 1e-12));
    profile.time.push_back(profile.time.back() + dt);
    profile.acceleration.push_back((profile.rate[k + 1] - profile.rate[k]) / dt);
  }
  return profile;
}

}  // namespace cmpcc::planning
