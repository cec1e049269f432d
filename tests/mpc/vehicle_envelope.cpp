// The vehicle envelope: the bound on the command (altitude first, then the tilt cone), the MPC's
// acceleration bounds it gives, and inside the controller on a point mass that gets only the
// bounded command: the observer does not read what the envelope cut as a push; and with the
// envelope off, a vehicle whose own position loop cuts the command the same way.

#include "cmpcc/mpc/vehicle_envelope.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "cmpcc/mpc/controller.hpp"
#include "test_track.hpp"

namespace cmpcc {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

VehicleEnvelope simulatedLike() {
  VehicleEnvelope envelope;
  envelope.enabled = true;
  envelope.min_thrust_acceleration = 4.905;
  envelope.max_thrust_acceleration = 44.9;
  return envelope;
}

double tiltOf(const VehicleEnvelope& envelope, const Eigen::Vector3d& command) {
  return std::atan2(command.head<2>().norm(), command.z() + envelope.gravity);
}

TEST(VehicleEnvelope, ACommandInsideIsReturnedBitForBit) {
  const VehicleEnvelope envelope = simulatedLike();
  const Eigen::Vector3d command(3.1, -2.7, 1.3);
  bool limited = true;
  const Eigen::Vector3d result = envelope.limit(command, &limited);
  EXPECT_FALSE(limited);
  EXPECT_EQ(result, command);
}

TEST(VehicleEnvelope, AltitudeFirstThenTheHorizontalPartIsScaledToTheTiltCone) {
  const VehicleEnvelope envelope = simulatedLike();
  // 17 m/s^2 horizontally (run 126's command) at hover: kept vertical, horizontal cut to
  // g tan(60 deg) = 16.99 in its own direction.
  const Eigen::Vector3d command(-14.0, 10.1, -0.8);
  bool limited = false;
  const Eigen::Vector3d result = envelope.limit(command, &limited);
  EXPECT_TRUE(limited);
  EXPECT_EQ(result.z(), command.z());
  EXPECT_NEAR(tiltOf(envelope, result), envelope.max_tilt, 1e-12);
  EXPECT_NEAR(result.head<2>().normalized().dot(command.head<2>().normalized()), 1.0, 1e-12);
  // Asking for free fall: the vertical thrust is held at its least, the tilt within the cone.
  const Eigen::Vector3d falling = envelope.limit(Eigen::Vector3d(5.0, 0.0, -9.0), &limited);
  EXPECT_TRUE(limited);
  EXPECT_NEAR(falling.z() + envelope.gravity, envelope.min_thrust_acceleration, 1e-12);
  EXPECT_LE(tiltOf(envelope, falling), envelope.max_tilt + 1e-12);
  // More thrust than the motors give: the vertical part at most the largest thrust, and the
  // whole within it.
  const Eigen::Vector3d climbing = envelope.limit(Eigen::Vector3d(20.0, 0.0, 40.0), &limited);
  EXPECT_TRUE(limited);
  EXPECT_LE((climbing + Eigen::Vector3d(0.0, 0.0, envelope.gravity)).norm(),
            envelope.max_thrust_acceleration * (1.0 + 1e-12));
  EXPECT_LE(tiltOf(envelope, climbing), envelope.max_tilt + 1e-12);
}

TEST(VehicleEnvelope, TheBoundsAreTheEnvelopeMinusTheDisturbanceWithAFloor) {
  const VehicleEnvelope envelope = simulatedLike();
  const Eigen::Vector3d limit(10.0, 10.0, 10.0);
  Eigen::Vector3d lower;
  Eigen::Vector3d upper;
  // Undisturbed: the cone's radius at hover (17 m/s^2) is beyond the MPC's 10 horizontally;
  // vertically at least half the weight of thrust: a_z >= -4.905.
  envelope.accelerationBounds(Eigen::Vector3d::Zero(), limit, lower, upper);
  EXPECT_EQ(lower.head<2>(), Eigen::Vector2d(-10.0, -10.0));
  EXPECT_EQ(upper.head<2>(), Eigen::Vector2d(10.0, 10.0));
  EXPECT_NEAR(lower.z(), 4.905 - 9.81, 1e-12);
  EXPECT_EQ(upper.z(), 10.0);
  // A push of 8 m/s^2 along x: braking against it leaves 17 - 8 = 9 (the command a - d = -17).
  const double radius = 9.81 * std::tan(envelope.max_tilt);
  envelope.accelerationBounds(Eigen::Vector3d(-8.0, 0.0, 0.0), limit, lower, upper);
  EXPECT_NEAR(upper.x(), -8.0 + radius, 1e-12);
  EXPECT_EQ(lower.x(), -10.0);
  // An upward push of 3 m/s^2: less thrust holds altitude, a smaller cone (11.8 m/s^2).
  envelope.accelerationBounds(Eigen::Vector3d(0.0, 0.0, 3.0), Eigen::Vector3d::Constant(20.0),
                              lower, upper);
  EXPECT_NEAR(upper.x(), (9.81 - 3.0) * std::tan(envelope.max_tilt), 1e-12);
  EXPECT_NEAR(lower.z(), 4.905 - 9.81 + 3.0, 1e-12);
  // A push the envelope cannot hold against: the floor keeps +-1 m/s^2 either way.
  envelope.accelerationBounds(Eigen::Vector3d(30.0, 0.0, -40.0), limit, lower, upper);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_LE(lower(axis), -envelope.min_acceleration_bound) << axis;
    EXPECT_GE(upper(axis), envelope.min_acceleration_bound) << axis;
    EXPECT_GE(lower(axis), -limit(axis)) << axis;
    EXPECT_LE(upper(axis), limit(axis)) << axis;
  }
}

