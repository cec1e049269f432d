#pragma once
/// @file
/// A flight as a ROS 1 bag (`cmpcc fly --bag`, docs/run-output.md "The bag"): the topics the
/// authors' ROS stack publishes, so that the flight can be replayed in rviz or read by ROS tools.
/// Written with io::RosbagWriter, no ROS needed. Stamps are the flight clock plus
/// kFlightBagEpoch; the same flight gives the same bytes.
///
///   /corridor      visualization_msgs/MarkerArray  once, at the start (latched)
///   /refer_path    nav_msgs/Path                   once, at the start (latched)
///   /odom          nav_msgs/Odometry               every command tick
///   /tf            tf2_msgs/TFMessage              every command tick (world -> base_link)
///   /position_cmd  quadrotor_msgs/PositionCommand  every command tick
///   /predict_path  nav_msgs/Path                   every kept plan (FlightLog::plans)

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/io/ros_time.hpp"
#include "cmpcc/sim/flight_run.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::run {

/// Flight time 0 in the bag (s of ROS time): a fixed positive epoch, so that no stamp is zero
/// (ROS reads time 0 as "unset") and every run of a flight has the same stamps.
constexpr double kFlightBagEpoch = 1.0;
/// The frames: the world (every header's frame_id) and the vehicle's body.
constexpr char kWorldFrame[] = "world";
constexpr char kBodyFrame[] = "base_link";
/// Sample spacing of /refer_path (s of reference time).
constexpr double kReferencePathStep = 0.05;

/// What a flight's bag is made of.
struct FlightBagInput {
  const Trajectory* reference = nullptr;  ///< what was flown (/refer_path)
  const Corridor* corridor = nullptr;     ///< its corridor (/corridor)
  const sim::FlightLog* log = nullptr;
  /// Stage spacing of the plans (s): MpcSettings::dt.
  double plan_dt = 0.05;
  /// The flight controller's gains, sent in each position command as kx and kv.
  Eigen::Vector3d position_gain = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_gain = Eigen::Vector3d::Zero();
};

/// The bag time of flight time `time` (s >= 0).
io::RosTime flightBagTime(double time);

/// Writes the bag to `out` (binary, seekable). Throws std::invalid_argument on missing inputs,
/// std::runtime_error when the stream fails.
void writeFlightBag(std::ostream& out, const FlightBagInput& input);
/// Writes the bag to `path` whole or not at all (io::writeFileAtomically). Throws
/// std::runtime_error naming the file.
void writeFlightBagFile(const std::filesystem::path& path, const FlightBagInput& input);

/// The messages, serialized (ROS 1): one per topic, `seq` the header's sequence number.
/// nav_msgs/Odometry of a tick: pose (position, attitude) in world, twist.linear the velocity in
/// world as the authors' simulator gives it, twist.angular and both covariances zero.
std::string odometryMessage(const sim::FlightTick& tick, std::uint32_t seq);
/// tf2_msgs/TFMessage of a tick: one transform world -> base_link.
std::string transformMessage(const sim::FlightTick& tick, std::uint32_t seq);
/// quadrotor_msgs/PositionCommand of a tick: the command's position, velocity and acceleration,
/// yaw `yaw` and yaw_dot 0, kx and kv the gains, trajectory_id 1, trajectory_flag
/// TRAJECTORY_STATUS_READY (1).
std::string positionCommandMessage(const sim::FlightTick& tick, std::uint32_t seq, double yaw,
                                   const Eigen::Vector3d& kx, const Eigen::Vector3d& kv);
/// nav_msgs/Path stamped `time` (s of flight time): one pose per point, point k stamped
/// time + k * step, orientation the identity.
std::string pathMessage(const std::vector<Eigen::Vector3d>& points, double time, double step,
                        std::uint32_t seq);
/// visualization_msgs/MarkerArray: one LINE_LIST marker per polyhedron (namespace "corridor", id
/// its index) drawing each edge of its faces once (polyhedronFacePolygons), stamped flight
/// time 0.
std::string corridorMarkers(const Corridor& corridor);

}  // namespace cmpcc::run
