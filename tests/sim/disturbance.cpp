// Disturbances: delivered impulse, drag against closed forms (terminal speed, relaxation to the
// wind), fan regions, and the statistics and seeding of the gust processes.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "cmpcc/sim/disturbance.hpp"
#include "cmpcc/sim/quadrotor.hpp"
#include "cmpcc/sim/simulator.hpp"

namespace {

using cmpcc::sim::applyMismatch;
using cmpcc::sim::DisturbanceSet;
using cmpcc::sim::DisturbanceSpec;
using cmpcc::sim::FanDisturbance;
using cmpcc::sim::GustDisturbance;
using cmpcc::sim::ImpulseDisturbance;
using cmpcc::sim::Quadrotor;
using cmpcc::sim::QuadrotorParams;
using cmpcc::sim::QuadrotorState;
using cmpcc::sim::Region;
using cmpcc::sim::RegionShape;

// Hover motors on a level vehicle: thrust cancels gravity exactly and no moment arises, so only
// the disturbances move it.
void hover(Quadrotor& quad, DisturbanceSet& disturbances, double dt, int steps) {
  const Eigen::Vector4d rpm = Eigen::Vector4d::Constant(quad.params().hoverRpm());
  for (int i = 0; i < steps; ++i) {
    disturbances.beginStep(i * dt, dt);
    quad.step(dt, rpm, disturbances);
  }
}

TEST(Impulse, DeliversForceTimesDurationOffTheStepGrid) {
  QuadrotorParams params;
  params.drag_coefficient = 0.0;
  Quadrotor quad{params};
  DisturbanceSpec spec;
  const Eigen::Vector3d force(2.0, -1.0, 0.5);
  spec.impulses.push_back({force, 0.0305, 0.1});  // neither edge on the 1 ms grid
  DisturbanceSet disturbances(spec);
  const double dt = 1e-3;
  hover(quad, disturbances, dt, 300);

  const Eigen::Vector3d expected_velocity = force * 0.1 / params.mass;
  EXPECT_LT((quad.state().velocity - expected_velocity).norm(), 1e-12);
  // Averaging over a step moves each partial piece of the force by < dt/2, so the position
  // differs from the exact boxcar by at most |F|/m * dt^2.
  const Eigen::Vector3d expected_position = expected_velocity * (0.3 - 0.0305 - 0.05);
  EXPECT_LT((quad.state().position - expected_position).norm(),
            force.norm() / params.mass * dt * dt);
  EXPECT_GT((quad.state().position - expected_position).norm(), 0.0);
}

TEST(Impulse, StepAverageInsideAndOutside) {
  DisturbanceSpec spec;
  spec.impulses.push_back({Eigen::Vector3d(3.0, 0.0, 0.0), 1.0, 0.5});
  spec.impulses.push_back({Eigen::Vector3d(0.0, 1.0, 0.0), 1.2, 0.0});  // zero duration: nothing
  DisturbanceSet set(spec);
  set.beginStep(0.5, 0.1);
  EXPECT_EQ(set.force().norm(), 0.0);
  set.beginStep(0.96, 0.08);  // half the step inside
  EXPECT_NEAR(set.force().x(), 1.5, 1e-12);
  set.beginStep(1.2, 0.01);
  EXPECT_NEAR((set.force() - Eigen::Vector3d(3.0, 0.0, 0.0)).norm(), 0.0, 1e-12);
  set.beginStep(1.5, 0.01);  // the window is half-open
  EXPECT_EQ(set.force().norm(), 0.0);
}

// Constant horizontal force F against drag c v^2: v = sqrt(F/c) tanh(t sqrt(F c) / m).
TEST(Drag, TerminalSpeedUnderConstantForce) {
  QuadrotorParams params;
  Quadrotor quad{params};
  DisturbanceSpec spec;
  spec.impulses.push_back({Eigen::Vector3d(1.0, 0.0, 0.0), 0.0, 1000.0});
  DisturbanceSet disturbances(spec);
  const double c = params.drag_coefficient;
  const double terminal = std::sqrt(1.0 / c);
  EXPECT_NEAR(terminal, 6.862, 1e-3);
  const double rate = std::sqrt(c) / params.mass;
  hover(quad, disturbances, 1e-3, 5000);
  EXPECT_NEAR(quad.state().velocity.x(), terminal * std::tanh(rate * 5.0), 1e-8);
  hover(quad, disturbances, 1e-3, 35000);  // restarts the clock at 0: the force is constant
  EXPECT_NEAR(quad.state().velocity.x(), terminal * std::tanh(rate * 40.0), 1e-8);
  EXPECT_NEAR(quad.state().velocity.x(), terminal, 1e-3 * terminal);
  EXPECT_LT(quad.state().velocity.tail<2>().norm(), 1e-12);
}

// In a constant wind w the air-relative velocity u = v - w obeys du/dt = -(c/m)|u| u, so
// u(t) = u0 / (1 + (c/m)|u0| t): the vehicle is carried towards the wind speed.
TEST(Drag, ActsOnAirRelativeVelocityInConstantWind) {
  QuadrotorParams params;
  Quadrotor quad{params};
  DisturbanceSpec spec;
  spec.constant_wind = Eigen::Vector3d(3.0, -2.0, 0.0);
  DisturbanceSet disturbances(spec);
  hover(quad, disturbances, 1e-3, 2000);
  const Eigen::Vector3d u0 = -spec.constant_wind;
  const Eigen::Vector3d u = u0 / (1.0 + params.drag_coefficient / params.mass * u0.norm() * 2.0);
  EXPECT_LT((quad.state().velocity - spec.constant_wind - u).norm(), 1e-9);
}

TEST(Mismatch, ScalesTrueMassAndDrag) {
  QuadrotorParams nominal;
  const QuadrotorParams truth = applyMismatch(nominal, {1.2, 0.5});
  EXPECT_DOUBLE_EQ(truth.mass, 1.2 * nominal.mass);
  EXPECT_DOUBLE_EQ(truth.drag_coefficient, 0.5 * nominal.drag_coefficient);
  EXPECT_EQ(truth.inertia, nominal.inertia);
  EXPECT_THROW(applyMismatch(nominal, {0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(applyMismatch(nominal, {1.0, -0.1}), std::invalid_argument);
}

TEST(Mismatch, MotorFactorScalesThrustCoefficientOnly) {
  QuadrotorParams nominal;
  const QuadrotorParams truth = applyMismatch(nominal, {1.0, 1.0, 0.95});
  EXPECT_DOUBLE_EQ(truth.thrust_coefficient, 0.95 * nominal.thrust_coefficient);
  EXPECT_EQ(truth.moment_coefficient, nominal.moment_coefficient);
  // A weaker motor needs sqrt(1 / 0.95) times the nominal hover speed.
  EXPECT_NEAR(truth.hoverRpm() / nominal.hoverRpm(), std::sqrt(1.0 / 0.95), 1e-12);
  EXPECT_THROW(applyMismatch(nominal, {1.0, 1.0, 0.0}), std::invalid_argument);
}

Region box() {
  Region region;
  region.shape = RegionShape::box;
  region.box_min = Eigen::Vector3d(1.0, -1.0, 0.0);
  region.box_max = Eigen::Vector3d(2.0, 1.0, 2.0);
  return region;
}

Region cylinder() {
  Region region;
  region.shape = RegionShape::cylinder;
  region.axis_point = Eigen::Vector3d(0.0, 0.0, 0.0);
  region.axis_direction = Eigen::Vector3d(1.0, 1.0, 0.0);  // not unit on purpose
  region.radius = 0.5;
  region.length = 3.0;
  return region;
}

TEST(Fan, RegionMembership) {
  const Region b = box();
  EXPECT_TRUE(b.contains(Eigen::Vector3d(1.5, 0.0, 1.0)));
  EXPECT_TRUE(b.contains(Eigen::Vector3d(1.0, -1.0, 0.0)));  // closed: the corner counts
  EXPECT_FALSE(b.contains(Eigen::Vector3d(0.999, 0.0, 1.0)));
  EXPECT_FALSE(b.contains(Eigen::Vector3d(1.5, 0.0, 2.001)));

  const Region c = cylinder();
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 1.0, 0.0).normalized();
  const Eigen::Vector3d side = Eigen::Vector3d::UnitZ();
  EXPECT_TRUE(c.contains(1.0 * axis + 0.49 * side));
  EXPECT_FALSE(c.contains(1.0 * axis + 0.51 * side));
  EXPECT_TRUE(c.contains(2.99 * axis));
  EXPECT_FALSE(c.contains(3.01 * axis));   // beyond the far disc
  EXPECT_FALSE(c.contains(-0.01 * axis));  // behind the fan
  // Inside the x-y box of the end points but off the axis by 0.6 m: outside.
  EXPECT_FALSE(
      c.contains(Eigen::Vector3d(1.0, 1.0, 0.0) + 0.6 * Eigen::Vector3d(1, -1, 0).normalized()));
}

TEST(Fan, ForceOnlyInsideItsRegion) {
  DisturbanceSpec spec;
  spec.fans.push_back({box(), Eigen::Vector3d(0.0, 4.0, 0.0)});
  spec.fans.push_back({cylinder(), Eigen::Vector3d(0.0, 0.0, 2.0)});
  const DisturbanceSet set(spec);
  EXPECT_EQ(set.windAt(Eigen::Vector3d(1.5, 0.0, 1.0)), Eigen::Vector3d(0.0, 4.0, 0.0));
  EXPECT_EQ(set.windAt(Eigen::Vector3d(0.5, 0.5, 0.0)), Eigen::Vector3d(0.0, 0.0, 2.0));
  EXPECT_EQ(set.windAt(Eigen::Vector3d(-3.0, 0.0, 1.0)), Eigen::Vector3d::Zero());

  QuadrotorParams params;
  // At rest outside both regions: nothing moves it, exactly.
  Quadrotor outside{params};
  QuadrotorState start;
  start.motor_rpm.setConstant(params.hoverRpm());
  start.position = Eigen::Vector3d(-3.0, 0.0, 1.0);
  outside.setState(start);
  DisturbanceSet outside_set(spec);
  hover(outside, outside_set, 1e-3, 500);
  EXPECT_EQ(outside.state().velocity, Eigen::Vector3d::Zero());
  // Inside the box: pushed along the fan's wind, c |w|^2 / m initially.
  Quadrotor inside{params};
  start.position = Eigen::Vector3d(1.5, 0.0, 1.0);
  inside.setState(start);
  DisturbanceSet inside_set(spec);
  hover(inside, inside_set, 1e-3, 10);
  const double initial_acceleration = params.drag_coefficient * 16.0 / params.mass;
  EXPECT_NEAR(inside.state().velocity.y(), initial_acceleration * 0.01,
              0.01 * initial_acceleration * 0.01);
  EXPECT_NEAR(inside.state().velocity.x(), 0.0, 1e-15);
}

struct Series {
  std::vector<Eigen::Vector3d> values;
};

Series gustSeries(std::uint64_t seed, double intensity, double tau, double dt, int n) {
  DisturbanceSpec spec;
  spec.gusts.push_back({intensity, tau});
  spec.seed = seed;
  DisturbanceSet set(spec);
  Series series;
  series.values.reserve(n);
  for (int i = 0; i < n; ++i) {
    set.beginStep(i * dt, dt);
    series.values.push_back(set.gustWind());
    EXPECT_EQ(set.windAt(Eigen::Vector3d(5.0, 1.0, 2.0)), set.gustWind());
  }
  return series;
}

// Over T = 2000 s with tau = 0.5 s: the time average has std sigma sqrt(2 tau / T) = 0.022 sigma
// and the sample std a relative std of about sqrt(tau / T) ~ 0.016; bounds are about 5 of those.
TEST(Gusts, StationaryStatisticsMatchIntensityAndCorrelationTime) {
  const double sigma = 1.5, tau = 0.5, dt = 0.01;
  const int n = 200000;
  const Series series = gustSeries(42, sigma, tau, dt, n);
  const int lag = static_cast<int>(tau / dt);
  for (int axis = 0; axis < 3; ++axis) {
    double sum = 0.0, sum_sq = 0.0, sum_lag = 0.0, cross = 0.0;
    for (int i = 0; i < n; ++i) {
      const double x = series.values[i][axis];
      sum += x;
      sum_sq += x * x;
      if (i + lag < n) sum_lag += x * series.values[i + lag][axis];
      cross += x * series.values[i][(axis + 1) % 3];
    }
    const double mean = sum / n;
    const double variance = sum_sq / n - mean * mean;
    EXPECT_NEAR(mean, 0.0, 0.11 * sigma) << "axis " << axis;
    EXPECT_NEAR(std::sqrt(variance), sigma, 0.08 * sigma) << "axis " << axis;
    const double autocorrelation = (sum_lag / (n - lag)) / variance;
    EXPECT_NEAR(autocorrelation, std::exp(-1.0), 0.06) << "axis " << axis;
    EXPECT_NEAR(cross / n / variance, 0.0, 0.1) << "axes are independent";
  }
}

TEST(Gusts, SameSeedSameSequenceDifferentSeedDifferent) {
  const Series a = gustSeries(7, 2.0, 1.0, 1e-3, 1000);
  const Series b = gustSeries(7, 2.0, 1.0, 1e-3, 1000);
  const Series c = gustSeries(8, 2.0, 1.0, 1e-3, 1000);
  int differing = 0;
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(a.values[i], b.values[i]) << i;  // bit for bit
    if (a.values[i] != c.values[i]) ++differing;
  }
  EXPECT_EQ(differing, 1000);
}

TEST(Gusts, CombineWithConstantWindAndHoldWithinAStep) {
  DisturbanceSpec spec;
  spec.constant_wind = Eigen::Vector3d(1.0, 0.0, 0.0);
  spec.gusts.push_back({0.5, 0.2});
  spec.gusts.push_back({0.5, 2.0});
  DisturbanceSet set(spec);
  set.beginStep(0.0, 0.01);
  const Eigen::Vector3d first = set.gustWind();
  set.beginStep(0.0, 0.01);  // same time again: no advance
  EXPECT_EQ(set.gustWind(), first);
  EXPECT_EQ(set.windAt(Eigen::Vector3d::Zero()), spec.constant_wind + first);
  set.beginStep(0.01, 0.01);
  EXPECT_NE(set.gustWind(), first);
}

// The messages are the description's (disturbance_fields.hpp): the entry as the scenario file
// spells it, the value in the shortest round-trip form and the range.
std::string validationMessage(const DisturbanceSpec& spec) {
  try {
    spec.validate();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "accepted";
}

TEST(DisturbanceSpec, ValidateNamesTheEntry) {
  DisturbanceSpec spec;
  spec.fans.push_back({cylinder(), Eigen::Vector3d::Zero()});
  spec.fans.push_back({cylinder(), Eigen::Vector3d::Zero()});
  spec.fans[1].region.radius = -2.0;
  EXPECT_THROW(DisturbanceSet{spec}, std::invalid_argument);
  EXPECT_EQ(validationMessage(spec), "DisturbanceSpec.fans[1].cylinder.radius: -2 is not > 0");
  spec = DisturbanceSpec();
  spec.gusts.push_back({1.0, 0.0});
  EXPECT_EQ(validationMessage(spec), "DisturbanceSpec.gusts[0].correlation_time: 0 is not > 0");
  spec = DisturbanceSpec();
  Region inverted = box();
  std::swap(inverted.box_min, inverted.box_max);
  spec.fans.push_back({inverted, Eigen::Vector3d::Zero()});
  EXPECT_NE(validationMessage(spec).find("DisturbanceSpec.fans[0].box.max: "), std::string::npos)
      << validationMessage(spec);
  spec = DisturbanceSpec();
  spec.impulses.push_back({Eigen::Vector3d(std::nan(""), 0, 0), 0.0, 1.0});
  EXPECT_EQ(validationMessage(spec),
            "DisturbanceSpec.impulses[0].force: nan,0,0 is not a finite number (x)");
  // 1e-9 N s over a negative duration: the number as it was given, not 0.000000.
  spec.impulses[0] = {Eigen::Vector3d(1e-9, 0, 0), 0.0, -1e-9};
  EXPECT_EQ(validationMessage(spec), "DisturbanceSpec.impulses[0].duration: -1e-09 is not >= 0");
  spec.impulses[0] = {Eigen::Vector3d(0, 1000.5, 0), 0.0, 0.1};
  EXPECT_EQ(validationMessage(spec),
            "DisturbanceSpec.impulses[0].force: 0,1000.5,0 is not in [-1000, 1000] (y)");
  spec.impulses[0].force.y() = 1000.0;  // the bound itself is allowed
  EXPECT_EQ(validationMessage(spec), "accepted");
  spec.mismatch.drag_factor = 0.0;  // no drag: allowed; no mass: not
  spec.mismatch.mass_factor = 0.0;
  EXPECT_EQ(validationMessage(spec), "DisturbanceSpec.mismatch.mass_factor: 0 is not > 0");
}

}  // namespace

namespace cmpcc::sim {
namespace {

TEST(OperatorWind, AddsToTheSpecsWindFromWhenItIsSet) {
  DisturbanceSpec spec;
  spec.constant_wind = Eigen::Vector3d(1.0, 0.0, 0.0);
  DisturbanceSet disturbances(spec);
  disturbances.beginStep(0.0, 1e-3);
  EXPECT_EQ(disturbances.windAt(Eigen::Vector3d::Zero()), Eigen::Vector3d(1.0, 0.0, 0.0));
  disturbances.setOperatorWind(Eigen::Vector3d(0.0, 4.0, -0.5));
  EXPECT_EQ(disturbances.windAt(Eigen::Vector3d::Zero()), Eigen::Vector3d(1.0, 4.0, -0.5));
  EXPECT_THROW(disturbances.setOperatorWind(Eigen::Vector3d(NAN, 0.0, 0.0)), std::invalid_argument);
  // Through the simulator: a hovering vehicle is pushed downwind.
  Simulator still(SimulatorSettings{}, Eigen::Vector3d(0.0, 0.0, 1.0));
  Simulator windy(SimulatorSettings{}, Eigen::Vector3d(0.0, 0.0, 1.0));
  windy.setOperatorWind(Eigen::Vector3d(0.0, 8.0, 0.0));
  for (int step = 0; step < 500; ++step) {
    still.step();
    windy.step();
  }
  EXPECT_LT(still.state().position.y(), 1e-9);
  EXPECT_GT(windy.state().position.y(), 1e-3);
  EXPECT_EQ(windy.lastStep().wind, Eigen::Vector3d(0.0, 8.0, 0.0));
}

}  // namespace
}  // namespace cmpcc::sim