TEST(VehicleEnvelope, ValidateNamesTheField) {
  const auto message = [](VehicleEnvelope envelope) -> std::string {
    try {
      envelope.validate();
    } catch (const std::invalid_argument& error) {
      return error.what();
    }
    return "";
  };
  EXPECT_EQ(message(VehicleEnvelope{}), "");
  EXPECT_EQ(message(simulatedLike()), "");
  VehicleEnvelope tilt;
  tilt.max_tilt = 1.6;
  EXPECT_NE(message(tilt).find("max_tilt"), std::string::npos);
  VehicleEnvelope low;
  low.min_thrust_acceleration = 10.0;
  EXPECT_NE(message(low).find("min_thrust_acceleration"), std::string::npos);
  VehicleEnvelope weak;
  weak.max_thrust_acceleration = 15.0;  // cannot hold altitude at 60 degrees
  EXPECT_NE(message(weak).find("max_thrust_acceleration"), std::string::npos);
  VehicleEnvelope floor;
  floor.min_acceleration_bound = 0.0;
  EXPECT_NE(message(floor).find("min_acceleration_bound"), std::string::npos);
  ControllerSettings settings;
  settings.envelope.max_tilt = -1.0;
  EXPECT_THROW(settings.validate(), std::invalid_argument);
}

// A point mass that gets only what the envelope lets through (and no disturbance) flies the
// figure-eight under a 3 degree tilt limit, which cuts the plan's command in the turns.
struct EnvelopeLoop {
  double max_command_tilt = 0.0;
  double max_estimate = 0.0;
  double max_plan_horizontal = 0.0;
  int limited_samples = 0;
};

EnvelopeLoop flyWithin(bool envelope_on) {
  const Trajectory reference = scenario::figureEightReference();
  const Corridor corridor = scenario::figureEightCorridor();
  ControllerSettings settings;
  settings.envelope.enabled = envelope_on;
  settings.envelope.max_tilt = 3.0 * kDegree;
  settings.envelope.max_thrust_acceleration = 44.9;
  settings.envelope.min_acceleration_bound = 0.25;
  CmpccController controller(reference, corridor, settings);
  const VehicleEnvelope& envelope = settings.envelope;
  const double dt = settings.mpc.dt;
  const int substeps = 50;
  StateEstimate estimate{reference.position(0.0), reference.velocity(0.0)};
  EnvelopeLoop loop;
  double time = 0.0;
  for (int step = 0; step < 100; ++step) {
    const TrajectoryPlan& plan = controller.step(time, estimate);
    loop.max_estimate =
        std::max(loop.max_estimate, controller.disturbanceObserver().estimate().norm());
    for (int k = 1; k <= plan.horizon(); ++k) {
      const MpcState& state = plan.state(k);
      loop.max_plan_horizontal = std::max(
          {loop.max_plan_horizontal, std::abs(state(kAxisX + 2)), std::abs(state(kAxisY + 2))});
    }
    // The vehicle: exactly what is sent (the envelope's bound, or all of it without), held
    // over 1 ms.
    const double h = dt / substeps;
    for (int i = 0; i < substeps; ++i) {
      const PlanSample sample = plan.sample(time + (i + 0.5) * h);
      const Eigen::Vector3d sent =
          envelope_on ? sample.feedforward_acceleration : envelope.limit(sample.acceleration);
      loop.limited_samples += sample.feedforward_limited ? 1 : 0;
      loop.max_command_tilt = std::max(loop.max_command_tilt, tiltOf(envelope, sent));
      estimate.position += estimate.velocity * h + 0.5 * sent * h * h;
      estimate.velocity += sent * h;
    }
    time += dt;
  }
  return loop;
}

