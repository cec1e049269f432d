#pragma once
// cmpcc_node: cmpcc::node::ControllerNode on ROS 1 topics (docs/ros.md). All logic lives in the
// ROS-free ControllerNode; this class only converts messages, keeps the clock and publishes.

#include <cmpcc_ros/ControllerStatus.h>
#include <decomp_ros_msgs/PolyhedronArray.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <quadrotor_msgs/PositionCommand.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <cstdint>
#include <optional>

#include "cmpcc/node/controller_node.hpp"
#include "cmpcc/scenario/scenario.hpp"
#include "parameters.hpp"

namespace cmpcc_ros {

class CmpccRosNode {
 public:
  /// Reads the parameters (throws std::invalid_argument naming a bad one), loads the scenario or
  /// the files they name, subscribes and advertises.
  CmpccRosNode(ros::NodeHandle& node, ros::NodeHandle& private_node);

  /// One command tick at ROS time `now`: an MPC step when one is due, then the command.
  void tick(const ros::Time& now);

  const cmpcc::node::ControllerNode& logic() const { return logic_; }

 private:
  void onOdometry(const nav_msgs::Odometry::ConstPtr& message);
  void onReference(const nav_msgs::Path::ConstPtr& message);
  void onCorridor(const decomp_ros_msgs::PolyhedronArray::ConstPtr& message);
  void onTimer(const ros::TimerEvent& event);
  void publishStatus(const ros::Time& now);
  void publishCorridor(const cmpcc::Corridor& corridor);
  void publishReference(const cmpcc::Trajectory& reference);
  /// Seconds of the node's clock (ROS time since the epoch).
  double clock(const ros::Time& time) const { return (time - epoch_).toSec(); }

  std::optional<cmpcc::scenario::Scenario> scenario_;  ///< until handed to the controller
  NodeParameters parameters_;
  cmpcc::node::ControllerNode logic_;
  ros::Subscriber odometry_subscriber_;
  ros::Subscriber reference_subscriber_;
  ros::Subscriber corridor_subscriber_;
  ros::Publisher command_publisher_;
  ros::Publisher predicted_path_publisher_;
  ros::Publisher reference_path_publisher_;
  ros::Publisher corridor_marker_publisher_;
  ros::Publisher tube_marker_publisher_;
  ros::Publisher status_publisher_;
  ros::Timer timer_;

  /// The node's clock starts at the whole second of the first odometry stamp (or timer tick), so
  /// that the controller's times stay small and exact at millisecond grids.
  ros::Time epoch_;
  bool epoch_known_ = false;
  std::int64_t tick_period_ns_ = 10'000'000;
  int ticks_per_step_ = 5;
  std::int64_t next_tick_ = 0;  ///< index of the next command tick (odometry tick source)
  /// Stamp of the latest odometry sample (ns since the epoch; odometry tick source).
  std::int64_t last_sample_ns_ = -1;
  bool command_sent_ = false;
  std::int64_t ticks_ = 0;
  std::uint32_t trajectory_id_ = 1;
  cmpcc::node::TrajectoryFlag last_flag_ = cmpcc::node::TrajectoryFlag::empty;
  const char* last_reason_ = "";

  quadrotor_msgs::PositionCommand command_message_;
  nav_msgs::Path predicted_path_message_;
  visualization_msgs::MarkerArray tube_message_;
  cmpcc_ros::ControllerStatus status_message_;
};

}  // namespace cmpcc_ros
