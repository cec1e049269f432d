#pragma once
/// @file
/// A ROS 1 time stamp (what a `time` field and a bag's record times hold).

#include <cstdint>

namespace cmpcc::io {

/// Seconds and nanoseconds, serialized as two little-endian uint32 (seconds first).
struct RosTime {
  std::uint32_t sec = 0;
  std::uint32_t nsec = 0;  ///< < 1e9

  /// `seconds` (finite, in [0, 2^32)) rounded to the nearest nanosecond. Throws
  /// std::invalid_argument otherwise.
  static RosTime fromSeconds(double seconds);
  /// The same time in nanoseconds.
  std::uint64_t nanoseconds() const {
    return static_cast<std::uint64_t>(sec) * 1000000000ULL + nsec;
  }
};

inline bool operator<(RosTime a, RosTime b) { return a.nanoseconds() < b.nanoseconds(); }
inline bool operator==(RosTime a, RosTime b) { return a.sec == b.sec && a.nsec == b.nsec; }

}  // namespace cmpcc::io
