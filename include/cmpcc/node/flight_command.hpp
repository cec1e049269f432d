#pragma once
/// @file
/// The command a flight-stack node streams to the flight controller: what
/// `quadrotor_msgs/PositionCommand` carries, without ROS.

#include <Eigen/Core>

namespace cmpcc::node {

/// `trajectory_flag` as the so3 controller and px4ctrl read it (the message's constants).
enum class TrajectoryFlag : unsigned char {
  empty = 0,      ///< no plan yet: the command holds the vehicle where it was first measured
  ready = 1,      ///< the command follows the controller's plan
  completed = 3,  ///< an open reference's end was reached: the command holds its end point
};
const char* toString(TrajectoryFlag flag);

/// World frame, z up. SI units: m, m/s, m/s^2, m/s^3, rad, rad/s.
struct FlightCommand {
  double time = 0.0;  ///< the node's clock (s): the time the command was sampled for
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  /// Feed-forward: the plan's acceleration led by the inner-loop lag, minus the disturbance
  /// estimate (PlanSample::feedforward_acceleration).
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  Eigen::Vector3d jerk = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  double yaw_rate = 0.0;
  TrajectoryFlag flag = TrajectoryFlag::empty;
};

}  // namespace cmpcc::node
