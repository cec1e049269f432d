// SO(3) controller in closed loop with the simulated vehicle: attitude error definition, set-point
// steps, circle tracking with feed-forward, model mismatch, wind and the tilt limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cmpcc/sim/simulator.hpp"
#include "cmpcc/sim/so3_controller.hpp"

namespace {

using cmpcc::sim::attitudeError;
using cmpcc::sim::AttitudeTarget;
using cmpcc::sim::PositionCommand;
using cmpcc::sim::QuadrotorParams;
using cmpcc::sim::QuadrotorState;
using cmpcc::sim::Simulator;
using cmpcc::sim::SimulatorSettings;
using cmpcc::sim::So3Controller;
using cmpcc::sim::So3ControllerSettings;
using cmpcc::sim::Wrench;

double tiltOf(const QuadrotorState& state) {
  return std::acos(std::clamp(state.attitude.toRotationMatrix()(2, 2), -1.0, 1.0));
}

TEST(So3Controller, AttitudeErrorIsSineTimesAxis) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
  const Eigen::Matrix3d actual = Eigen::AngleAxisd(0.7, axis).toRotationMatrix();
  const Eigen::Vector3d error = attitudeError(Eigen::Matrix3d::Identity(), actual);
  EXPECT_LT((error - std::sin(0.7) * axis).norm(), 1e-15);
  EXPECT_LT(attitudeError(actual, actual).norm(), 1e-15);
}