TEST(VehicleEnvelope, InTheControllerTheObserverIsFedWhatTheVehicleCouldDo) {
  const EnvelopeLoop on = flyWithin(true);
  const EnvelopeLoop off = flyWithin(false);
  std::printf(
      "3 deg: estimate up to %.3f m/s^2 with the envelope, %.3f without; %d samples cut; "
      "plan |a| per axis up to %.2f, %.2f m/s^2\n",
      on.max_estimate, off.max_estimate, on.limited_samples, on.max_plan_horizontal,
      off.max_plan_horizontal);
  EXPECT_GT(on.limited_samples, 0);
  EXPECT_LE(on.max_command_tilt, 3.0 * kDegree + 1e-9);
  // No push acts: the estimate stays within what the 1 ms hold of the test vehicle and the 5 ms
  // rule of the controller's model differ by.
  EXPECT_LT(on.max_estimate, 0.05);
  // Without the envelope in the controller the same vehicle (which still gets only the bounded
  // command) is read as pushed, and the plan asks for more than the cone: the envelope's
  // bounds keep every planned axis within the cone's radius g tan(3 deg).
  EXPECT_GT(off.max_estimate, 0.5);
  EXPECT_LE(on.max_plan_horizontal, 9.81 * std::tan(3.0 * kDegree) + 1e-6);
  EXPECT_GT(off.max_plan_horizontal, 9.81 * std::tan(3.0 * kDegree) + 0.1);
}

// The vehicle's own position loop cuts the command (as the simulator's does at its tilt cap):
// a point mass whose acceleration follows envelope.limit(command) through a first-order lag of
// `lag` (s) per axis, while the controller's envelope is off and sends the unbounded command.
// The controller models that cut in the observer's residual when model_vehicle_cut is on.
struct PositionLoopCut {
  double max_estimate = 0.0;
  double max_command_tilt = 0.0;
  int limited_samples = 0;
  int cut_samples = 0;
};

PositionLoopCut flyCutByTheVehicle(bool model_cut, bool odometry_rate, double lag) {
  const Trajectory reference = scenario::figureEightReference();
  const Corridor corridor = scenario::figureEightCorridor();
  ControllerSettings settings;
  settings.envelope.max_tilt = 3.0 * kDegree;
  settings.envelope.max_thrust_acceleration = 44.9;
  settings.envelope.model_vehicle_cut = model_cut;
  settings.disturbance_observer.odometry_rate = odometry_rate;
  settings.acceleration_lag.setConstant(lag);
  CmpccController controller(reference, corridor, settings);
  const VehicleEnvelope& envelope = settings.envelope;
  const double dt = settings.mpc.dt;
  // 0.5 ms of hold per sub-step, an odometry sample every 2.5 ms (400 Hz).
  const int substeps = 100;
  const int per_sample = 5;
  const double h = dt / substeps;
  StateEstimate estimate{reference.position(0.0), reference.velocity(0.0)};
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  PositionLoopCut loop;
  double time = 0.0;
  for (int step = 0; step < 100; ++step) {
    const TrajectoryPlan& plan = controller.step(time, estimate);
    for (int i = 0; i < substeps; ++i) {
      const PlanSample sample = plan.sample(time + (i + 0.5) * h);
      bool cut = false;
      const Eigen::Vector3d achieved = envelope.limit(sample.feedforward_acceleration, &cut);
      loop.limited_samples += sample.feedforward_limited ? 1 : 0;
      loop.cut_samples += cut ? 1 : 0;
      loop.max_command_tilt =
          std::max(loop.max_command_tilt, tiltOf(envelope, sample.feedforward_acceleration));
      // a' = (achieved - a) / lag, exactly over the hold (a = achieved without a lag).
      const Eigen::Vector3d start = acceleration;
      const double decay = lag > 0.0 ? std::exp(-h / lag) : 0.0;
      acceleration = achieved + (start - achieved) * decay;
      const Eigen::Vector3d gained =
          lag > 0.0 ? Eigen::Vector3d(achieved * h + (start - achieved) * lag * (1.0 - decay))
                    : Eigen::Vector3d(achieved * h);
      // Position to second order: the mean acceleration over the hold.
      estimate.position += estimate.velocity * h + 0.5 * gained * h;
      estimate.velocity += gained;
      if (odometry_rate && (i + 1) % per_sample == 0 && i + 1 < substeps) {
        controller.observe(time + (i + 1) * h, estimate);
      }
    }
    time += dt;
    loop.max_estimate =
        std::max(loop.max_estimate, controller.disturbanceObserver().estimate().norm());
  }
  return loop;
}

