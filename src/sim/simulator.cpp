#include "cmpcc/sim/simulator.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "cmpcc/core/number_text.hpp"

namespace cmpcc::sim {
namespace {

QuadrotorState restingState(const SimulatorSettings& settings, const Eigen::Vector3d& position,
                            double yaw) {
  QuadrotorState state;
  state.position = position;
  state.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  state.motor_rpm.setConstant(
      applyMismatch(settings.vehicle, settings.disturbances.mismatch).hoverRpm());
  return state;
}

const SimulatorSettings& validated(const SimulatorSettings& settings) {
  settings.validate();
  return settings;
}

double headingOf(const Eigen::Quaterniond& attitude) {
  const Eigen::Matrix3d rotation = attitude.normalized().toRotationMatrix();
  return std::atan2(rotation(1, 0), rotation(0, 0));
}

}  // namespace

void SimulatorSettings::validate() const {
  if (!std::isfinite(dt) || dt <= 0.0) {
    std::ostringstream message;
    message << "SimulatorSettings.dt must be finite and > 0 s, got " << shortestNumberText(dt);
    throw std::invalid_argument(message.str());
  }
  vehicle.validate();
  controller.validate();
  odometry.validate();
  disturbances.validate();
}

Simulator::Simulator(const SimulatorSettings& settings, const Eigen::Vector3d& position, double yaw)
    : Simulator(settings, restingState(validated(settings), position, yaw)) {}

Simulator::Simulator(const SimulatorSettings& settings, const QuadrotorState& initial)
    : settings_(validated(settings)),
      vehicle_(applyMismatch(settings.vehicle, settings.disturbances.mismatch)),
      controller_(settings.vehicle, settings.controller),
      disturbances_(settings.disturbances),
      odometry_(settings.odometry, 0.0, initial) {
  vehicle_.setState(initial);
  command_.position = initial.position;
  command_.yaw = headingOf(initial.attitude);
  record_.motor_command = initial.motor_rpm;
}

void Simulator::setCommand(const PositionCommand& command) {
  if (!command.position.allFinite() || !command.velocity.allFinite() ||
      !command.acceleration.allFinite() || !std::isfinite(command.yaw)) {
    throw std::invalid_argument("Simulator::setCommand: command has non-finite values");
  }
  command_ = command;
}

void Simulator::step(double dt) {
  if (!std::isfinite(dt) || dt <= 0.0) {
    std::ostringstream message;
    message << "Simulator::step: dt must be finite and > 0 s, got " << shortestNumberText(dt);
    throw std::invalid_argument(message.str());
  }
  const QuadrotorState& truth = vehicle_.state();
  const bool use_odometry = settings_.position_loop_uses_odometry;
  const Eigen::Vector3d& position = use_odometry ? odometry_.latest().position : truth.position;
  const Eigen::Vector3d& velocity = use_odometry ? odometry_.latest().velocity : truth.velocity;
  record_.target = controller_.positionLoop(command_, position, velocity, dt);
  record_.motor_command =
      controller_.attitudeLoop(record_.target, truth.attitude, truth.angular_velocity);

  disturbances_.beginStep(time_, dt);
  vehicle_.step(dt, record_.motor_command, disturbances_);
  time_ += dt;

  const QuadrotorState& after = vehicle_.state();
  record_.external_force = disturbances_.force();
  record_.wind = disturbances_.windAt(after.position);
  record_.drag_force = vehicle_.dragForce(after.velocity - record_.wind);
  record_.disturbance_force =
      record_.external_force + record_.drag_force - vehicle_.dragForce(after.velocity);
  new_odometry_ = odometry_.update(time_, after);
}

}  // namespace cmpcc::sim
