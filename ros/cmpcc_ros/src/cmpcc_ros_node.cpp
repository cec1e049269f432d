#include "cmpcc_ros_node.hpp"

#include <cmath>
#include <stdexcept>

#include "cmpcc/io/corridor_file.hpp"
#include "cmpcc/io/trajectory_file.hpp"
#include "cmpcc/node/yaw_mode.hpp"
#include "cmpcc/run/scenario_argument.hpp"
#include "cmpcc/scenario/scenario_flight.hpp"
#include "conversions.hpp"
#include "markers.hpp"

namespace cmpcc_ros {

namespace {

std::optional<cmpcc::scenario::Scenario> loadScenario(const ros::NodeHandle& private_node) {
  std::string name;
  private_node.param<std::string>("scenario", name, "");
  if (name.empty()) return std::nullopt;
  try {
    return cmpcc::run::loadScenarioArgument(name);
  } catch (const std::exception& error) {
    throw std::invalid_argument("parameter ~scenario = " + name + ": " + error.what());
  }
}

// The scenario's controller settings when one is named (as `cmpcc fly --scenario` flies it),
// else the library's defaults.
cmpcc::ControllerSettings baseSettings(const std::optional<cmpcc::scenario::Scenario>& scenario) {
  return scenario ? cmpcc::scenario::flightSettings(*scenario).cmpcc : cmpcc::ControllerSettings{};
}

}  // namespace

CmpccRosNode::CmpccRosNode(ros::NodeHandle& node, ros::NodeHandle& private_node)
    : scenario_(loadScenario(private_node)),
      parameters_(readNodeParameters(private_node, baseSettings(scenario_))),
      logic_(parameters_.node) {
  writeEffectiveSettings(private_node, parameters_.node.controller);
  tick_period_ns_ = std::llround(1e9 / parameters_.command_rate);
  ticks_per_step_ =
      static_cast<int>(std::lround(parameters_.command_rate * parameters_.node.controller.mpc.dt));

  command_publisher_ = node.advertise<quadrotor_msgs::PositionCommand>("position_cmd", 10);
  predicted_path_publisher_ = node.advertise<nav_msgs::Path>("predict_path", 2);
  reference_path_publisher_ = node.advertise<nav_msgs::Path>("refer_path", 1, true);
  corridor_marker_publisher_ =
      node.advertise<visualization_msgs::MarkerArray>("corridor_markers", 1, true);
  tube_marker_publisher_ = node.advertise<visualization_msgs::MarkerArray>("tube_markers", 2);
  status_publisher_ = node.advertise<cmpcc_ros::ControllerStatus>("cmpcc_status", 10);

  if (scenario_) {
    logic_.setReference(scenario_->reference);
    logic_.setCorridor(scenario_->corridor);
    publishReference(scenario_->reference);
    publishCorridor(scenario_->corridor);
    ROS_INFO("cmpcc_node: scenario '%s' (%zu polyhedra, %.2f s reference)", scenario_->name.c_str(),
             scenario_->corridor.size(), scenario_->reference.duration());
    scenario_.reset();  // the node's logic holds its own copies
  }
  if (!parameters_.reference_file.empty()) {
    const cmpcc::Trajectory reference = cmpcc::io::loadTrajectory(parameters_.reference_file);
    logic_.setReference(reference);
    publishReference(reference);
  }
  if (!parameters_.corridor_file.empty()) {
    const cmpcc::Corridor corridor = cmpcc::io::loadCorridor(parameters_.corridor_file);
    logic_.setCorridor(corridor);
    publishCorridor(corridor);
  }

  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  // The odometry queue holds a quarter second at 400 Hz: in lock-step every sample must be seen
  // (each may run a tick); in real time only the newest matters.
  odometry_subscriber_ = node.subscribe("odom", 100, &CmpccRosNode::onOdometry, this, hints);
  reference_subscriber_ = node.subscribe("reference", 2, &CmpccRosNode::onReference, this);
  corridor_subscriber_ = node.subscribe("corridor", 2, &CmpccRosNode::onCorridor, this);
  if (parameters_.tick_source == TickSource::timer) {
    timer_ = node.createTimer(ros::Duration(1.0 / parameters_.command_rate), &CmpccRosNode::onTimer,
                              this);
  }
  ROS_INFO("cmpcc_node: N = %d, dt = %.3f s, commands at %.0f Hz (%s ticks), yaw %s, command %s",
           parameters_.node.controller.mpc.horizon, parameters_.node.controller.mpc.dt,
           parameters_.command_rate,
           parameters_.tick_source == TickSource::timer ? "timer" : "odometry",
           cmpcc::node::toString(parameters_.node.yaw_mode),
           commandHasJerk() ? "with jerk (px4ctrl)" : "without jerk (so3)");
}

void CmpccRosNode::onOdometry(const nav_msgs::Odometry::ConstPtr& message) {
  if (!parameters_.frame_id.empty() && message->header.frame_id != parameters_.frame_id) {
    logic_.rejectOdometry("odometry in another frame than ~frame_id");
    ROS_WARN_THROTTLE(1.0, "cmpcc_node: odometry in frame '%s', expected '%s': not used",
                      message->header.frame_id.c_str(), parameters_.frame_id.c_str());
    publishStatus(ros::Time::now());
    return;
  }
  if (!epoch_known_) {
    epoch_ = ros::Time(message->header.stamp.sec, 0);
    epoch_known_ = true;
    next_tick_ =
        ((message->header.stamp - epoch_).toNSec() + tick_period_ns_ - 1) / tick_period_ns_;
  }
  const auto& pose = message->pose.pose;
  const auto& twist = message->twist.twist;
  cmpcc::StateEstimate estimate;
  estimate.position = {pose.position.x, pose.position.y, pose.position.z};
  estimate.velocity = {twist.linear.x, twist.linear.y, twist.linear.z};
  estimate.stamp = clock(message->header.stamp);
  logic_.onOdometry(estimate, cmpcc::node::yawOf(pose.orientation.w, pose.orientation.x,
                                                 pose.orientation.y, pose.orientation.z));
  if (parameters_.tick_source == TickSource::odometry) {
    const std::int64_t stamp_ns = (message->header.stamp - epoch_).toNSec();
    // A lock-step simulator offers a sample again, same stamp, when the command of its tick did
    // not reach it (sent before its subscription was connected): the same command goes again.
    if (stamp_ns == last_sample_ns_ && command_sent_) command_publisher_.publish(command_message_);
    last_sample_ns_ = stamp_ns;
    while (next_tick_ * tick_period_ns_ <= stamp_ns) {
      tick(epoch_ + ros::Duration().fromNSec(next_tick_ * tick_period_ns_));
      ++next_tick_;
    }
  }
}

void CmpccRosNode::onReference(const nav_msgs::Path::ConstPtr& message) {
  if (!parameters_.frame_id.empty() && !message->header.frame_id.empty() &&
      message->header.frame_id != parameters_.frame_id) {
    logic_.refuseInput("reference path in another frame than ~frame_id");
    ROS_ERROR("cmpcc_node: reference path in frame '%s', expected '%s': refused",
              message->header.frame_id.c_str(), parameters_.frame_id.c_str());
    publishStatus(ros::Time::now());
    return;
  }
  try {
    const cmpcc::Trajectory reference = cmpcc::node::referenceFromPath(stampedPath(*message));
    logic_.setReference(reference);
    ++trajectory_id_;
    publishReference(reference);
    ROS_INFO("cmpcc_node: reference of %zu poses, %.2f s%s", message->poses.size(),
             reference.duration(), reference.isClosed() ? " (a lap)" : "");
  } catch (const std::invalid_argument& error) {
    logic_.refuseInput("malformed reference path (see the log)");
    ROS_ERROR("cmpcc_node: %s: refused, the previous reference stays", error.what());
  }
  publishStatus(ros::Time::now());
}

void CmpccRosNode::onCorridor(const decomp_ros_msgs::PolyhedronArray::ConstPtr& message) {
  try {
    const cmpcc::Corridor corridor = cmpcc::node::corridorFromFaces(facePolyhedra(*message));
    logic_.setCorridor(corridor);
    publishCorridor(corridor);
    ROS_INFO("cmpcc_node: corridor of %zu polyhedra", corridor.size());
  } catch (const std::invalid_argument& error) {
    logic_.refuseInput("malformed corridor (see the log)");
    ROS_ERROR("cmpcc_node: %s: refused, the previous corridor stays", error.what());
  }
  publishStatus(ros::Time::now());
}

void CmpccRosNode::onTimer(const ros::TimerEvent&) {
  if (!epoch_known_) {
    epoch_ = ros::Time(ros::Time::now().sec, 0);
    epoch_known_ = true;
  }
  tick(ros::Time::now());
}

void CmpccRosNode::tick(const ros::Time& now) {
  const double time = clock(now);
  const bool planning = ticks_ % ticks_per_step_ == 0;
  ++ticks_;
  if (planning && logic_.plan(time)) {
    if (const cmpcc::CmpccController* controller = logic_.controller()) {
      if (predicted_path_publisher_.getNumSubscribers() > 0) {
        fillPlanPath(controller->plan(), epoch_, parameters_.frame_id, predicted_path_message_);
        predicted_path_publisher_.publish(predicted_path_message_);
      }
      if (parameters_.publish_markers && tube_marker_publisher_.getNumSubscribers() > 0) {
        fillTubeMarkers(*controller, now, parameters_.frame_id, tube_message_);
        tube_marker_publisher_.publish(tube_message_);
      }
    }
    publishStatus(now);
  }
  const std::optional<cmpcc::node::FlightCommand> command = logic_.command(time);
  if (!command) return;
  fillCommand(*command, now, parameters_.frame_id, trajectory_id_, command_message_);
  command_publisher_.publish(command_message_);
  command_sent_ = true;
  if (command->flag != last_flag_) {
    ROS_INFO("cmpcc_node: trajectory_flag %s", cmpcc::node::toString(command->flag));
    last_flag_ = command->flag;
  }
}

void CmpccRosNode::publishStatus(const ros::Time& now) {
  const cmpcc::node::NodeStatus& status = logic_.status();
  cmpcc_ros::ControllerStatus& out = status_message_;
  out.header.stamp = now;
  out.header.frame_id = parameters_.frame_id;
  out.state = cmpcc::node::toString(status.state);
  out.waiting_for = status.waiting_for;
  out.reason = status.reason;
  out.trajectory_flag = static_cast<std::uint8_t>(status.flag);
  out.plan_source = cmpcc::toString(status.last_step.source);
  out.solver_status = cmpcc::toString(status.last_step.solver.status);
  out.solve_time_us = status.last_step.solver.solve_time_us;
  out.step_time_us = status.last_step.step_time_us;
  out.iterations = status.last_step.solver.iterations;
  out.reference_time = status.last_step.reference_time;
  out.contouring_distance = status.last_step.contouring_distance;
  out.max_tube_slack = status.last_step.max_tube_slack;
  out.disturbance_estimate.x = status.last_step.disturbance_estimate.x();
  out.disturbance_estimate.y = status.last_step.disturbance_estimate.y();
  out.disturbance_estimate.z = status.last_step.disturbance_estimate.z();
  out.steps = status.steps;
  out.fallbacks = status.controller.fallbacks;
  out.failed_solves = status.controller.failed_solves;
  out.stops = status.controller.stops;
  out.rejected_estimates = status.controller.rejected_estimates;
  out.odometry_rejected = status.odometry_rejected;
  out.odometry_received = status.odometry_received;
  out.references_received = status.references_received;
  out.corridors_received = status.corridors_received;
  out.inputs_refused = status.inputs_refused;
  status_publisher_.publish(out);
  if (status.reason != last_reason_) {
    if (*status.reason != '\0') ROS_WARN("cmpcc_node: %s (%s)", status.reason, out.state.c_str());
    last_reason_ = status.reason;
  }
}

void CmpccRosNode::publishCorridor(const cmpcc::Corridor& corridor) {
  if (parameters_.publish_markers) {
    corridor_marker_publisher_.publish(corridorMarkers(corridor, parameters_.frame_id));
  }
}

void CmpccRosNode::publishReference(const cmpcc::Trajectory& reference) {
  nav_msgs::Path path;
  fillReferencePath(reference, 0.05, parameters_.frame_id, path);
  reference_path_publisher_.publish(path);
}

}  // namespace cmpcc_ros
