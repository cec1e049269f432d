// cmpcc_sim_node: the project's quadrotor simulator as a ROS node (docs/ros.md). It takes
// position_cmd, publishes odom at the scenario's odometry rate (400 Hz by default), tf and /clock,
// and writes the flight's metrics as `cmpcc fly` computes them.
//
// Lock-step (default): at every command tick the simulation waits for the command stamped with
// that tick (cmpcc_node with ~tick_source odometry answers every odometry sample that reaches a
// tick), so a flight under use_sim_time runs as fast as the two nodes compute and the same way
// every run. ~realtime_factor paces it (1: real time, for watching; 0: as fast as it goes).
// Without lock-step it takes whatever command arrived last.
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Vector3.h>
#include <nav_msgs/Odometry.h>
#include <quadrotor_msgs/PositionCommand.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cmpcc/run/scenario_argument.hpp"
#include "cmpcc/scenario/scenario_flight.hpp"
#include "cmpcc/sim/flight_metrics.hpp"
#include "cmpcc/sim/flight_run.hpp"
#include "cmpcc/sim/simulator.hpp"
#include "cmpcc/trajectory/closest_point.hpp"
#include "conversions.hpp"

namespace {

using cmpcc::sim::FlightTick;

struct SimParameters {
  std::string scenario = "room";
  bool lockstep = true;
  double realtime_factor = 1.0;
  std::string frame_id = "world";
  std::string child_frame_id = "base_link";
  double duration = 0.0;
  bool stop_at_end = false;
  std::string summary_file;
  double command_timeout = 5.0;
};

class SimNode {
 public:
  SimNode(ros::NodeHandle& node, ros::NodeHandle& private_node)
      : parameters_(read(private_node)),
        scenario_(cmpcc::run::loadScenarioArgument(parameters_.scenario)),
        settings_(cmpcc::scenario::flightSettings(scenario_)),
        simulator_(settings_.simulator,
                   cmpcc::sim::initialFlightState(scenario_.reference, settings_)),
        path_(scenario_.reference, settings_.cmpcc.projection) {
    odometry_publisher_ = node.advertise<nav_msgs::Odometry>("odom", 400);
    tf_publisher_ = node.advertise<tf2_msgs::TFMessage>("/tf", 100);
    clock_publisher_ = node.advertise<rosgraph_msgs::Clock>("/clock", 10);
    summary_publisher_ = node.advertise<std_msgs::String>("sim_summary", 1, true);
    command_subscriber_ = node.subscribe("position_cmd", 100, &SimNode::onCommand, this,
                                         ros::TransportHints().tcpNoDelay());
    wind_subscriber_ = node.subscribe("wind", 2, &SimNode::onWind, this);
    command_steps_ =
        static_cast<long>(std::lround(1.0 / (settings_.command_rate * settings_.simulator.dt)));
    const double laps = scenario_.reference.isClosed() ? settings_.laps : 1.0;
    log_.reference_duration = laps * scenario_.reference.duration();
    log_.vehicle_mass = settings_.simulator.vehicle.mass;
    end_time_ = parameters_.duration > 0.0
                    ? parameters_.duration
                    : settings_.timeout_factor * log_.reference_duration + 5.0;
    closest_time_ = scenario_.reference.startTime();
    ROS_INFO("cmpcc_sim_node: scenario '%s', %s, odometry at %.0f Hz, commands every %ld steps",
             scenario_.name.c_str(), parameters_.lockstep ? "lock-step" : "free-running",
             settings_.simulator.odometry.rate, command_steps_);
  }

  void run() {
    const double dt = settings_.simulator.dt;
    publishClock(0.0);
    publishOdometry(simulator_.odometry());  // the prior at t = 0, as sim::runFlight plans on it
    pace_ =
        ros::WallRate(parameters_.realtime_factor > 0.0 ? parameters_.realtime_factor / dt : 1e9);
    long step = 0;
    for (; ros::ok(); ++step) {
      const double time = step * dt;
      if (step % command_steps_ == 0) {
        if (parameters_.lockstep) awaitCommand(time);
        ros::spinOnce();
        if (has_command_) simulator_.setCommand(command_);
        record(time);
        if (finished(time)) break;
      }
      advance(step);
    }
    summarize();
    if (parameters_.stop_at_end) {
      // The summary is latched: stay up (without simulating) so that a late subscriber gets it.
      ros::spin();
      return;
    }
    // Keep the clock running (hovering on the last command) so that the other nodes go on.
    for (; ros::ok(); ++step) {
      ros::spinOnce();
      if (has_command_) simulator_.setCommand(command_);
      advance(step);
    }
  }

