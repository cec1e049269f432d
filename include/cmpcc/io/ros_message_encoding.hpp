#pragma once
/// @file
/// ROS 1 message serialization: each field in definition order, little-endian, no padding; a
/// string and a variable-length array are preceded by their length (uint32), a fixed-length
/// array (float64[3]) is not; a time is two uint32 (RosTime). Also the std_msgs and
/// geometry_msgs field groups the bags of a flight are made of.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <string>

#include "cmpcc/io/ros_time.hpp"

namespace cmpcc::io {

/// Appends fields to a message's bytes.
class RosMessageEncoder {
 public:
  void uint8(std::uint8_t value);
  void int32(std::int32_t value);
  void uint32(std::uint32_t value);
  void uint64(std::uint64_t value);
  void float32(float value);
  void float64(double value);
  /// sec then nsec, as uint32.
  void time(RosTime value);
  /// Length (uint32) then the bytes, no terminator. Throws std::invalid_argument when longer
  /// than 2^32 - 1 bytes.
  void string(const std::string& value);
  /// The length (uint32) that precedes the elements of a variable-length array T[]. Throws
  /// std::invalid_argument when it does not fit.
  void arrayLength(std::size_t count);

  /// std_msgs/Header: uint32 seq, time stamp, string frame_id.
  void header(std::uint32_t seq, RosTime stamp, const std::string& frame_id);
  /// geometry_msgs/Point or geometry_msgs/Vector3: float64 x, y, z.
  void vector3(const Eigen::Vector3d& value);
  /// geometry_msgs/Quaternion: float64 x, y, z, w.
  void quaternion(const Eigen::Quaterniond& value);
  /// geometry_msgs/Pose: Point position, Quaternion orientation.
  void pose(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation);

  const std::string& bytes() const { return bytes_; }
  /// Moves the bytes out; the encoder is empty afterwards.
  std::string take();

 private:
  std::string bytes_;
};

}  // namespace cmpcc::io
