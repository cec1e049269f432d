#include "cmpcc/run/flight_bag.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <utility>

#include "cmpcc/geometry/polyhedron_vertices.hpp"
#include "cmpcc/io/atomic_file.hpp"
#include "cmpcc/io/ros_message_encoding.hpp"
#include "cmpcc/io/ros_message_types.hpp"
#include "cmpcc/io/rosbag_writer.hpp"

namespace cmpcc::run {
namespace {

// visualization_msgs/Marker constants.
constexpr std::int32_t kMarkerLineList = 5;
constexpr std::int32_t kMarkerAdd = 0;
constexpr double kCorridorLineWidth = 0.03;  // m
// quadrotor_msgs/PositionCommand: the authors' trajectory server numbers trajectories from 1.
constexpr std::uint32_t kTrajectoryId = 1;
constexpr std::uint8_t kTrajectoryStatusReady = 1;

// Heading of the body x axis about world z (rad).
double headingOf(const Eigen::Quaterniond& attitude) {
  const Eigen::Matrix3d rotation = attitude.toRotationMatrix();
  return std::atan2(rotation(1, 0), rotation(0, 0));
}

// The edges of a polyhedron's faces, each once, in the order the faces first give them.
std::vector<Eigen::Vector3d> edgeList(const Polyhedron& polyhedron) {
  using Point = std::array<double, 3>;
  const auto key = [](const Eigen::Vector3d& v) { return Point{v.x(), v.y(), v.z()}; };
  std::set<std::pair<Point, Point>> seen;
  std::vector<Eigen::Vector3d> points;
  for (const FacePolygon& face : polyhedronFacePolygons(polyhedron)) {
    const std::size_t n = face.vertices.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d& a = face.vertices[i];
      const Eigen::Vector3d& b = face.vertices[(i + 1) % n];
      const std::pair<Point, Point> edge = std::minmax(key(a), key(b));
      if (!seen.insert(edge).second) continue;
      points.push_back(a);
      points.push_back(b);
    }
  }
  return points;
}

}  // namespace

io::RosTime flightBagTime(double time) { return io::RosTime::fromSeconds(kFlightBagEpoch + time); }

std::string odometryMessage(const sim::FlightTick& tick, std::uint32_t seq) {
  io::RosMessageEncoder encoder;
  encoder.header(seq, flightBagTime(tick.time), kWorldFrame);
  encoder.string(kBodyFrame);
  encoder.pose(tick.position, tick.attitude);
  for (int i = 0; i < 36; ++i) encoder.float64(0.0);  // float64[36] covariance
  encoder.vector3(tick.velocity);                     // twist.linear
  encoder.vector3(Eigen::Vector3d::Zero());           // twist.angular
  for (int i = 0; i < 36; ++i) encoder.float64(0.0);
  return encoder.take();
}

std::string transformMessage(const sim::FlightTick& tick, std::uint32_t seq) {
  io::RosMessageEncoder encoder;
  encoder.arrayLength(1);
  encoder.header(seq, flightBagTime(tick.time), kWorldFrame);
  encoder.string(kBodyFrame);
  encoder.vector3(tick.position);
  encoder.quaternion(tick.attitude);
  return encoder.take();
}

std::string positionCommandMessage(const sim::FlightTick& tick, std::uint32_t seq, double yaw,
                                   const Eigen::Vector3d& kx, const Eigen::Vector3d& kv) {
  io::RosMessageEncoder encoder;
  encoder.header(seq, flightBagTime(tick.time), kWorldFrame);
  encoder.vector3(tick.command_position);
  encoder.vector3(tick.command_velocity);
  encoder.vector3(tick.command_acceleration);
  encoder.float64(yaw);
  encoder.float64(0.0);  // yaw_dot
  encoder.vector3(kx);   // float64[3]: no length
  encoder.vector3(kv);
  encoder.uint32(kTrajectoryId);
  encoder.uint8(kTrajectoryStatusReady);
  return encoder.take();
}

std::string pathMessage(const std::vector<Eigen::Vector3d>& points, double time, double step,
                        std::uint32_t seq) {
  io::RosMessageEncoder encoder;
  encoder.header(seq, flightBagTime(time), kWorldFrame);
  encoder.arrayLength(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    encoder.header(static_cast<std::uint32_t>(k), flightBagTime(time + step * k), kWorldFrame);
    encoder.pose(points[k], Eigen::Quaterniond::Identity());
  }
  return encoder.take();
}

