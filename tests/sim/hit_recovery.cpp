// The inner-loop lag and what compensating it buys: the simulated vehicle's acceleration lags a
// ramp in commanded acceleration by the derived time, and after a hit that throws CMPCC out of
// the corridor it comes back once and settles, where without the lag compensation the plan and
// the lagging vehicle swing from wall to wall.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/scenario/scenario_flight.hpp"
#include "cmpcc/sim/acceleration_lag.hpp"
#include "cmpcc/sim/flight_metrics.hpp"
#include "cmpcc/sim/flight_run.hpp"
#include "cmpcc/sim/simulator.hpp"
#include "support/build_kind.hpp"
#include "support/measured.hpp"

namespace cmpcc::sim {
namespace {

// Commands the motion of a jerk `jerk` along `axis` from hover, with almost no position and
// velocity feedback (so the response is the inner loops'), and returns how far the vehicle's
// acceleration lags the commanded one after `settle` s: (a_cmd - a) / jerk.
double measuredRampLag(int axis, double jerk, double settle) {
  SimulatorSettings settings;
  settings.position_loop_uses_odometry = false;
  settings.controller.position_gain.setConstant(1e-6);
  settings.controller.velocity_gain.setConstant(1e-6);
  settings.vehicle.drag_coefficient = 0.0;
  const Eigen::Vector3d start(0.0, 0.0, 2.0);
  Simulator simulator(settings, start);
  const Eigen::Vector3d direction = Eigen::Vector3d::Unit(axis);
  const double dt = settings.dt;
  const double half_window = 0.005;
  Eigen::Vector3d velocity_before = Eigen::Vector3d::Zero();
  const int steps = static_cast<int>(std::lround(settle / dt));
  const int window = static_cast<int>(std::lround(half_window / dt));
  for (int i = 0; i <= steps + window; ++i) {
    const double t = i * dt;
    PositionCommand command;
    command.position = start + direction * jerk * t * t * t / 6.0;
    command.velocity = direction * jerk * t * t / 2.0;
    command.acceleration = direction * jerk * t;
    simulator.setCommand(command);
    if (i == steps - window) velocity_before = simulator.state().velocity;
    simulator.step();
  }
  // Central difference over +-5 ms of the velocity: exact for the quadratic velocity of a ramp.
  const double acceleration =
      (simulator.state().velocity - velocity_before).dot(direction) / (2.0 * half_window + dt);
  const double commanded = jerk * (settle + dt / 2.0);
  return (commanded - acceleration) / jerk;
}

TEST(AccelerationLag, DerivedFromTheGains) {
  SimulatorSettings settings;
  const Eigen::Vector3d lag = accelerationLag(settings);
  EXPECT_DOUBLE_EQ(lag.x(), 0.13 / 1.5);
  EXPECT_DOUBLE_EQ(lag.y(), 0.13 / 1.5);
  EXPECT_DOUBLE_EQ(lag.z(), settings.vehicle.motor_time_constant);
}

TEST(AccelerationLag, MatchesTheSimulatedVehiclesResponseToARamp) {
  const Eigen::Vector3d derived = accelerationLag(SimulatorSettings());
  // After 0.6 s the inner loops' transients (poles near 24 rad/s and 30 rad/s) have decayed below
  // 1e-5 of the ramp. What remains beyond the linear lag: the tilt is sin(theta), not theta, and
  // the thrust grows with the tilt (1 % at the 0.8 m/s^2 of a 1 m/s^3 ramp after 0.6 s): 5 %.
  std::printf("ramp lag measured %.4f %.4f %.4f s, derived %.4f %.4f %.4f s\n",
              measuredRampLag(0, 1.0, 0.6), measuredRampLag(1, 1.0, 0.6),
              measuredRampLag(2, 1.0, 0.6), derived.x(), derived.y(), derived.z());
  EXPECT_NEAR(measuredRampLag(0, 1.0, 0.6), derived.x(), 0.05 * derived.x());
  EXPECT_NEAR(measuredRampLag(1, 1.0, 0.6), derived.y(), 0.05 * derived.y());
  // Vertically the thrust follows the squared motor speed: linear lag tau, within 5 %.
  EXPECT_NEAR(measuredRampLag(2, 1.0, 0.6), derived.z(), 0.05 * derived.z());
}

struct HitFlight {
  FlightLog log;
  FlightMetrics metrics;
};

HitFlight flyHit(ControllerKind kind, const Eigen::Vector3d& force, bool compensate_lag,
                 bool envelope = false) {
  scenario::Scenario calm = scenario::builtinScenario("figure-eight-calm");
  ImpulseDisturbance hit;
  hit.start_time = 11.0;
  hit.duration = 0.1;
  hit.force = force;
  calm.disturbances.impulses.push_back(hit);
  FlightSettings settings = scenario::flightSettings(calm, kind);
  if (!compensate_lag) settings.cmpcc.acceleration_lag.setZero();
  settings.cmpcc.envelope.enabled = envelope;
  HitFlight flight;
  flight.log = runFlight(calm.reference, calm.corridor, settings);
  flight.metrics = computeMetrics(flight.log);
  return flight;
}

// Excursions outside the corridor after `from`, from the raw clearance of the log rows. A return
// inside shorter than `graze` s that ends outside again belongs to the same excursion (a vehicle
// sliding back along the wall at a joint between boxes: 2 mm in for 30 ms was seen); the
// metrics' exit count counts those separately.
int excursionsAfter(const FlightLog& log, double from, double graze = 0.1) {
  int excursions = 0;
  bool outside = false;
  double last_outside = -1e9;
  for (const FlightTick& tick : log.ticks) {
    if (tick.time < from) continue;
    const bool now_outside = tick.clearance < 0.0;
    if (now_outside && !outside && tick.time - last_outside > graze) ++excursions;
    if (now_outside) last_outside = tick.time;
    outside = now_outside;
  }
  return excursions;
}

double lastTimeOutside(const FlightLog& log) {
  double last = -1.0;
  for (const FlightTick& tick : log.ticks) {
    if (tick.clearance < 0.0) last = tick.time;
  }
  return last;
}

double maxErrorBetween(const FlightLog& log, double from, double to) {
  double worst = 0.0;
  for (const FlightTick& tick : log.ticks) {
    if (tick.time >= from && tick.time <= to) worst = std::max(worst, tick.tracking_error);
  }
  return worst;
}

double maxErrorAfter(const FlightLog& log, double from) {
  double worst = 0.0;
  for (const FlightTick& tick : log.ticks) {
    if (tick.time >= from) worst = std::max(worst, tick.tracking_error);
  }
  return worst;
}

// 5 N s hits (the largest) across the track on the 0.5 m half-width lap, in +x and both
// ways in y: they throw both controllers out of the corridor (a -x hit there pushes along the
// track and throws neither out: it tests no recovery).
TEST(HitRecovery, ThrownOutCmpccComesBackOnceAndSettles) {
  const Eigen::Vector3d forces[] = {{50.0, 0.0, 0.0}, {0.0, 40.0, 0.0}, {0.0, -40.0, 0.0}};
  for (const Eigen::Vector3d& force : forces) {
    SCOPED_TRACE(::testing::Message() << "hit " << force.transpose() << " N for 0.1 s");
    const HitFlight cmpcc = flyHit(ControllerKind::cmpcc, force, true);
    const HitFlight baseline = flyHit(ControllerKind::tracking, force, true);
    const int cmpcc_excursions = excursionsAfter(cmpcc.log, 11.0);
    const double last_outside = lastTimeOutside(cmpcc.log);
    std::printf("excursions after the hit: cmpcc %d, baseline %d; cmpcc last outside %.2f s\n",
                cmpcc_excursions, excursionsAfter(baseline.log, 11.0), last_outside);
    // First, the hit does what it is here for (a hit that did nothing would pass every recovery
    // check below): it throws both out of the corridor, CMPCC well off its reference (measured
    // 0.63-0.72 m in the second after the hit; 0.3 m is most of the 0.5 m half-width).
    const double thrown = maxErrorBetween(cmpcc.log, 11.0, 12.0);
    test::printMeasured("peak error in the second after the hit", thrown, ">", 0.3);
    ASSERT_GT(thrown, 0.3);
    ASSERT_GE(cmpcc_excursions, 1) << "the hit no longer throws CMPCC out";
    ASSERT_GE(excursionsAfter(baseline.log, 11.0), 1)
        << "the hit no longer throws the baseline out";
    EXPECT_EQ(excursionsAfter(cmpcc.log, 0.0), cmpcc_excursions)
        << "CMPCC left the corridor before the hit";
    // Then the recovery: one excursion, back inside within a second (measured 0.55-0.82 s).
    EXPECT_EQ(cmpcc_excursions, 1);
    EXPECT_LT(last_outside, 11.0 + 1.0);
    // Under 10 cm from 3 s after the hit on: the settled error of the undisturbed lap is about
    // 1 mm, so 10 cm allows the remaining decay and nothing like a second swing (0.5 m and more).
    EXPECT_LT(maxErrorAfter(cmpcc.log, 14.0), 0.1);
    EXPECT_EQ(cmpcc.metrics.fallbacks, 0);
  }
}

TEST(HitRecovery, WithoutTheLagCompensationTheVehicleSwingsFromWallToWall) {
  // The mechanism: the same hit with the paper's command (planned acceleration fed forward
  // unchanged, no vehicle envelope) gives repeated exits (13 measured) as the plan and the
  // lagging vehicle swing.
  const HitFlight uncompensated = flyHit(ControllerKind::cmpcc, {50.0, 0.0, 0.0}, false, false);
  EXPECT_GE(excursionsAfter(uncompensated.log, 11.0), 3);
  EXPECT_GT(maxErrorAfter(uncompensated.log, 14.0), 0.3);
  // The envelope alone (no lead) stops the growing swing too: the command stays within the tilt
  // the vehicle has and the observer is fed what the vehicle gets, so after the exits of the hit
  // (3 measured) it settles (3 cm from 14 s on).
  const HitFlight enveloped = flyHit(ControllerKind::cmpcc, {50.0, 0.0, 0.0}, false, true);
  std::printf("no lead: %d excursions, %.3f m after 14 s without the envelope; %d, %.3f m with\n",
              excursionsAfter(uncompensated.log, 11.0), maxErrorAfter(uncompensated.log, 14.0),
              excursionsAfter(enveloped.log, 11.0), maxErrorAfter(enveloped.log, 14.0));
  EXPECT_LT(maxErrorAfter(enveloped.log, 14.0), 0.1);
}

// Gusts of 8 m/s (per axis, 0.5 s correlation: peaks near 25 m/s, a storm for a 1 kg vehicle),
// ten seeds, both controllers on the same draws: the floor is CMPCC completing at least
// as many laps as the baseline (measured 5 and 4 of 10).
TEST(HitRecovery, UnderStrongGustsCmpccCompletesAtLeastAsOftenAsTheBaseline) {
  if (::cmpcc::test::kSanitizedBuild) {
    // A count over ten seeds is statistics, and the gust flights' code runs in the other tests.
    GTEST_SKIP() << "statistics: run in the normal build only (tests/support/build_kind.hpp)";
  }
  int cmpcc_completed = 0;
  int baseline_completed = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    scenario::Scenario calm = scenario::builtinScenario("figure-eight-calm");
    GustDisturbance gust;
    gust.intensity = 8.0;
    calm.disturbances.gusts.push_back(gust);
    calm.disturbances.seed = seed;
    for (const ControllerKind kind : {ControllerKind::cmpcc, ControllerKind::tracking}) {
      const FlightSettings settings = scenario::flightSettings(calm, kind);
      const FlightMetrics metrics =
          computeMetrics(runFlight(calm.reference, calm.corridor, settings));
      (kind == ControllerKind::cmpcc ? cmpcc_completed : baseline_completed) +=
          metrics.completed ? 1 : 0;
    }
  }
  std::printf("completed under 8 m/s gusts: cmpcc %d / 10, baseline %d / 10\n", cmpcc_completed,
              baseline_completed);
  EXPECT_GE(cmpcc_completed, baseline_completed);
  EXPECT_GE(cmpcc_completed, 1);
}

}  // namespace
}  // namespace cmpcc::sim
