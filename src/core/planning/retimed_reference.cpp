#include "cmpcc/planning/retimed_reference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/trajectory/interpolation.hpp"

namespace cmpcc::planning {

Trajectory retimedReference(const Trajectory& path, const TimeProfile& profile,
                            double sample_step) {
  if (!(std::isfinite(sample_step) && sample_step > 0.0)) {
    throw std::invalid_argument("retimedReference: sample_step = " +
                                shortestNumberText(sample_step) + ": must be positive and finite");
  }
  if (profile.time.size() < 2 || profile.acceleration.empty()) {
    throw std::invalid_argument("retimedReference: the time profile has " +
                                std::to_string(profile.time.size()) + " nodes (needs >= 2)");
  }
  const double start = profile.time.front();
  const double end = profile.time.back();
  // The step shrinks to divide the duration evenly, so the last sample is the profile's end.
  const int pieces = std::max(1, static_cast<int>(std::ceil((end - start) / sample_step - 1e-9)));
  TrajectorySamples samples;
  samples.times.reserve(static_cast<std::size_t>(pieces) + 1);
  samples.positions.reserve(samples.times.capacity());
  samples.velocities.reserve(samples.times.capacity());
  samples.accelerations.reserve(samples.times.capacity());
  for (int i = 0; i <= pieces; ++i) {
    const double t = i == pieces ? end : start + (end - start) * i / pieces;
    double s = 0.0, rate = 0.0, acceleration = 0.0;
    profile.evaluate(t, s, rate, acceleration);
    const TrajectorySample r = path.evaluate(s);
    samples.times.push_back(t);
    samples.positions.push_back(r.position);
    samples.velocities.push_back(r.velocity * rate);
    samples.accelerations.push_back(r.acceleration * (rate * rate) + r.velocity * acceleration);
  }
  if (path.isClosed()) {
    // The seam: the lap's end is its start (the same path point; the periodic profile's rate and
    // the cell's d2s/dt2 there are the start's up to round-off).
    samples.positions.back() = samples.positions.front();
    samples.velocities.back() = samples.velocities.front();
    samples.accelerations.back() = samples.accelerations.front();
  }
  return fitSamples(samples,
                    path.isClosed() ? TrajectoryTopology::closed : TrajectoryTopology::open);
}

}  // namespace cmpcc::planning
