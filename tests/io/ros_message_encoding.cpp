// ROS 1 serialization against bytes worked out by hand from the message definitions.

#include "cmpcc/io/ros_message_encoding.hpp"
#include "support/hex_bytes.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <stdexcept>
#include <string>

namespace cmpcc::io {
namespace {

using test::hexBytes;

TEST(RosMessageEncoder, PrimitivesAreLittleEndianWithoutPadding) {
  RosMessageEncoder encoder;
  encoder.uint8(0xab);
  encoder.int32(-2);
  encoder.uint32(0x01020304);
  encoder.uint64(0x0102030405060708ULL);
  encoder.float32(1.0F);
  encoder.float64(-2.5);
  EXPECT_EQ(encoder.bytes(), hexBytes("ab"
                                      "fe ff ff ff"
                                      "04 03 02 01"
                                      "08 07 06 05 04 03 02 01"
                                      "00 00 80 3f"                 // 1.0f
                                      "00 00 00 00 00 00 04 c0"));  // -2.5
}

TEST(RosMessageEncoder, StringsAndArraysHaveAUint32LengthAndTimeIsTwoUint32) {
  RosMessageEncoder encoder;
  encoder.string("world");
  encoder.string("");
  encoder.arrayLength(3);
  encoder.time(RosTime{2, 500000000});
  EXPECT_EQ(encoder.bytes(), hexBytes("05 00 00 00 77 6f 72 6c 64"  // "world", no terminator
                                      "00 00 00 00"
                                      "03 00 00 00"
                                      "02 00 00 00 00 65 cd 1d"));  // 2 s, 5e8 ns
  const std::string bytes = encoder.take();
  EXPECT_EQ(bytes.size(), 25U);
  EXPECT_TRUE(encoder.bytes().empty());
}

TEST(RosMessageEncoder, HeaderAndPoseAreTheStdAndGeometryMessages) {
  RosMessageEncoder encoder;
  encoder.header(7, RosTime{1, 0}, "w");
  encoder.pose(Eigen::Vector3d(1.0, 2.0, 3.0), Eigen::Quaterniond(0.5, -0.5, 0.5, -0.5));
  EXPECT_EQ(encoder.bytes(), hexBytes("07 00 00 00"                 // seq
                                      "01 00 00 00 00 00 00 00"     // stamp
                                      "01 00 00 00 77"              // frame_id "w"
                                      "00 00 00 00 00 00 f0 3f"     // x 1
                                      "00 00 00 00 00 00 00 40"     // y 2
                                      "00 00 00 00 00 00 08 40"     // z 3
                                      "00 00 00 00 00 00 e0 bf"     // qx -0.5
                                      "00 00 00 00 00 00 e0 3f"     // qy 0.5
                                      "00 00 00 00 00 00 e0 bf"     // qz -0.5
                                      "00 00 00 00 00 00 e0 3f"));  // qw 0.5
}

TEST(RosTime, SecondsRoundToTheNanosecondAndCarry) {
  EXPECT_EQ(RosTime::fromSeconds(1.25), (RosTime{1, 250000000}));
  EXPECT_EQ(RosTime::fromSeconds(0.9999999999), (RosTime{1, 0}));
  EXPECT_EQ(RosTime::fromSeconds(1.0 + 0.07), (RosTime{1, 70000000}));
  EXPECT_EQ(RosTime::fromSeconds(0.0), (RosTime{0, 0}));
  EXPECT_EQ((RosTime{3, 5}).nanoseconds(), 3000000005ULL);
  EXPECT_THROW(RosTime::fromSeconds(-1e-3), std::invalid_argument);
  EXPECT_THROW(RosTime::fromSeconds(4294967296.0), std::invalid_argument);
  EXPECT_THROW(RosTime::fromSeconds(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace cmpcc::io
