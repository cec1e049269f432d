#include "conversions.hpp"

#include <type_traits>

namespace cmpcc_ros {

namespace {

template <typename Message, typename = void>
struct HasJerk : std::false_type {};
template <typename Message>
struct HasJerk<Message, std::void_t<decltype(std::declval<Message>().jerk)>> : std::true_type {};

template <typename Message>
void setJerk(Message& message, const Eigen::Vector3d& jerk) {
  if constexpr (HasJerk<Message>::value) {
    message.jerk = toVector3(jerk);
  } else {
    (void)message;
    (void)jerk;
  }
}

Eigen::Vector3d vector(const geometry_msgs::Point& point) { return {point.x, point.y, point.z}; }

}  // namespace

geometry_msgs::Point toPoint(const Eigen::Vector3d& value) {
  geometry_msgs::Point out;
  out.x = value.x();
  out.y = value.y();
  out.z = value.z();
  return out;
}

cmpcc::node::StampedPath stampedPath(const nav_msgs::Path& path) {
  cmpcc::node::StampedPath out;
  out.times.reserve(path.poses.size());
  out.positions.reserve(path.poses.size());
  for (const geometry_msgs::PoseStamped& pose : path.poses) {
    out.times.push_back(pose.header.stamp.toSec());
    out.positions.push_back(vector(pose.pose.position));
  }
  return out;
}

std::vector<cmpcc::node::FacePolyhedron> facePolyhedra(
    const decomp_ros_msgs::PolyhedronArray& array) {
  std::vector<cmpcc::node::FacePolyhedron> out;
  out.reserve(array.polyhedrons.size());
  for (const decomp_ros_msgs::Polyhedron& polyhedron : array.polyhedrons) {
    cmpcc::node::FacePolyhedron faces;
    for (const geometry_msgs::Point& p : polyhedron.points) faces.points.push_back(vector(p));
    for (const geometry_msgs::Point& n : polyhedron.normals) faces.normals.push_back(vector(n));
    out.push_back(std::move(faces));
  }
  return out;
}

bool commandHasJerk() { return HasJerk<quadrotor_msgs::PositionCommand>::value; }

geometry_msgs::Vector3 toVector3(const Eigen::Vector3d& value) {
  geometry_msgs::Vector3 out;
  out.x = value.x();
  out.y = value.y();
  out.z = value.z();
  return out;
}

geometry_msgs::Quaternion toQuaternion(const Eigen::Quaterniond& value) {
  geometry_msgs::Quaternion out;
  out.w = value.w();
  out.x = value.x();
  out.y = value.y();
  out.z = value.z();
  return out;
}

void fillCommand(const cmpcc::node::FlightCommand& command, const ros::Time& stamp,
                 const std::string& frame_id, std::uint32_t trajectory_id,
                 quadrotor_msgs::PositionCommand& out) {
  out.header.stamp = stamp;
  out.header.frame_id = frame_id;
  out.position = toPoint(command.position);
  out.velocity = toVector3(command.velocity);
  out.acceleration = toVector3(command.acceleration);
  setJerk(out, command.jerk);
  out.yaw = command.yaw;
  out.yaw_dot = command.yaw_rate;
  out.kx = {0.0, 0.0, 0.0};
  out.kv = {0.0, 0.0, 0.0};
  out.trajectory_id = trajectory_id;
  out.trajectory_flag = static_cast<std::uint8_t>(command.flag);
}

void fillPlanPath(const cmpcc::TrajectoryPlan& plan, const ros::Time& epoch,
                  const std::string& frame_id, nav_msgs::Path& out) {
  out.header.frame_id = frame_id;
  out.header.stamp = epoch + ros::Duration(plan.startTime());
  out.poses.resize(static_cast<std::size_t>(plan.horizon()) + 1);
  for (int k = 0; k <= plan.horizon(); ++k) {
    const cmpcc::MpcState& state = plan.state(k);
    geometry_msgs::PoseStamped& pose = out.poses[static_cast<std::size_t>(k)];
    pose.header.frame_id = frame_id;
    pose.header.stamp = epoch + ros::Duration(plan.startTime() + k * plan.dt());
    pose.pose.position =
        toPoint({state(cmpcc::kAxisX), state(cmpcc::kAxisY), state(cmpcc::kAxisZ)});
    pose.pose.orientation.w = 1.0;
  }
}

void fillReferencePath(const cmpcc::Trajectory& reference, double spacing,
                       const std::string& frame_id, nav_msgs::Path& out) {
  out = referenceAsPath(reference, spacing, ros::Time(), frame_id);
}

nav_msgs::Path referenceAsPath(const cmpcc::Trajectory& reference, double spacing,
                               const ros::Time& start, const std::string& frame_id) {
  nav_msgs::Path out;
  out.header.frame_id = frame_id;
  out.header.stamp = start;
  const int count = std::max(4, static_cast<int>(std::ceil(reference.duration() / spacing)) + 1);
  for (int i = 0; i < count; ++i) {
    const double t = reference.startTime() + reference.duration() * i / (count - 1);
    geometry_msgs::PoseStamped pose;
    pose.header.frame_id = frame_id;
    pose.header.stamp = start + ros::Duration(t - reference.startTime());
    pose.pose.position = toPoint(reference.position(t));
    pose.pose.orientation.w = 1.0;
    out.poses.push_back(pose);
  }
  return out;
}

decomp_ros_msgs::PolyhedronArray corridorAsMessage(const cmpcc::Corridor& corridor,
                                                   const std::string& frame_id) {
  decomp_ros_msgs::PolyhedronArray out;
  out.header.frame_id = frame_id;
  for (const cmpcc::Polyhedron& polyhedron : corridor.polyhedra()) {
    decomp_ros_msgs::Polyhedron faces;
    for (Eigen::Index face = 0; face < polyhedron.faceCount(); ++face) {
      faces.points.push_back(toPoint(polyhedron.normal(face) * polyhedron.offset(face)));
      faces.normals.push_back(toPoint(polyhedron.normal(face)));
    }
    out.polyhedrons.push_back(faces);
  }
  return out;
}

}  // namespace cmpcc_ros
