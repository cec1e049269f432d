// The messages of a flight's bag, byte for byte where the layout is the point.

#include "cmpcc/run/flight_bag.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <string>

#include "cmpcc/geometry/polyhedron.hpp"
#include "support/hex_bytes.hpp"

namespace cmpcc::run {
namespace {

using test::hexBytes;

TEST(FlightBagMessages, PositionCommandIsTheAuthorsLayout) {
  // quadrotor_msgs/PositionCommand: Header, Point position, Vector3 velocity, Vector3
  // acceleration, float64 yaw, float64 yaw_dot, float64[3] kx, float64[3] kv (fixed: no
  // length), uint32 trajectory_id, uint8 trajectory_flag.
  sim::FlightTick tick;
  tick.time = 0.25;
  tick.command_position = Eigen::Vector3d(1.0, 2.0, 3.0);
  tick.command_velocity = Eigen::Vector3d(0.5, 0.0, -1.0);
  tick.command_acceleration = Eigen::Vector3d(0.0, 0.0, 4.0);
  const std::string bytes = positionCommandMessage(tick, 7, 0.0, Eigen::Vector3d(16.0, 16.0, 20.0),
                                                   Eigen::Vector3d(7.0, 7.0, 8.0));
  const std::string expected = hexBytes(
      "07 00 00 00"                 // header.seq 7
      "01 00 00 00 80 b2 e6 0e"     // stamp 1 s + 0.25 s: 1 s, 250000000 ns
      "05 00 00 00 77 6f 72 6c 64"  // frame_id "world"
      "00 00 00 00 00 00 f0 3f"     // position 1
      "00 00 00 00 00 00 00 40"     //          2
      "00 00 00 00 00 00 08 40"     //          3
      "00 00 00 00 00 00 e0 3f"     // velocity 0.5
      "00 00 00 00 00 00 00 00"     //          0
      "00 00 00 00 00 00 f0 bf"     //          -1
      "00 00 00 00 00 00 00 00"     // acceleration 0
      "00 00 00 00 00 00 00 00"     //              0
      "00 00 00 00 00 00 10 40"     //              4
      "00 00 00 00 00 00 00 00"     // yaw 0
      "00 00 00 00 00 00 00 00"     // yaw_dot 0
      "00 00 00 00 00 00 30 40"     // kx 16
      "00 00 00 00 00 00 30 40"     //    16
      "00 00 00 00 00 00 34 40"     //    20
      "00 00 00 00 00 00 1c 40"     // kv 7
      "00 00 00 00 00 00 1c 40"     //    7
      "00 00 00 00 00 00 20 40"     //    8
      "01 00 00 00"                 // trajectory_id 1
      "01");                        // trajectory_flag READY
  EXPECT_EQ(bytes.size(), 162U);    // 21 + 17 x 8 + 4 + 1
  EXPECT_EQ(bytes, expected);
}

TEST(FlightBagMessages, OdometryAndTransformHaveTheirFixedSizes) {
  sim::FlightTick tick;
  tick.time = 2.0;
  // Header 21 + child "base_link" 13 + pose 56 + covariance 288 + twist 48 + covariance 288.
  EXPECT_EQ(odometryMessage(tick, 0).size(), 714U);
  // One transform: length 4 + header 21 + child 13 + translation 24 + rotation 32.
  EXPECT_EQ(transformMessage(tick, 0).size(), 94U);
  // Path of two poses: header 21 + length 4 + 2 x (header 21 + pose 56).
  EXPECT_EQ(pathMessage({Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()}, 0.0, 0.05, 0).size(),
            179U);
}

TEST(FlightBagMessages, CorridorDrawsEachEdgeOfABoxOnce) {
  // The unit cube: 12 edges, 24 points of one LINE_LIST marker.
  Polyhedron::Normals normals(6, 3);
  normals << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  const Eigen::VectorXd offsets = Eigen::VectorXd::Ones(6);
  const std::string bytes = corridorMarkers(Corridor({Polyhedron(normals, offsets)}));
  // markers[1]; header 21; ns "corridor" 12; id, type, action 12; pose 56; scale 24; color 16;
  // lifetime 8; frame_locked 1; points 4 + 24 x 24; colors 4; text 4; mesh_resource 4; 1.
  EXPECT_EQ(bytes.size(), 4U + 21 + 12 + 12 + 56 + 24 + 16 + 8 + 1 + 4 + 24 * 24 + 4 + 4 + 4 + 1);
  EXPECT_EQ(bytes.substr(4 + 21 + 12 + 4, 4), hexBytes("05 00 00 00"));  // LINE_LIST
}

}  // namespace
}  // namespace cmpcc::run