 private:
  static SimParameters read(const ros::NodeHandle& private_node) {
    SimParameters p;
    private_node.param<std::string>("scenario", p.scenario, p.scenario);
    private_node.param("lockstep", p.lockstep, p.lockstep);
    private_node.param("realtime_factor", p.realtime_factor, p.realtime_factor);
    private_node.param<std::string>("frame_id", p.frame_id, p.frame_id);
    private_node.param<std::string>("child_frame_id", p.child_frame_id, p.child_frame_id);
    private_node.param("duration", p.duration, p.duration);
    private_node.param("stop_at_end", p.stop_at_end, p.stop_at_end);
    private_node.param<std::string>("summary_file", p.summary_file, "");
    private_node.param("command_timeout", p.command_timeout, p.command_timeout);
    if (!(p.realtime_factor >= 0.0) || !(p.duration >= 0.0) || !(p.command_timeout > 0.0)) {
      throw std::invalid_argument(
          "~realtime_factor and ~duration must be >= 0, ~command_timeout > 0");
    }
    return p;
  }

  void onCommand(const quadrotor_msgs::PositionCommand::ConstPtr& message) {
    cmpcc::sim::PositionCommand command;
    command.position = {message->position.x, message->position.y, message->position.z};
    command.velocity = {message->velocity.x, message->velocity.y, message->velocity.z};
    command.acceleration = {message->acceleration.x, message->acceleration.y,
                            message->acceleration.z};
    command.yaw = message->yaw;
    if (!command.position.allFinite() || !command.velocity.allFinite() ||
        !command.acceleration.allFinite() || !std::isfinite(command.yaw)) {
      ++non_finite_commands_;
      return;
    }
    command_ = command;
    has_command_ = true;
    last_command_stamp_ = message->header.stamp;
    completed_flag_ =
        message->trajectory_flag == quadrotor_msgs::PositionCommand::TRAJECTORY_STATUS_COMPLETED;
  }

  void onWind(const geometry_msgs::Vector3::ConstPtr& message) {
    const Eigen::Vector3d wind(message->x, message->y, message->z);
    if (!wind.allFinite()) {
      ROS_WARN("cmpcc_sim_node: a non-finite wind was ignored");
      return;
    }
    simulator_.setOperatorWind(wind);
  }

  // Waits (wall clock) for the command of this tick: the one stamped with it. Before the first
  // command it waits as long as it takes, offering the odometry again every half second (the
  // controller may subscribe after the first sample went out); after that for ~command_timeout.
  void awaitCommand(double time) {
    const ros::Time tick = ros::Time(time);
    ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(parameters_.command_timeout);
    ros::WallTime offer = ros::WallTime::now() + ros::WallDuration(0.5);
    while (ros::ok()) {
      ros::spinOnce();
      if (has_command_ && last_command_stamp_ >= tick) return;
      const bool started = has_command_;
      const ros::WallTime now = ros::WallTime::now();
      if (!started && now > offer) {
        publishOdometry(simulator_.odometry());
        offer = now + ros::WallDuration(0.5);
        deadline = now + ros::WallDuration(parameters_.command_timeout);
      }
      if (started && now > deadline) {
        ++missed_commands_;
        ROS_WARN_THROTTLE(5.0,
                          "cmpcc_sim_node: no command for t = %.3f s within %.1f s (wall); "
                          "flying the last one",
                          time, parameters_.command_timeout);
        return;
      }
      ros::WallDuration(20e-6).sleep();
    }
  }

  void record(double time) {
    const cmpcc::sim::QuadrotorState& state = simulator_.state();
    const cmpcc::Projection projection = path_.project(state.position, closest_time_);
    closest_time_ = projection.t;
    FlightTick tick;
    tick.time = time;
    tick.position = state.position;
    tick.velocity = state.velocity;
    tick.attitude = state.attitude;
    tick.command_position = simulator_.command().position;
    tick.command_velocity = simulator_.command().velocity;
    tick.command_acceleration = simulator_.command().acceleration;
    tick.closest_time = closest_time_;
    tick.reference_time = closest_time_;
    tick.tracking_error = projection.distance;
    tick.clearance =
        cmpcc::sim::corridorClearance(scenario_.corridor, state.position, tick.polyhedron);
    tick.disturbance_force = simulator_.lastStep().disturbance_force;
    tick.wind = simulator_.lastStep().wind;
    log_.ticks.push_back(tick);
  }

  bool finished(double time) {
    const cmpcc::Trajectory& reference = scenario_.reference;
    const bool at_end =
        (simulator_.state().position - reference.position(reference.endTime())).norm() <
        cmpcc::sim::kEndReachedDistance;
    const bool done = !reference.isClosed() && completed_flag_ && at_end;
    if (done && !log_.reached_end) {
      log_.reached_end = true;
      log_.flight_time = time;
      if (parameters_.duration <= 0.0) return true;
    }
    if (time >= end_time_) {
      if (!log_.reached_end) log_.flight_time = time;
      return true;
    }
    return false;
  }