std::string corridorMarkers(const Corridor& corridor) {
  io::RosMessageEncoder encoder;
  encoder.arrayLength(corridor.size());
  for (std::size_t i = 0; i < corridor.size(); ++i) {
    encoder.header(0, flightBagTime(0.0), kWorldFrame);
    encoder.string("corridor");
    encoder.int32(static_cast<std::int32_t>(i));
    encoder.int32(kMarkerLineList);
    encoder.int32(kMarkerAdd);
    encoder.pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
    encoder.vector3(Eigen::Vector3d::Constant(kCorridorLineWidth));
    // std_msgs/ColorRGBA (float32 r, g, b, a): the report's corridor blue.
    encoder.float32(0.2F);
    encoder.float32(0.5F);
    encoder.float32(1.0F);
    encoder.float32(0.8F);
    encoder.int32(0);  // lifetime (duration: int32 sec, nsec): forever
    encoder.int32(0);
    encoder.uint8(0);  // frame_locked
    const std::vector<Eigen::Vector3d> points = edgeList(corridor.polyhedron(i));
    encoder.arrayLength(points.size());
    for (const Eigen::Vector3d& point : points) encoder.vector3(point);
    encoder.arrayLength(0);  // colors
    encoder.string("");      // text
    encoder.string("");      // mesh_resource
    encoder.uint8(0);        // mesh_use_embedded_materials
  }
  return encoder.take();
}

void writeFlightBag(std::ostream& out, const FlightBagInput& input) {
  if (input.reference == nullptr || input.corridor == nullptr || input.log == nullptr) {
    throw std::invalid_argument("flight bag: reference, corridor and log are needed");
  }
  const sim::FlightLog& log = *input.log;
  const Trajectory& reference = *input.reference;
  io::RosbagWriter bag(out);
  const std::uint32_t corridor =
      bag.addConnection("/corridor_markers", io::markerArrayType(), true);
  const std::uint32_t refer = bag.addConnection("/refer_path", io::pathType(), true);
  const std::uint32_t predict = bag.addConnection("/predict_path", io::pathType());
  const std::uint32_t odom = bag.addConnection("/odom", io::odometryType());
  const std::uint32_t tf = bag.addConnection("/tf", io::tfMessageType());
  const std::uint32_t command = bag.addConnection("/position_cmd", io::positionCommandType());

  bag.write(corridor, flightBagTime(0.0), corridorMarkers(*input.corridor));
  // One lap (or the open reference), stamped from flight time 0 on.
  const int samples =
      std::max(1, static_cast<int>(std::ceil(reference.duration() / kReferencePathStep - 1e-9)));
  std::vector<Eigen::Vector3d> reference_points;
  for (int k = 0; k <= samples; ++k) {
    reference_points.push_back(
        reference.position(reference.startTime() + reference.duration() * k / samples));
  }
  bag.write(refer, flightBagTime(0.0),
            pathMessage(reference_points, 0.0, reference.duration() / samples, 0));

  // The vehicle starts holding its initial heading, and the position command keeps it.
  const double yaw = log.ticks.empty() ? 0.0 : headingOf(log.ticks.front().attitude);
  std::size_t plan = 0;
  const auto writePlansUntil = [&](double time) {
    for (; plan < log.plans.size() && log.plans[plan].time <= time; ++plan) {
      const sim::PlanSnapshot& snapshot = log.plans[plan];
      bag.write(predict, flightBagTime(snapshot.time),
                pathMessage(snapshot.positions, snapshot.time, input.plan_dt,
                            static_cast<std::uint32_t>(plan)));
    }
  };
  for (std::size_t i = 0; i < log.ticks.size(); ++i) {
    const sim::FlightTick& tick = log.ticks[i];
    // A plan made at a tick's time is made before that tick's command (the planner runs first).
    writePlansUntil(tick.time);
    const auto seq = static_cast<std::uint32_t>(i);
    const io::RosTime stamp = flightBagTime(tick.time);
    bag.write(odom, stamp, odometryMessage(tick, seq));
    bag.write(tf, stamp, transformMessage(tick, seq));
    bag.write(command, stamp,
              positionCommandMessage(tick, seq, yaw, input.position_gain, input.velocity_gain));
  }
  writePlansUntil(std::numeric_limits<double>::infinity());
  bag.close();
}

void writeFlightBagFile(const std::filesystem::path& path, const FlightBagInput& input) {
  try {
    io::writeFileAtomically(path, [&](std::ostream& out) { writeFlightBag(out, input); });
  } catch (const std::runtime_error& error) {
    const std::string message = error.what();
    if (message.find(path.string()) != std::string::npos) throw;
    throw std::runtime_error(path.string() + ": " + message);
  }
}

}  // namespace cmpcc::run