TEST(VehicleEnvelope, ThePositionLoopsCutIsModelledInTheObserverWithoutBoundingTheCommand) {
  for (const bool odometry_rate : {false, true}) {
    for (const double lag : {0.0, 0.04}) {
      SCOPED_TRACE(::testing::Message() << "odometry rate " << odometry_rate << ", lag " << lag);
      const PositionLoopCut on = flyCutByTheVehicle(true, odometry_rate, lag);
      const PositionLoopCut off = flyCutByTheVehicle(false, odometry_rate, lag);
      std::printf(
          "odometry rate %d, lag %.2f s: estimate up to %.4f m/s^2 modelled, %.3f not; %d of "
          "%d samples cut; command tilt up to %.1f deg\n",
          odometry_rate, lag, on.max_estimate, off.max_estimate, on.cut_samples, 100 * 100,
          on.max_command_tilt / kDegree);
      // The command is sent unbounded: beyond the cone, never marked as limited.
      EXPECT_EQ(on.limited_samples, 0);
      EXPECT_GT(on.cut_samples, 0);
      EXPECT_GT(on.max_command_tilt, 3.0 * kDegree + 0.5 * kDegree);
      // No push acts, and the model is exact for this vehicle up to the 0.5 ms hold against the
      // controller's 5 ms midpoint rule (measured up to 1e-4 m/s^2): the estimate stays near 0.
      EXPECT_LT(on.max_estimate, 0.01);
      // Without the model the cut is read as a push and winds the estimate up.
      EXPECT_GT(off.max_estimate, 0.5);
    }
  }
}

// With the envelope bounding the command it models its own cut: model_vehicle_cut changes
// nothing, bit for bit.
TEST(VehicleEnvelope, ModellingTheVehiclesCutHasNoEffectWhenTheEnvelopeBounds) {
  const Trajectory reference = scenario::figureEightReference();
  const Corridor corridor = scenario::figureEightCorridor();
  ControllerSettings settings;
  settings.envelope = simulatedLike();
  settings.envelope.max_tilt = 3.0 * kDegree;
  settings.disturbance_observer.odometry_rate = true;
  settings.acceleration_lag.setConstant(0.04);
  ControllerSettings modelled = settings;
  modelled.envelope.model_vehicle_cut = true;
  CmpccController bounding(reference, corridor, settings);
  CmpccController both(reference, corridor, modelled);
  StateEstimate estimate{reference.position(0.0), reference.velocity(0.0)};
  for (int step = 0; step < 40; ++step) {
    const double time = step * settings.mpc.dt;
    const TrajectoryPlan& a = bounding.step(time, estimate);
    const TrajectoryPlan& b = both.step(time, estimate);
    ASSERT_EQ(a.state(1), b.state(1)) << step;
    const PlanSample sample = a.sample(time + settings.mpc.dt);
    ASSERT_EQ(bounding.disturbanceObserver().estimate(), both.disturbanceObserver().estimate());
    // A vehicle slower than the plan, so that the observer reads a residual.
    estimate.position = sample.position;
    estimate.velocity = 0.9 * sample.velocity;
  }
}

}  // namespace
}  // namespace cmpcc
