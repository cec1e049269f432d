#include "cmpcc/sim/quadrotor.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace cmpcc::sim {

Wrench rotorWrench(const QuadrotorParams& params, const Eigen::Vector4d& rpm) {
  const Eigen::Vector4d w2 = rpm.cwiseProduct(rpm);
  const double kf = params.thrust_coefficient;
  const double arm = params.arm_length;
  Wrench wrench;
  wrench.thrust = kf * w2.sum();
  // Motor 2 (+y) lifts the +y side: positive roll; motor 0 (+x) lifts the nose: negative pitch.
  wrench.moment.x() = kf * arm * (w2[2] - w2[3]);
  wrench.moment.y() = kf * arm * (w2[1] - w2[0]);
  wrench.moment.z() = params.moment_coefficient * (w2[0] + w2[1] - w2[2] - w2[3]);
  return wrench;
}

Eigen::Vector4d mixSquaredRpm(const QuadrotorParams& params, const Wrench& wrench) {
  const double kf = params.thrust_coefficient;
  const double collective = wrench.thrust / (4.0 * kf);
  const double roll = wrench.moment.x() / (2.0 * params.arm_length * kf);
  const double pitch = wrench.moment.y() / (2.0 * params.arm_length * kf);
  const double yaw = wrench.moment.z() / (4.0 * params.moment_coefficient);
  return Eigen::Vector4d(collective - pitch + yaw, collective + pitch + yaw,
                         collective + roll - yaw, collective - roll - yaw);
}

Quadrotor::Quadrotor(const QuadrotorParams& params) : params_(params) {
  params_.validate();
  state_.motor_rpm.setConstant(params_.hoverRpm());
}

void Quadrotor::setState(const QuadrotorState& state) {
  const bool finite = state.position.allFinite() && state.velocity.allFinite() &&
                      state.attitude.coeffs().allFinite() && state.angular_velocity.allFinite() &&
                      state.motor_rpm.allFinite();
  if (!finite) throw std::invalid_argument("Quadrotor::setState: state has non-finite values");
  const double norm = state.attitude.norm();
  if (!(norm > 1e-12)) {
    std::ostringstream message;
    message << "Quadrotor::setState: attitude quaternion has norm " << norm;
    throw std::invalid_argument(message.str());
  }
  state_ = state;
  state_.attitude.normalize();
}

Eigen::Vector3d Quadrotor::dragForce(const Eigen::Vector3d& air_relative_velocity) const {
  return -params_.drag_coefficient * air_relative_velocity.norm() * air_relative_velocity;
}

Quadrotor::Vector17 Quadrotor::derivative(const Vector17& x, const Eigen::Vector4d& rpm_command,
                                          const DisturbanceSet& disturbances) const {
  const Eigen::Vector3d position = x.segment<3>(0);
  const Eigen::Vector3d velocity = x.segment<3>(3);
  const double qw = x[6], qx = x[7], qy = x[8], qz = x[9];
  const Eigen::Vector3d omega = x.segment<3>(10);
  const Eigen::Vector4d rpm = x.segment<4>(13);

  // Intermediate RK4 stages leave the unit sphere slightly; the rotation uses the normalised one.
  const Eigen::Matrix3d rotation =
      Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
  const Wrench wrench = rotorWrench(params_, rpm);
  const Eigen::Vector3d air_relative = velocity - disturbances.windAt(position);

  Vector17 dx;
  dx.segment<3>(0) = velocity;
  dx.segment<3>(3) =
      (rotation.col(2) * wrench.thrust + disturbances.force() + dragForce(air_relative)) /
          params_.mass -
      params_.gravity * Eigen::Vector3d::UnitZ();
  // q_dot = 0.5 q (x) (0, omega), omega in the body frame.
  dx[6] = -0.5 * (qx * omega.x() + qy * omega.y() + qz * omega.z());
  dx[7] = 0.5 * (qw * omega.x() + qy * omega.z() - qz * omega.y());
  dx[8] = 0.5 * (qw * omega.y() + qz * omega.x() - qx * omega.z());
  dx[9] = 0.5 * (qw * omega.z() + qx * omega.y() - qy * omega.x());
  const Eigen::Vector3d momentum = params_.inertia.cwiseProduct(omega);
  dx.segment<3>(10) = (wrench.moment - omega.cross(momentum)).cwiseQuotient(params_.inertia);
  dx.segment<4>(13) = (rpm_command - rpm) / params_.motor_time_constant;
  return dx;
}

void Quadrotor::step(double dt, const Eigen::Vector4d& rpm_command,
                     const DisturbanceSet& disturbances) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    std::ostringstream message;
    message << "Quadrotor::step: dt must be finite and > 0, got " << dt;
    throw std::invalid_argument(message.str());
  }
  if (!rpm_command.allFinite()) {
    throw std::invalid_argument("Quadrotor::step: non-finite motor command");
  }
  const Eigen::Vector4d command = rpm_command.cwiseMax(params_.min_rpm).cwiseMin(params_.max_rpm);

  Vector17 x;
  x.segment<3>(0) = state_.position;
  x.segment<3>(3) = state_.velocity;
  x[6] = state_.attitude.w();
  x[7] = state_.attitude.x();
  x[8] = state_.attitude.y();
  x[9] = state_.attitude.z();
  x.segment<3>(10) = state_.angular_velocity;
  x.segment<4>(13) = state_.motor_rpm;

  const Vector17 k1 = derivative(x, command, disturbances);
  const Vector17 k2 = derivative(x + 0.5 * dt * k1, command, disturbances);
  const Vector17 k3 = derivative(x + 0.5 * dt * k2, command, disturbances);
  const Vector17 k4 = derivative(x + dt * k3, command, disturbances);
  x += (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);

  state_.position = x.segment<3>(0);
  state_.velocity = x.segment<3>(3);
  state_.attitude = Eigen::Quaterniond(x[6], x[7], x[8], x[9]).normalized();
  state_.angular_velocity = x.segment<3>(10);
  state_.motor_rpm = x.segment<4>(13);
}

}  // namespace cmpcc::sim
