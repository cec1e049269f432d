// Odometry-in to command-out latency through cmpcc_node (docs/ros.md, "Latency"): this program
// closes a perfect-tracking loop over ROS with cmpcc_node in lock-step (~tick_source odometry):
// it publishes an odometry sample, waits for the command stamped with it, and times the round
// trip on the wall clock. Every fifth tick carries an MPC step; the others only sample the plan.
// The bare step time of the same steps comes from cmpcc_status (step_time_us).
//   rosrun cmpcc_ros cmpcc_latency_bench _ticks:=2000
#include <cmpcc_ros/ControllerStatus.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <quadrotor_msgs/PositionCommand.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <algorithm>
#include <cstdio>
#include <vector>

namespace {

double percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto index = static_cast<std::size_t>(fraction * static_cast<double>(values.size() - 1));
  return values[index];
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "cmpcc_latency_bench");
  ros::NodeHandle node;
  ros::NodeHandle private_node("~");
  int ticks = 2000;
  int ticks_per_step = 5;
  private_node.param("ticks", ticks, ticks);
  private_node.param("ticks_per_step", ticks_per_step, ticks_per_step);

  quadrotor_msgs::PositionCommand last;
  bool received = false;
  std::vector<double> step_us;
  const auto on_command = [&](const quadrotor_msgs::PositionCommand::ConstPtr& message) {
    last = *message;
    received = true;
  };
  const auto on_status = [&](const cmpcc_ros::ControllerStatus::ConstPtr& message) {
    if (message->steps > 0) step_us.push_back(message->step_time_us);
  };
  ros::Subscriber commands = node.subscribe<quadrotor_msgs::PositionCommand>(
      "position_cmd", 10, on_command, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ros::Subscriber status =
      node.subscribe<cmpcc_ros::ControllerStatus>("cmpcc_status", 100, on_status);
  // The flight starts where the node's reference starts (its latched refer_path).
  geometry_msgs::Point start;
  bool has_start = false;
  const auto on_reference = [&](const nav_msgs::Path::ConstPtr& message) {
    if (!message->poses.empty()) {
      start = message->poses.front().pose.position;
      has_start = true;
    }
  };
  ros::Subscriber reference = node.subscribe<nav_msgs::Path>("refer_path", 1, on_reference);
  ros::Publisher odometry = node.advertise<nav_msgs::Odometry>("odom", 10);
  while (ros::ok() &&
         (odometry.getNumSubscribers() == 0 || commands.getNumPublishers() == 0 || !has_start)) {
    ros::spinOnce();
    ros::WallDuration(0.05).sleep();
  }
  ros::WallDuration(0.5).sleep();

  nav_msgs::Odometry sample;
  sample.header.frame_id = "world";
  sample.child_frame_id = "base_link";
  sample.pose.pose.position = start;
  sample.pose.pose.orientation.w = 1.0;
  std::vector<double> planning;
  std::vector<double> sampling;
  const ros::Time epoch(1000, 0);
  for (int tick = 0; tick < ticks && ros::ok(); ++tick) {
    sample.header.stamp = epoch + ros::Duration(0.01 * tick);
    received = false;
    const ros::WallTime sent = ros::WallTime::now();
    odometry.publish(sample);
    const ros::WallTime deadline = sent + ros::WallDuration(2.0);
    while (ros::ok() && !(received && last.header.stamp >= sample.header.stamp)) {
      ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.0001));
      if (ros::WallTime::now() > deadline) {
        std::fprintf(stderr, "cmpcc_latency_bench: no command for tick %d\n", tick);
        return 1;
      }
    }
    const double latency_us = (ros::WallTime::now() - sent).toSec() * 1e6;
    // The first steps build the controller and warm the caches: not timed.
    if (tick >= 50) (tick % ticks_per_step == 0 ? planning : sampling).push_back(latency_us);
    sample.pose.pose.position = last.position;
    sample.twist.twist.linear = last.velocity;
  }
  ros::WallDuration(0.2).sleep();
  ros::spinOnce();
  if (step_us.size() > 50) step_us.erase(step_us.begin(), step_us.begin() + 10);
  std::printf(
      "{\"ticks\": %d, \"planner_ticks\": {\"median_us\": %.1f, \"p99_us\": %.1f},"
      " \"command_only_ticks\": {\"median_us\": %.1f, \"p99_us\": %.1f},"
      " \"bare_step\": {\"median_us\": %.1f, \"p99_us\": %.1f}}\n",
      ticks, percentile(planning, 0.5), percentile(planning, 0.99), percentile(sampling, 0.5),
      percentile(sampling, 0.99), percentile(step_us, 0.5), percentile(step_us, 0.99));
  return planning.empty() ? 1 : 0;
}