  void summarize() {
    bool exited = false;
    for (const FlightTick& tick : log_.ticks) exited = exited || tick.clearance < 0.0;
    log_.completed = log_.reached_end && !exited;
    const cmpcc::sim::FlightMetrics metrics = cmpcc::sim::computeMetrics(log_);
    nlohmann::json summary = {
        {"scenario", scenario_.name},
        {"completed", log_.completed},
        {"reached_end", log_.reached_end},
        {"flight_time_s", log_.flight_time},
        {"reference_duration_s", log_.reference_duration},
        {"min_clearance_m", metrics.min_clearance_m},
        {"time_outside_s", metrics.time_outside_s},
        {"corridor_exits", metrics.corridor_exits},
        {"rms_tracking_error_m", metrics.rms_tracking_error_m},
        {"max_tracking_error_m", metrics.max_tracking_error_m},
        {"max_wind_mps", maxWind()},
        {"missed_commands", missed_commands_},
        {"non_finite_commands", non_finite_commands_},
        {"ticks", log_.ticks.size()},
    };
    std_msgs::String message;
    message.data = summary.dump();
    summary_publisher_.publish(message);
    ROS_INFO("cmpcc_sim_node: %s", message.data.c_str());
    if (!parameters_.summary_file.empty()) {
      std::ofstream out(parameters_.summary_file);
      out << summary.dump(2) << "\n";
    }
  }

  double maxWind() const {
    double largest = 0.0;
    for (const FlightTick& tick : log_.ticks) largest = std::max(largest, tick.wind.norm());
    return largest;
  }

  // One simulator step from `step` * dt: the clock, the odometry when a sample is new, the pace.
  void advance(long step) {
    simulator_.step();
    publishClock((step + 1) * settings_.simulator.dt);
    if (simulator_.newOdometry()) publishOdometry(simulator_.odometry());
    if (parameters_.realtime_factor > 0.0) pace_.sleep();
  }

  void publishClock(double time) {
    rosgraph_msgs::Clock clock;
    clock.clock = ros::Time(time);
    clock_publisher_.publish(clock);
  }

  void publishOdometry(const cmpcc::sim::OdometrySample& sample) {
    nav_msgs::Odometry& odometry = odometry_message_;
    odometry.header.stamp = ros::Time(sample.stamp);
    odometry.header.frame_id = parameters_.frame_id;
    odometry.child_frame_id = parameters_.child_frame_id;
    odometry.pose.pose.position = cmpcc_ros::toPoint(sample.position);
    odometry.pose.pose.orientation = cmpcc_ros::toQuaternion(sample.attitude);
    odometry.twist.twist.linear = cmpcc_ros::toVector3(sample.velocity);
    odometry.twist.twist.angular = cmpcc_ros::toVector3(sample.angular_velocity);
    odometry_publisher_.publish(odometry);
    tf2_msgs::TFMessage tf;
    geometry_msgs::TransformStamped transform;
    transform.header = odometry.header;
    transform.child_frame_id = parameters_.child_frame_id;
    transform.transform.translation = cmpcc_ros::toVector3(sample.position);
    transform.transform.rotation = odometry.pose.pose.orientation;
    tf.transforms.push_back(transform);
    tf_publisher_.publish(tf);
  }

  SimParameters parameters_;
  cmpcc::scenario::Scenario scenario_;
  cmpcc::sim::FlightSettings settings_;
  cmpcc::sim::Simulator simulator_;
  cmpcc::ClosestPointProjector path_;
  ros::Publisher odometry_publisher_;
  ros::Publisher tf_publisher_;
  ros::Publisher clock_publisher_;
  ros::Publisher summary_publisher_;
  ros::Subscriber command_subscriber_;
  ros::Subscriber wind_subscriber_;
  nav_msgs::Odometry odometry_message_;
  ros::WallRate pace_{1e9};
  cmpcc::sim::PositionCommand command_;
  bool has_command_ = false;
  bool completed_flag_ = false;
  ros::Time last_command_stamp_;
  long command_steps_ = 10;
  long missed_commands_ = 0;
  long non_finite_commands_ = 0;
  double end_time_ = 0.0;
  double closest_time_ = 0.0;
  cmpcc::sim::FlightLog log_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "cmpcc_sim_node");
  ros::NodeHandle node;
  ros::NodeHandle private_node("~");
  try {
    SimNode sim(node, private_node);
    sim.run();
  } catch (const std::exception& error) {
    ROS_FATAL("cmpcc_sim_node: %s", error.what());
    return 2;
  }
  return 0;
}
