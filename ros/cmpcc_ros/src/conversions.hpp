#pragma once
// Messages <-> the ROS-free types of cmpcc::node. Every function here is pure: no publishing.

#include <decomp_ros_msgs/PolyhedronArray.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <quadrotor_msgs/PositionCommand.h>

#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/Vector3.h>
#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "cmpcc/mpc/trajectory_plan.hpp"
#include "cmpcc/node/face_corridor.hpp"
#include "cmpcc/node/flight_command.hpp"
#include "cmpcc/node/path_reference.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc_ros {

geometry_msgs::Point toPoint(const Eigen::Vector3d& value);
geometry_msgs::Vector3 toVector3(const Eigen::Vector3d& value);
geometry_msgs::Quaternion toQuaternion(const Eigen::Quaterniond& value);

/// The poses' stamps (s) and positions; orientations are ignored (CMPCC plans position only).
cmpcc::node::StampedPath stampedPath(const nav_msgs::Path& path);
std::vector<cmpcc::node::FacePolyhedron> facePolyhedra(
    const decomp_ros_msgs::PolyhedronArray& array);

/// True when quadrotor_msgs was built in px4ctrl's flavour (a `jerk` field).
bool commandHasJerk();
/// Fills every field of `out` (gains zero: the flight controller keeps its own).
void fillCommand(const cmpcc::node::FlightCommand& command, const ros::Time& stamp,
                 const std::string& frame_id, std::uint32_t trajectory_id,
                 quadrotor_msgs::PositionCommand& out);

/// The plan's stage positions as a path (stamps: the stage times).
void fillPlanPath(const cmpcc::TrajectoryPlan& plan, const ros::Time& epoch,
                  const std::string& frame_id, nav_msgs::Path& out);
/// The reference sampled every `spacing` seconds of its own time.
void fillReferencePath(const cmpcc::Trajectory& reference, double spacing,
                       const std::string& frame_id, nav_msgs::Path& out);

/// A path of a reference: its knots as poses at their times (the inverse of stampedPath, for
/// tests and for republishing a file's reference).
nav_msgs::Path referenceAsPath(const cmpcc::Trajectory& reference, double spacing,
                               const ros::Time& start, const std::string& frame_id);
/// A corridor as the authors' planner publishes it: per face a point on the plane (n d) and the
/// outward normal.
decomp_ros_msgs::PolyhedronArray corridorAsMessage(const cmpcc::Corridor& corridor,
                                                   const std::string& frame_id);

}  // namespace cmpcc_ros
