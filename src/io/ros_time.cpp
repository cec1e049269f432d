#include "cmpcc/io/ros_time.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "cmpcc/core/number_text.hpp"

namespace cmpcc::io {

RosTime RosTime::fromSeconds(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0 || seconds >= 4294967296.0) {
    throw std::invalid_argument("ROS time: " + shortestNumberText(seconds) +
                                " s is not in [0, 2^32) s");
  }
  double whole = std::floor(seconds);
  double nanoseconds = std::round((seconds - whole) * 1e9);
  if (nanoseconds >= 1e9) {
    whole += 1.0;
    nanoseconds -= 1e9;
  }
  if (whole >= 4294967296.0) throw std::invalid_argument("ROS time: past 2^32 s");
  RosTime time;
  time.sec = static_cast<std::uint32_t>(whole);
  time.nsec = static_cast<std::uint32_t>(nanoseconds);
  return time;
}

}  // namespace cmpcc::io
