// Rigid-body model: equilibria and closed-form motions (hover, free fall with drag, motor lag),
// sign conventions of the '+' mixing, and the order of the RK4 integrator.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "cmpcc/sim/disturbance.hpp"
#include "cmpcc/sim/quadrotor.hpp"

namespace {

using cmpcc::sim::DisturbanceSet;
using cmpcc::sim::mixSquaredRpm;
using cmpcc::sim::Quadrotor;
using cmpcc::sim::QuadrotorParams;
using cmpcc::sim::QuadrotorState;
using cmpcc::sim::rotorWrench;
using cmpcc::sim::Wrench;

void run(Quadrotor& quad, const Eigen::Vector4d& command, double dt, int steps) {
  DisturbanceSet none;
  for (int i = 0; i < steps; ++i) {
    none.beginStep(i * dt, dt);
    quad.step(dt, command, none);
  }
}

TEST(QuadrotorParams, DefaultsAreTheAuthorsAndValidate) {
  QuadrotorParams params;
  EXPECT_NO_THROW(params.validate());
  EXPECT_DOUBLE_EQ(params.drag_coefficient, 0.1 * M_PI * 0.26 * 0.26);
  EXPECT_NEAR(params.moment_coefficient / params.thrust_coefficient, 0.07 * 3 * 0.062, 1e-15);
  // sqrt(0.98 * 9.81 / (4 * 8.98132e-9)) = 16358.65 rpm, well inside [1200, 35000].
  EXPECT_NEAR(params.hoverRpm(), 16358.65, 0.01);
}

TEST(QuadrotorParams, ValidateNamesTheField) {
  QuadrotorParams params;
  params.min_rpm = 40000.0;
  try {
    params.validate();
    FAIL() << "min_rpm above max_rpm accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("min_rpm"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("40000"), std::string::npos) << error.what();
  }
  params = QuadrotorParams();
  params.inertia.y() = -1.0;
  EXPECT_THROW(params.validate(), std::invalid_argument);
  params = QuadrotorParams();
  params.mass = std::nan("");
  EXPECT_THROW(Quadrotor{params}, std::invalid_argument);
}

TEST(Quadrotor, HoverAtHoverSpeedStaysPut) {
  Quadrotor quad{QuadrotorParams()};
  const double hover = quad.params().hoverRpm();
  run(quad, Eigen::Vector4d::Constant(hover), 1e-3, 1000);
  // Thrust equals weight up to rounding of w^2 (~1e-16 relative): drift ~1e-15 m.
  EXPECT_LT(quad.state().position.norm(), 1e-9);
  EXPECT_LT(quad.state().velocity.norm(), 1e-9);
  EXPECT_LT(quad.state().angular_velocity.norm(), 1e-12);
}

// Level fall with motors at min speed: dv/dt = -(g - T/m) + (c/m) v^2, whose solution is
// v = -sqrt(g'/k) tanh(sqrt(g' k) t), z = -ln(cosh(sqrt(g' k) t)) / k, k = c/m.
TEST(Quadrotor, FreeFallAtMinSpeedMatchesClosedFormWithDrag) {
  QuadrotorParams params;
  Quadrotor quad{params};
  QuadrotorState start;
  start.motor_rpm.setConstant(params.min_rpm);
  quad.setState(start);
  run(quad, Eigen::Vector4d::Constant(params.min_rpm), 1e-3, 3000);

  const double thrust = 4.0 * params.thrust_coefficient * params.min_rpm * params.min_rpm;
  const double g_net = params.gravity - thrust / params.mass;
  EXPECT_NEAR(g_net, 9.81 - 0.0528, 1e-3);  // the "small thrust" of 1200 rpm
  const double k = params.drag_coefficient / params.mass;
  const double rate = std::sqrt(g_net * k);
  const double t = 3.0;
  EXPECT_NEAR(quad.state().velocity.z(), -std::sqrt(g_net / k) * std::tanh(rate * t), 1e-9);
  EXPECT_NEAR(quad.state().position.z(), -std::log(std::cosh(rate * t)) / k, 1e-9);
  EXPECT_NEAR(quad.state().position.head<2>().norm(), 0.0, 1e-12);
}

TEST(Quadrotor, FreeFallWithoutDragIsExactParabola) {
  QuadrotorParams params;
  params.drag_coefficient = 0.0;
  Quadrotor quad{params};
  QuadrotorState start;
  start.motor_rpm.setConstant(params.min_rpm);
  quad.setState(start);
  run(quad, Eigen::Vector4d::Constant(params.min_rpm), 1e-3, 1000);
  const double g_net =
      params.gravity - 4.0 * params.thrust_coefficient * std::pow(params.min_rpm, 2) / params.mass;
  // RK4 integrates a quadratic exactly; only rounding remains.
  EXPECT_NEAR(quad.state().position.z(), -0.5 * g_net, 1e-12);
  EXPECT_NEAR(quad.state().velocity.z(), -g_net, 1e-12);
}

TEST(Quadrotor, MotorLagIsFirstOrderAndCommandIsClamped) {
  QuadrotorParams params;
  Quadrotor quad{params};
  const double start = quad.state().motor_rpm[0];
  Eigen::Vector4d command(20000.0, 50000.0, 100.0, 15000.0);
  run(quad, command, 1e-3, 50);
  const Eigen::Vector4d target(20000.0, params.max_rpm, params.min_rpm, 15000.0);
  const double decay = std::exp(-0.05 / params.motor_time_constant);
  for (int i = 0; i < 4; ++i) {
    const double expected = target[i] + (start - target[i]) * decay;
    // RK4 local error ~(dt/tau)^5/120 relative: ~1e-10 of the speed change.
    EXPECT_NEAR(quad.state().motor_rpm[i], expected, 1e-6 * std::abs(start - target[i])) << i;
  }
}

TEST(Quadrotor, MixingInvertsTheRotorWrench) {
  QuadrotorParams params;
  Wrench wrench;
  wrench.thrust = 11.0;
  wrench.moment = Eigen::Vector3d(0.05, -0.08, 0.01);
  const Eigen::Vector4d squared = mixSquaredRpm(params, wrench);
  ASSERT_TRUE((squared.array() > 0.0).all());
  const Wrench back = rotorWrench(params, squared.cwiseSqrt());
  EXPECT_NEAR(back.thrust, wrench.thrust, 1e-12);
  EXPECT_NEAR((back.moment - wrench.moment).norm(), 0.0, 1e-14);
}

// Motors 0 and 1 (on the x axis) faster, 2 and 3 slower with the same total thrust: a pure
// positive yaw moment 4 km h^2 delta, so the vehicle yaws counter-clockwise seen from above.
TEST(Quadrotor, YawMomentSignConvention) {
  QuadrotorParams params;
  Quadrotor quad{params};
  const double h2 = std::pow(params.hoverRpm(), 2);
  const double delta = 0.1;
  const Eigen::Vector4d rpm(std::sqrt(h2 * (1 + delta)), std::sqrt(h2 * (1 + delta)),
                            std::sqrt(h2 * (1 - delta)), std::sqrt(h2 * (1 - delta)));
  QuadrotorState start;
  start.motor_rpm = rpm;
  quad.setState(start);
  const Wrench wrench = rotorWrench(params, rpm);
  EXPECT_NEAR(wrench.thrust, params.mass * params.gravity, 1e-12);
  EXPECT_NEAR(wrench.moment.head<2>().norm(), 0.0, 1e-15);
  const double alpha = 4.0 * params.moment_coefficient * h2 * delta / params.inertia.z();
  ASSERT_GT(alpha, 0.0);
  run(quad, rpm, 1e-3, 200);
  const double t = 0.2;
  EXPECT_NEAR(quad.state().angular_velocity.z(), alpha * t, 1e-9 * alpha);
  const Eigen::Matrix3d rotation = quad.state().attitude.toRotationMatrix();
  EXPECT_NEAR(std::atan2(rotation(1, 0), rotation(0, 0)), 0.5 * alpha * t * t, 1e-9);
  EXPECT_LT(quad.state().position.norm(), 1e-9);  // thrust still balances weight, still level
}

// Motor 2 (+y) faster than motor 3 (-y): positive roll rate, so body z leans towards -y and the
// vehicle accelerates towards -y. Motor 0 (+x) faster than motor 1: the nose rises (negative
// pitch about body y), body z leans towards -x and the vehicle accelerates towards -x.
TEST(Quadrotor, RollAndPitchSignConventions) {
  QuadrotorParams params;
  const double h = params.hoverRpm();
  {
    Quadrotor quad{params};
    const Eigen::Vector4d rpm(h, h, h * 1.01, h * 0.99);
    run(quad, rpm, 1e-3, 100);
    EXPECT_GT(quad.state().angular_velocity.x(), 0.0);
    EXPECT_LT(quad.state().velocity.y(), 0.0);
    // Only the tiny yaw and thrust excess of unequal squares couple into x.
    EXPECT_LT(std::abs(quad.state().velocity.x()), 1e-3 * std::abs(quad.state().velocity.y()));
  }
  {
    Quadrotor quad{params};
    const Eigen::Vector4d rpm(h * 1.01, h * 0.99, h, h);
    run(quad, rpm, 1e-3, 100);
    EXPECT_LT(quad.state().angular_velocity.y(), 0.0);
    EXPECT_LT(quad.state().velocity.x(), 0.0);
    EXPECT_LT(std::abs(quad.state().velocity.y()), 1e-3 * std::abs(quad.state().velocity.x()));
  }
}

QuadrotorState manoeuvreEnd(double dt) {
  QuadrotorParams params;
  Quadrotor quad{params};
  QuadrotorState start;
  start.velocity = Eigen::Vector3d(1.0, -0.5, 0.3);
  start.angular_velocity = Eigen::Vector3d(0.4, -0.3, 0.2);
  start.motor_rpm = Eigen::Vector4d(15000.0, 17000.0, 16000.0, 16500.0);
  quad.setState(start);
  const Eigen::Vector4d command(16800.0, 16000.0, 17200.0, 15800.0);
  const int steps = static_cast<int>(std::lround(0.5 / dt));
  run(quad, command, dt, steps);
  return quad.state();
}

double error(const QuadrotorState& a, const QuadrotorState& b) {
  return (a.position - b.position).norm() + (a.attitude.coeffs() - b.attitude.coeffs()).norm();
}

TEST(Quadrotor, Rk4ConvergesAtFourthOrder) {
  const QuadrotorState reference = manoeuvreEnd(1.0 / 16000.0);
  const double e4 = error(manoeuvreEnd(4e-3), reference);
  const double e2 = error(manoeuvreEnd(2e-3), reference);
  const double e1 = error(manoeuvreEnd(1e-3), reference);
  ASSERT_GT(e1, 1e-13) << "errors at roundoff level: the manoeuvre is not demanding enough";
  EXPECT_NEAR(e4 / e2, 16.0, 3.0) << e4 << " " << e2;
  EXPECT_NEAR(e2 / e1, 16.0, 3.0) << e2 << " " << e1;
}

TEST(Quadrotor, QuaternionStaysUnitWhileTumbling) {
  QuadrotorParams params;
  Quadrotor quad{params};
  QuadrotorState start;
  start.angular_velocity = Eigen::Vector3d(8.0, -5.0, 3.0);
  quad.setState(start);
  DisturbanceSet none;
  const Eigen::Vector4d rpm(30000.0, 2000.0, 25000.0, 5000.0);
  for (int i = 0; i < 2000; ++i) {
    none.beginStep(i * 1e-3, 1e-3);
    quad.step(1e-3, rpm, none);
    ASSERT_NEAR(quad.state().attitude.norm(), 1.0, 1e-14) << "step " << i;
  }
}

TEST(Quadrotor, RejectsBadStateAndStep) {
  Quadrotor quad{QuadrotorParams()};
  QuadrotorState bad;
  bad.attitude = Eigen::Quaterniond(0.0, 0.0, 0.0, 0.0);
  EXPECT_THROW(quad.setState(bad), std::invalid_argument);
  bad = QuadrotorState();
  bad.velocity.x() = std::nan("");
  EXPECT_THROW(quad.setState(bad), std::invalid_argument);
  DisturbanceSet none;
  EXPECT_THROW(quad.step(0.0, Eigen::Vector4d::Constant(1e4), none), std::invalid_argument);
  EXPECT_THROW(quad.step(1e-3, Eigen::Vector4d::Constant(std::nan("")), none),
               std::invalid_argument);
}

}  // namespace
