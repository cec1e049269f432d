#pragma once
/// @file
/// The logic of a flight-stack node around CmpccController, free of any middleware: it collects
/// odometry, the reference and the corridor as they arrive, runs one MPC step when asked (a 20 Hz
/// timer, or the odometry stream in lock-step simulation) and samples the current plan for the
/// command at controller rate. The ROS 1 node (ros/cmpcc_ros) is a thin layer over it, and a
/// ROS 2 node would be another.
///
/// Before the first plan the command holds the first measured position (flag empty); from the
/// first plan it follows the plan (flag ready), and at the end of an open reference it holds the
/// end (flag completed). A new reference or corridor mid-flight goes through the controller's
/// swap (no jump in the command). Nothing here throws after construction except the set-up
/// calls, and plan(), command() and onOdometry() do not allocate once the controller is built.

#include <Eigen/Core>
#include <memory>
#include <optional>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/mpc/controller.hpp"
#include "cmpcc/mpc/controller_settings.hpp"
#include "cmpcc/node/flight_command.hpp"
#include "cmpcc/node/node_status.hpp"
#include "cmpcc/node/yaw_mode.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::node {

struct NodeSettings {
  ControllerSettings controller;
  YawMode yaw_mode = YawMode::hold;
  /// Below this horizontal planned speed (m/s) the velocity yaw mode keeps its last heading. > 0.
  double yaw_min_speed = 0.3;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

class ControllerNode {
 public:
  /// Throws std::invalid_argument on invalid settings.
  explicit ControllerNode(const NodeSettings& settings);

  /// The reference to fly. The first one is kept until the corridor and odometry are there; a
  /// later one replaces the controller's (its projection table is rebuilt: allocates).
  void setReference(const Trajectory& reference);
  /// The corridor to fly in; the same rules as setReference.
  void setCorridor(const Corridor& corridor);
  /// Counts an input that the middleware could not turn into a reference or a corridor.
  void refuseInput(const char* reason);

  /// The latest state estimate (its stamp on the clock of plan()'s `time`) and the measured
  /// heading (rad). Used at the next plan(); the controller rejects it there when it is not
  /// finite, not new or frozen. With disturbance_observer.odometry_rate each message also updates
  /// the disturbance estimate at once (CmpccController::observe at its stamp).
  void onOdometry(const StateEstimate& estimate, double yaw);
  /// Odometry dropped before the controller (for example in the wrong frame): counted, reported.
  void rejectOdometry(const char* reason);

  /// True once a reference, a corridor and odometry have arrived.
  bool ready() const;
  /// One MPC step at `time` (s) from the latest odometry. Builds the controller at the first call
  /// when ready; returns false and does nothing before that.
  bool plan(double time);
  /// The command at `time`: the current plan's sample, or the hover before the first plan.
  /// Empty before the first odometry (there is nowhere to hover).
  std::optional<FlightCommand> command(double time);

  const NodeStatus& status() const { return status_; }
  /// nullptr until the first plan().
  const CmpccController* controller() const { return controller_.get(); }
  const NodeSettings& settings() const { return settings_; }

 private:
  void updateWaiting();

  NodeSettings settings_;
  std::unique_ptr<CmpccController> controller_;
  std::optional<Trajectory> pending_reference_;
  std::optional<Corridor> pending_corridor_;
  bool has_reference_ = false;
  bool has_corridor_ = false;
  bool has_odometry_ = false;
  bool planned_ = false;
  StateEstimate latest_;
  Eigen::Vector3d hover_position_ = Eigen::Vector3d::Zero();
  double hover_yaw_ = 0.0;
  double yaw_ = 0.0;
  NodeStatus status_;
};

}  // namespace cmpcc::node