TEST(So3Controller, MomentOpposesTheAttitudeErrorWithTheAuthorsGains) {
  const So3Controller controller{QuadrotorParams(), So3ControllerSettings()};
  AttitudeTarget target;
  target.force = Eigen::Vector3d(0.0, 0.0, 0.98 * 9.81);
  const Eigen::Quaterniond rolled(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  Wrench wrench;
  controller.attitudeLoop(target, rolled, Eigen::Vector3d(0.0, 0.0, 0.2), &wrench);
  // kR = 1.5 N m/rad on sin(0.1); kOm = 0.1 N m s/rad on the yaw rate; the gyroscopic term is 0.
  EXPECT_NEAR(wrench.moment.x(), -1.5 * std::sin(0.1), 1e-15);
  EXPECT_NEAR(wrench.moment.y(), 0.0, 1e-15);
  EXPECT_NEAR(wrench.moment.z(), -0.1 * 0.2, 1e-15);
  EXPECT_NEAR(wrench.thrust, target.force.z() * std::cos(0.1), 1e-12);  // projection on body z
}

TEST(So3Controller, TiltLimitKeepsAltitudePriority) {
  So3Controller controller{QuadrotorParams(), So3ControllerSettings()};
  PositionCommand command;
  command.position = Eigen::Vector3d(100.0, 50.0, 0.0);
  const AttitudeTarget target =
      controller.positionLoop(command, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0);
  const double tilt = std::atan2(target.force.head<2>().norm(), target.force.z());
  EXPECT_NEAR(tilt, So3ControllerSettings().max_tilt, 1e-12);
  EXPECT_NEAR(target.force.z(), 0.98 * 9.81, 1e-12);  // no vertical error: weight only
  EXPECT_LT((target.rotation.col(2) - target.force.normalized()).norm(), 1e-15);
  EXPECT_LT((target.rotation.transpose() * target.rotation - Eigen::Matrix3d::Identity()).norm(),
            1e-14);
}

TEST(So3ControllerSettings, ValidateNamesTheField) {
  So3ControllerSettings settings;
  settings.max_tilt = 2.0;
  try {
    settings.validate();
    FAIL() << "max_tilt 2 rad accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("max_tilt"), std::string::npos) << error.what();
  }
  settings = So3ControllerSettings();
  settings.position_gain.y() = 0.0;
  EXPECT_THROW(settings.validate(), std::invalid_argument);
  settings = So3ControllerSettings();
  settings.integral_gain.z() = -1.0;
  EXPECT_THROW(settings.validate(), std::invalid_argument);
}

// 1 m set-point step along x: the gains (damping ratio 0.88, tilt limit) give no overshoot
// (measured 0 mm, bound 1 mm); z dips < 2.5 cm (measured 1.6 cm, thrust lost while tilting).
TEST(So3Controller, ConvergesToSetpointWithoutOvershoot) {
  Simulator sim(SimulatorSettings(), Eigen::Vector3d(0.0, 0.0, 1.0));
  PositionCommand command;
  command.position = Eigen::Vector3d(1.0, 0.0, 1.0);
  sim.setCommand(command);
  double furthest = 0.0, vertical = 0.0;
  for (int i = 0; i < 6000; ++i) {
    sim.step();
    furthest = std::max(furthest, sim.state().position.x());
    vertical = std::max(vertical, std::abs(sim.state().position.z() - 1.0));
  }
  EXPECT_LT(furthest - 1.0, 1e-3) << "overshoot";
  EXPECT_LT(vertical, 0.025);
  EXPECT_LT((sim.state().position - command.position).norm(), 1e-5);
  EXPECT_LT(sim.state().velocity.norm(), 1e-5);
}

// A 1.5 m diagonal offset: the axes have different gains, so the path bends, but no axis
// overshoots by more than 1 mm (measured below 0.1 mm).
TEST(So3Controller, DiagonalStepDoesNotOvershootOnAnyAxis) {
  const Eigen::Vector3d start(0.0, 0.0, 1.0);
  const Eigen::Vector3d offset = Eigen::Vector3d(1.0, -1.0, 0.5).normalized() * 1.5;
  Simulator sim(SimulatorSettings(), start);
  PositionCommand command;
  command.position = start + offset;
  sim.setCommand(command);
  Eigen::Vector3d overshoot = Eigen::Vector3d::Zero();
  for (int i = 0; i < 6000; ++i) {
    sim.step();
    const Eigen::Vector3d beyond =
        (sim.state().position - command.position).cwiseProduct(offset.cwiseSign());
    overshoot = overshoot.cwiseMax(beyond);
  }
  EXPECT_LT(overshoot.maxCoeff(), 1e-3) << overshoot.transpose();
  EXPECT_LT((sim.state().position - command.position).norm(), 1e-5);
}

TEST(So3Controller, HoldsCommandedHeading) {
  Simulator sim(SimulatorSettings(), Eigen::Vector3d(0.0, 0.0, 1.0));
  PositionCommand command;
  command.position = Eigen::Vector3d(0.0, 0.0, 1.0);
  command.yaw = 2.5;
  sim.setCommand(command);
  for (int i = 0; i < 5000; ++i) sim.step();
  const Eigen::Matrix3d rotation = sim.state().attitude.toRotationMatrix();
  EXPECT_NEAR(std::atan2(rotation(1, 0), rotation(0, 0)), 2.5, 1e-6);
  EXPECT_LT((sim.state().position - command.position).norm(), 1e-4);
}

// Radius 2 m at 2 m/s (centripetal 2 m/s^2), command with feed-forward updated every step:
// the error after the first lap is the lag of attitude and motors plus the uncompensated drag;
// measured max 6.8 mm, bound 1 cm.
TEST(So3Controller, TracksCircleWithFeedForward) {
  const double radius = 2.0, speed = 2.0, rate = speed / radius;
  const double lap = 2.0 * M_PI / rate;
  QuadrotorState start;
  start.position = Eigen::Vector3d(radius, 0.0, 1.0);
  start.velocity = Eigen::Vector3d(0.0, speed, 0.0);
  start.motor_rpm.setConstant(QuadrotorParams().hoverRpm());
  Simulator sim(SimulatorSettings(), start);
  auto reference = [&](double t) {
    PositionCommand command;
    command.position = Eigen::Vector3d(radius * std::cos(rate * t), radius * std::sin(rate * t), 1);
    command.velocity = speed * Eigen::Vector3d(-std::sin(rate * t), std::cos(rate * t), 0.0);
    command.acceleration = -rate * rate * (command.position - Eigen::Vector3d(0.0, 0.0, 1.0));
    return command;
  };
  double worst = 0.0;
  const int steps = static_cast<int>(2.0 * lap / 1e-3);
  for (int i = 0; i < steps; ++i) {
    sim.setCommand(reference(sim.time()));
    sim.step();
    if (sim.time() > lap) {
      worst = std::max(worst, (sim.state().position - reference(sim.time()).position).norm());
    }
  }
  EXPECT_LT(worst, 0.01);
  EXPECT_GT(worst, 1e-4);  // not trivially exact: lag and drag must show
}

// Mass +20% unknown to the controller: without an integral the vertical loop settles where
// m_nom (kp_z e + g) = m_true g, i.e. e = 0.2 g / kp_z = 9.8 cm low; horizontal converges
// exactly. A vertical integral gain placing the z poles at (-2, -2, -4) removes the sag. The
// horizontal loop sees its gains divided by 1.2 (damping ratio 0.8). Measured overshoot: x 0 mm
// (bound 5 mm), z 5.0 cm (bound 8 cm; the integral of a step error must be unwound).
TEST(So3Controller, StepWithMassMismatchConverges) {
  SimulatorSettings settings;
  settings.disturbances.mismatch.mass_factor = 1.2;
  const Eigen::Vector3d goal(1.0, 0.0, 2.0);
  {
    Simulator sim(settings, Eigen::Vector3d(0.0, 0.0, 1.0));
    PositionCommand command;
    command.position = goal;
    sim.setCommand(command);
    for (int i = 0; i < 10000; ++i) sim.step();
    const double sag = 0.2 * settings.vehicle.gravity / settings.controller.position_gain.z();
    EXPECT_NEAR(sim.state().position.z(), goal.z() - sag, 1e-6);
    EXPECT_NEAR(sim.state().position.x(), goal.x(), 1e-6);
    EXPECT_LT(sim.state().velocity.norm(), 1e-6);
  }
  {
    settings.controller.integral_gain = Eigen::Vector3d(0.0, 0.0, 16.0);
    Simulator sim(settings, Eigen::Vector3d(0.0, 0.0, 1.0));
    PositionCommand command;
    command.position = goal;
    sim.setCommand(command);
    Eigen::Vector3d highest = Eigen::Vector3d::Zero();
    for (int i = 0; i < 15000; ++i) {
      sim.step();
      highest = highest.cwiseMax(sim.state().position);
    }
    EXPECT_LT((sim.state().position - goal).norm(), 1e-4);
    EXPECT_LT(highest.x() - goal.x(), 0.005);
    EXPECT_LT(highest.z() - goal.z(), 0.08);
  }
}

// Holding position in a steady 5 m/s wind: drag c |w|^2 = 0.531 N downwind must be cancelled by
// the thrust, so body z leans into the wind by atan(c |w|^2 / (m g)) = 3.16 deg, and the PD loop
// sits c |w|^2 / (m kp_x) = 3.4 cm downwind.
TEST(So3Controller, HoldsPositionInConstantWindWithDragTilt) {
  SimulatorSettings settings;
  settings.disturbances.constant_wind = Eigen::Vector3d(5.0, 0.0, 0.0);
  Simulator sim(settings, Eigen::Vector3d(0.0, 0.0, 1.0));
  for (int i = 0; i < 20000; ++i) sim.step();
  const QuadrotorParams& vehicle = sim.trueVehicle();
  const double drag = vehicle.drag_coefficient * 25.0;
  EXPECT_NEAR(drag, 0.531, 1e-3);
  EXPECT_NEAR(tiltOf(sim.state()), std::atan(drag / (vehicle.mass * vehicle.gravity)), 1e-7);
  const Eigen::Vector3d body_z = sim.state().attitude.toRotationMatrix().col(2);
  EXPECT_LT(body_z.x(), 0.0);  // into the wind
  EXPECT_NEAR(body_z.y(), 0.0, 1e-9);
  EXPECT_NEAR(sim.state().position.x(), drag / (vehicle.mass * 16.0), 1e-7);
  EXPECT_NEAR(sim.state().position.z(), 1.0, 1e-7);
  EXPECT_NEAR(sim.lastStep().drag_force.x(), drag, 1e-6);
  EXPECT_NEAR(sim.lastStep().disturbance_force.x(), drag, 1e-6);
}

TEST(So3Controller, TiltStaysNearTheLimitInLongStep) {
  Simulator sim(SimulatorSettings(), Eigen::Vector3d(0.0, 0.0, 1.0));
  PositionCommand command;
  command.position = Eigen::Vector3d(30.0, 0.0, 1.0);
  sim.setCommand(command);
  double worst = 0.0;
  for (int i = 0; i < 4000; ++i) {
    sim.step();
    worst = std::max(worst, tiltOf(sim.state()));
  }
  const double limit = So3ControllerSettings().max_tilt;
  EXPECT_GT(worst, limit - 0.01);  // the limit is actually reached
  EXPECT_LT(worst, limit + 0.03);  // and overshot only by the attitude transient
}

}  // namespace
