#include "cmpcc/io/ros_message_encoding.hpp"

#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>

namespace cmpcc::io {
namespace {

// Little-endian whatever the host's byte order.
void appendLittleEndian(std::string& bytes, std::uint64_t value, int size) {
  for (int i = 0; i < size; ++i) bytes.push_back(static_cast<char>((value >> (8 * i)) & 0xffU));
}

std::uint32_t checkedLength(std::size_t length, const char* what) {
  if (length > std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument(std::string("ROS message: ") + what + " of " +
                                std::to_string(length) + " does not fit a uint32 length");
  }
  return static_cast<std::uint32_t>(length);
}

}  // namespace

void RosMessageEncoder::uint8(std::uint8_t value) { bytes_.push_back(static_cast<char>(value)); }

void RosMessageEncoder::int32(std::int32_t value) {
  appendLittleEndian(bytes_, static_cast<std::uint32_t>(value), 4);
}

void RosMessageEncoder::uint32(std::uint32_t value) { appendLittleEndian(bytes_, value, 4); }

void RosMessageEncoder::uint64(std::uint64_t value) { appendLittleEndian(bytes_, value, 8); }

void RosMessageEncoder::float32(float value) {
  std::uint32_t bits = 0;
  static_assert(sizeof bits == sizeof value, "IEEE 754 single");
  std::memcpy(&bits, &value, sizeof bits);
  appendLittleEndian(bytes_, bits, 4);
}

void RosMessageEncoder::float64(double value) {
  std::uint64_t bits = 0;
  static_assert(sizeof bits == sizeof value, "IEEE 754 double");
  std::memcpy(&bits, &value, sizeof bits);
  appendLittleEndian(bytes_, bits, 8);
}

void RosMessageEncoder::time(RosTime value) {
  uint32(value.sec);
  uint32(value.nsec);
}

void RosMessageEncoder::string(const std::string& value) {
  uint32(checkedLength(value.size(), "a string"));
  bytes_ += value;
}

void RosMessageEncoder::arrayLength(std::size_t count) { uint32(checkedLength(count, "an array")); }

void RosMessageEncoder::header(std::uint32_t seq, RosTime stamp, const std::string& frame_id) {
  uint32(seq);
  time(stamp);
  string(frame_id);
}

void RosMessageEncoder::vector3(const Eigen::Vector3d& value) {
  float64(value.x());
  float64(value.y());
  float64(value.z());
}

void RosMessageEncoder::quaternion(const Eigen::Quaterniond& value) {
  float64(value.x());
  float64(value.y());
  float64(value.z());
  float64(value.w());
}

void RosMessageEncoder::pose(const Eigen::Vector3d& position,
                             const Eigen::Quaterniond& orientation) {
  vector3(position);
  quaternion(orientation);
}

std::string RosMessageEncoder::take() {
  std::string bytes = std::move(bytes_);
  bytes_.clear();
  return bytes;
}

}  // namespace cmpcc::io
