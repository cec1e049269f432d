#include "cmpcc/node/controller_node.hpp"

#include <cmath>
#include <stdexcept>

namespace cmpcc::node {

namespace {

// An open reference is completed when the plan has reached its end and the vehicle is this close
// to the end point (m): the rule of the simulator's flights (sim::kEndReachedDistance, which this
// core-only layer cannot include).
constexpr double kEndDistance = 0.25;
constexpr double kEndTimeTolerance = 1e-6;

}  // namespace

void NodeSettings::validate() const {
  controller.validate();
  if (!(std::isfinite(yaw_min_speed) && yaw_min_speed > 0.0)) {
    throw std::invalid_argument("yaw_min_speed must be finite and > 0");
  }
}

ControllerNode::ControllerNode(const NodeSettings& settings) : settings_(settings) {
  settings_.validate();
  updateWaiting();
}

void ControllerNode::setReference(const Trajectory& reference) {
  ++status_.references_received;
  if (controller_) {
    controller_->replaceReference(reference);
    // A new reference after the end of the last one is a new flight, not a completed one.
    if (status_.flag == TrajectoryFlag::completed) status_.flag = TrajectoryFlag::ready;
  } else {
    pending_reference_ = reference;
  }
  has_reference_ = true;
  updateWaiting();
}

void ControllerNode::setCorridor(const Corridor& corridor) {
  if (corridor.empty()) {
    refuseInput("corridor without polyhedra");
    return;
  }
  ++status_.corridors_received;
  if (controller_) {
    controller_->replaceCorridor(corridor);
  } else {
    pending_corridor_ = corridor;
  }
  has_corridor_ = true;
  updateWaiting();
}

void ControllerNode::refuseInput(const char* reason) {
  ++status_.inputs_refused;
  status_.reason = reason;
}

void ControllerNode::onOdometry(const StateEstimate& estimate, double yaw) {
  ++status_.odometry_received;
  latest_ = estimate;
  // The disturbance observer at odometry rate (disturbance_observer.odometry_rate): each message
  // is a sample, measured at its stamp; the commands sample the controller's own plan, which
  // carries the new estimate.
  if (controller_ && planned_) controller_->observe(estimate.stamp, estimate);
  const bool usable = estimate.position.allFinite() && estimate.velocity.allFinite();
  if (!has_odometry_ && usable) {
    has_odometry_ = true;
    hover_position_ = estimate.position;
    hover_yaw_ = std::isfinite(yaw) ? yaw : 0.0;
    yaw_ = hover_yaw_;
    updateWaiting();
  }
}

void ControllerNode::rejectOdometry(const char* reason) {
  ++status_.odometry_rejected;
  status_.reason = reason;
}

bool ControllerNode::ready() const { return has_reference_ && has_corridor_ && has_odometry_; }

void ControllerNode::updateWaiting() {
  status_.waiting_for = !has_reference_  ? "reference"
                        : !has_corridor_ ? "corridor"
                        : !has_odometry_ ? "odometry"
                                         : "";
  if (!planned_) status_.state = has_odometry_ ? NodeState::hovering : NodeState::waiting;
}

bool ControllerNode::plan(double time) {
  if (!ready()) return false;
  if (!controller_) {
    controller_ = std::make_unique<CmpccController>(*pending_reference_, *pending_corridor_,
                                                    settings_.controller);
    pending_reference_.reset();
    pending_corridor_.reset();
  }
  controller_->step(time, latest_);
  const StepReport& report = controller_->lastStep();
  status_.last_step = report;
  status_.controller = controller_->statistics();
  ++status_.steps;
  if (controller_->initialized()) planned_ = true;
  if (report.failure != FailureReason::none) {
    status_.reason = toString(report.failure);
  } else if (report.source != PlanSource::solved) {
    status_.reason = toString(report.source);
  } else {
    status_.reason = "";
  }
  if (!planned_) {
    status_.state = NodeState::hovering;
  } else if (report.source == PlanSource::solved) {
    status_.state = NodeState::flying;
  } else {
    status_.state = NodeState::fallback;
  }
  return true;
}

std::optional<FlightCommand> ControllerNode::command(double time) {
  if (!has_odometry_) return std::nullopt;
  FlightCommand command;
  command.time = time;
  if (!planned_) {
    command.position = hover_position_;
    command.yaw = hover_yaw_;
    command.flag = TrajectoryFlag::empty;
    status_.flag = command.flag;
    return command;
  }
  const PlanSample sample = controller_->plan().sample(time);
  command.position = sample.position;
  command.velocity = sample.velocity;
  command.acceleration = sample.feedforward_acceleration;
  command.jerk = sample.jerk;
  command.yaw = yaw_;
  if (settings_.yaw_mode == YawMode::velocity) {
    double yaw_rate = 0.0;
    if (velocityYaw(sample.velocity, sample.acceleration, settings_.yaw_min_speed, yaw_,
                    yaw_rate)) {
      command.yaw = yaw_;
      command.yaw_rate = yaw_rate;
    }
  }
  const Trajectory& reference = controller_->reference();
  const bool at_end =
      !reference.isClosed() && sample.reference_time >= reference.endTime() - kEndTimeTolerance &&
      latest_.position.allFinite() &&
      (latest_.position - reference.position(reference.endTime())).norm() < kEndDistance;
  if (at_end || status_.flag == TrajectoryFlag::completed) {
    command.flag = TrajectoryFlag::completed;
    status_.state = NodeState::completed;
  } else {
    command.flag = TrajectoryFlag::ready;
  }
  status_.flag = command.flag;
  return command;
}

}  // namespace cmpcc::node
