// The closed loop as a whole: bit-for-bit determinism, no heap allocation per step, logging of
// the applied disturbances, and the effect of odometry delay on the loop.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "cmpcc/sim/simulator.hpp"
#include "support/allocation_counter.hpp"

namespace {

using cmpcc::sim::FanDisturbance;
using cmpcc::sim::PositionCommand;
using cmpcc::sim::QuadrotorState;
using cmpcc::sim::Region;
using cmpcc::sim::RegionShape;
using cmpcc::sim::Simulator;
using cmpcc::sim::SimulatorSettings;

// Everything random and everything stateful switched on.
SimulatorSettings busySettings() {
  SimulatorSettings settings;
  settings.odometry.position_noise_std = 0.01;
  settings.odometry.velocity_noise_std = 0.02;
  settings.odometry.attitude_noise_std = 0.002;
  settings.odometry.delay = 0.01;
  settings.disturbances.gusts.push_back({0.8, 0.4});
  settings.disturbances.constant_wind = Eigen::Vector3d(1.0, 0.5, 0.0);
  settings.disturbances.impulses.push_back({Eigen::Vector3d(0.0, 2.0, 0.0), 0.5, 0.2});
  Region region;
  region.shape = RegionShape::cylinder;
  region.axis_point = Eigen::Vector3d(1.0, 0.0, 0.0);
  region.axis_direction = Eigen::Vector3d(0.0, 0.0, 1.0);
  region.radius = 0.5;
  region.length = 3.0;
  settings.disturbances.fans.push_back({region, Eigen::Vector3d(0.0, 0.0, 3.0)});
  settings.disturbances.mismatch = {1.1, 1.3};
  settings.controller.integral_gain = Eigen::Vector3d(1.0, 1.0, 2.0);
  return settings;
}

QuadrotorState flyCircle(const SimulatorSettings& settings, int steps) {
  Simulator sim(settings, Eigen::Vector3d(2.0, 0.0, 1.0));
  for (int i = 0; i < steps; ++i) {
    const double t = sim.time();
    PositionCommand command;
    command.position = Eigen::Vector3d(2.0 * std::cos(t), 2.0 * std::sin(t), 1.0);
    command.velocity = Eigen::Vector3d(-2.0 * std::sin(t), 2.0 * std::cos(t), 0.0);
    command.acceleration = -Eigen::Vector3d(command.position.x(), command.position.y(), 0.0);
    command.yaw = 0.3 * t;
    sim.setCommand(command);
    sim.step();
  }
  return sim.state();
}

bool sameBits(const QuadrotorState& a, const QuadrotorState& b) {
  return std::memcmp(a.position.data(), b.position.data(), sizeof(double) * 3) == 0 &&
         std::memcmp(a.velocity.data(), b.velocity.data(), sizeof(double) * 3) == 0 &&
         std::memcmp(a.attitude.coeffs().data(), b.attitude.coeffs().data(), sizeof(double) * 4) ==
             0 &&
         std::memcmp(a.angular_velocity.data(), b.angular_velocity.data(), sizeof(double) * 3) ==
             0 &&
         std::memcmp(a.motor_rpm.data(), b.motor_rpm.data(), sizeof(double) * 4) == 0;
}

TEST(Simulator, SameSeedsGiveIdenticalBits) {
  const SimulatorSettings settings = busySettings();
  const QuadrotorState a = flyCircle(settings, 3000);
  const QuadrotorState b = flyCircle(settings, 3000);
  EXPECT_TRUE(sameBits(a, b));
  ASSERT_TRUE(a.position.allFinite());
  EXPECT_LT((a.position - Eigen::Vector3d(2.0 * std::cos(3.0), 2.0 * std::sin(3.0), 1.0)).norm(),
            0.5)
      << "still flying the circle";

  SimulatorSettings other_gusts = settings;
  other_gusts.disturbances.seed = 2;
  EXPECT_FALSE(sameBits(a, flyCircle(other_gusts, 3000)));
  SimulatorSettings other_noise = settings;
  other_noise.odometry.seed = 8;
  EXPECT_FALSE(sameBits(a, flyCircle(other_noise, 3000)));
}

TEST(Simulator, TheAllocationCounterSeesVectorsAndEigenBuffers) {
  long before = cmpcc::test::allocationCount();
  {
    std::vector<double> values(100, 1.0);
    ASSERT_EQ(values.size(), 100u);
  }
  EXPECT_GE(cmpcc::test::allocationCount() - before, 1);
  if (!cmpcc::test::countsMalloc()) GTEST_SKIP() << "malloc is not interposed (sanitizer build)";
  before = cmpcc::test::allocationCount();
  {
    const Eigen::VectorXd values = Eigen::VectorXd::Ones(30);
    ASSERT_DOUBLE_EQ(values.sum(), 30.0);
  }
  EXPECT_GE(cmpcc::test::allocationCount() - before, 1);
}

TEST(Simulator, NoHeapAllocationPerStep) {
  Simulator sim(busySettings(), Eigen::Vector3d(0.0, 0.0, 1.0));
  PositionCommand command;
  command.position = Eigen::Vector3d(1.0, 0.5, 1.5);
  const long before = cmpcc::test::allocationCount();
  for (int i = 0; i < 2000; ++i) {
    command.yaw = 1e-3 * i;
    sim.setCommand(command);
    sim.step();
  }
  EXPECT_EQ(cmpcc::test::allocationCount() - before, 0);
  EXPECT_GT(sim.odometryCount(), 700u);
}

TEST(Simulator, LogsTheAppliedDisturbance) {
  SimulatorSettings settings;
  settings.disturbances.impulses.push_back({Eigen::Vector3d(1.5, 0.0, -0.5), 0.1, 0.05});
  Simulator sim(settings, Eigen::Vector3d(0.0, 0.0, 1.0));
  Eigen::Vector3d delivered = Eigen::Vector3d::Zero();
  for (int i = 0; i < 300; ++i) {
    sim.step();
    delivered += sim.lastStep().external_force * settings.dt;
    EXPECT_EQ(sim.lastStep().wind, Eigen::Vector3d::Zero());
    EXPECT_LT((sim.lastStep().disturbance_force - sim.lastStep().external_force).norm(), 1e-15)
        << "in still air the drag is the vehicle's own, not a disturbance";
  }
  EXPECT_LT((delivered - Eigen::Vector3d(1.5, 0.0, -0.5) * 0.05).norm(), 1e-12);
  EXPECT_NEAR(sim.time(), 0.3, 1e-12);
}

TEST(Simulator, OdometryFeedsThePositionLoop) {
  // The same step with truth feedback and with 400 Hz odometry delayed by 60 ms: the delay adds
  // phase lag, so the delayed loop overshoots where the undelayed one does not (and at 150 ms
  // the loop no longer settles).
  auto overshoot = [](bool use_odometry, double delay) {
    SimulatorSettings settings;
    settings.position_loop_uses_odometry = use_odometry;
    settings.odometry.delay = delay;
    Simulator sim(settings, Eigen::Vector3d(0.0, 0.0, 1.0));
    PositionCommand command;
    command.position = Eigen::Vector3d(1.0, 0.0, 1.0);
    sim.setCommand(command);
    double furthest = 0.0;
    for (int i = 0; i < 8000; ++i) {
      sim.step();
      furthest = std::max(furthest, sim.state().position.x());
    }
    EXPECT_NEAR(sim.state().position.x(), 1.0, 1e-4);
    return furthest - 1.0;
  };
  EXPECT_LT(overshoot(false, 0.0), 1e-3);
  EXPECT_LT(overshoot(true, 0.0), 1e-3);
  EXPECT_GT(overshoot(true, 0.06), 0.01);  // measured 2.0 cm
}

TEST(Simulator, ValidatesSettingsAndCommands) {
  SimulatorSettings settings;
  settings.dt = 0.0;
  EXPECT_THROW(Simulator{settings}, std::invalid_argument);
  settings = SimulatorSettings();
  settings.disturbances.mismatch.mass_factor = -1.0;
  EXPECT_THROW(Simulator{settings}, std::invalid_argument);
  Simulator sim{SimulatorSettings()};
  PositionCommand command;
  command.velocity.y() = std::nan("");
  EXPECT_THROW(sim.setCommand(command), std::invalid_argument);
  EXPECT_THROW(sim.step(-1e-3), std::invalid_argument);
}

TEST(Simulator, StartsHoveringAtTheRequestedPose) {
  SimulatorSettings settings;
  settings.disturbances.mismatch.mass_factor = 1.3;
  Simulator sim(settings, Eigen::Vector3d(1.0, 2.0, 3.0), 0.7);
  EXPECT_NEAR(sim.state().motor_rpm[0], sim.trueVehicle().hoverRpm(), 1e-9);
  EXPECT_NEAR(sim.command().yaw, 0.7, 1e-12);
  EXPECT_EQ(sim.command().position, Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(sim.odometryCount(), 0u);
  sim.step();
  EXPECT_TRUE(sim.newOdometry());
  EXPECT_EQ(sim.odometryCount(), 1u);
}

}  // namespace
