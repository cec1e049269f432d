#include "cmpcc/node/path_reference.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/trajectory/interpolation.hpp"

namespace cmpcc::node {

namespace {

// Poses closer in time than this make the spline's pieces ill-conditioned (a cubic over 0.1 ms
// between points centimetres apart asks for accelerations of 1e6 m/s^2).
constexpr double kMinInterval = 1e-4;
// A path whose last pose is within this of its first is a lap.
constexpr double kClosedTolerance = 1e-6;

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("reference path: " + what);
}

std::string number(double value) { return shortestNumberText(value); }

}  // namespace

Trajectory referenceFromPath(const StampedPath& path) {
  const std::size_t count = path.times.size();
  if (count != path.positions.size()) {
    fail(std::to_string(count) + " stamps but " + std::to_string(path.positions.size()) +
         " positions");
  }
  if (count < 4) fail(std::to_string(count) + " poses, at least 4 needed (a cubic spline)");
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(path.times[i])) fail("pose " + std::to_string(i) + ": stamp is not finite");
    if (!path.positions[i].allFinite()) {
      fail("pose " + std::to_string(i) + ": position is not finite");
    }
    if (i > 0 && !(path.times[i] - path.times[i - 1] >= kMinInterval)) {
      fail("pose " + std::to_string(i) + ": stamp " + number(path.times[i]) +
           " s is not at least 1e-4 s after the previous one (" + number(path.times[i - 1]) +
           " s); stamps must increase");
    }
  }
  TrajectorySamples samples;
  samples.times.reserve(count);
  const double origin = path.times.front();
  for (double time : path.times) samples.times.push_back(time - origin);
  samples.positions = path.positions;
  const bool closed = (path.positions.back() - path.positions.front()).lpNorm<Eigen::Infinity>() <=
                          kClosedTolerance &&
                      count >= 5;
  if (closed) samples.positions.back() = samples.positions.front();
  return fitSamples(samples, closed ? TrajectoryTopology::closed : TrajectoryTopology::open);
}

}  // namespace cmpcc::node
