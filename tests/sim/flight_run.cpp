// Closed-loop flights of CMPCC and the tracking baseline on the simulated quadrotor.

#include "cmpcc/sim/flight_run.hpp"

#include <gtest/gtest.h>

#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/sim/flight_metrics.hpp"

namespace cmpcc::sim {
namespace {

FlightLog fly(ControllerKind kind, const DisturbanceSpec& disturbances = {}, double duration = 0) {
  const scenario::Scenario calm = scenario::builtinScenario("figure-eight-calm");
  FlightSettings settings;
  settings.controller = kind;
  settings.simulator.disturbances = disturbances;
  settings.duration = duration;
  return runFlight(calm.reference, calm.corridor, settings);
}

TEST(FlightRun, UndisturbedCmpccFliesTheLapAccuratelyAndOnTime) {
  const FlightLog log = fly(ControllerKind::cmpcc);
  const FlightMetrics metrics = computeMetrics(log);
  EXPECT_TRUE(metrics.completed);
  EXPECT_LE(metrics.rms_tracking_error_m, 0.05);
  EXPECT_EQ(metrics.corridor_exits, 0);
  EXPECT_GT(metrics.min_clearance_m, 0.0);
  // With vt <= 1 CMPCC cannot be early; rho trades a little progress for accuracy.
  EXPECT_NEAR(metrics.flight_time_s, metrics.reference_duration_s,
              0.03 * metrics.reference_duration_s);
  EXPECT_GE(metrics.flight_time_s, metrics.reference_duration_s - 0.05);
  EXPECT_EQ(metrics.fallbacks, 0);
  // 100 Hz command ticks and 20 Hz planner steps over the flight.
  EXPECT_NEAR(static_cast<double>(log.ticks.size()), 100.0 * metrics.flight_time_s + 1.0, 1.0);
  EXPECT_NEAR(static_cast<double>(log.timings.size()), 20.0 * metrics.flight_time_s, 1.0);
}

TEST(FlightRun, UndisturbedBaselineTracksTheLapOnItsClock) {
  const FlightMetrics metrics = computeMetrics(fly(ControllerKind::tracking));
  EXPECT_TRUE(metrics.completed);
  EXPECT_NEAR(metrics.flight_time_s, 20.0, 0.011);
  EXPECT_LE(metrics.rms_tracking_error_m, 0.05);
  EXPECT_EQ(metrics.planner_steps, 0);
}

TEST(FlightRun, ExitsAreCountedAndTimedOutside) {
  // A 6 N s downward blow (6 m/s) throws the vehicle out of the boxes' 0.35 m half-height.
  DisturbanceSpec hit;
  hit.impulses.push_back({Eigen::Vector3d(0.0, 0.0, -60.0), 5.0, 0.1});
  const FlightLog log = fly(ControllerKind::tracking, hit);
  const FlightMetrics metrics = computeMetrics(log);
  EXPECT_FALSE(metrics.completed);
  EXPECT_GE(metrics.corridor_exits, 1);
  EXPECT_LT(metrics.min_clearance_m, 0.0);
  double outside = 0.0;
  for (std::size_t i = 1; i < log.ticks.size(); ++i) {
    if (log.ticks[i].clearance < 0.0) outside += log.ticks[i].time - log.ticks[i - 1].time;
  }
  EXPECT_NEAR(metrics.time_outside_s, outside, 1e-12);
  EXPECT_GT(metrics.time_outside_s, 0.0);
}

TEST(FlightRun, SameSeedSameFlightDifferentSeedDifferentGusts) {
  DisturbanceSpec gusts;
  gusts.gusts.push_back({0.8, 0.5});
  gusts.seed = 3;
  const FlightLog first = fly(ControllerKind::cmpcc, gusts, 3.0);
  const FlightLog second = fly(ControllerKind::cmpcc, gusts, 3.0);
  ASSERT_EQ(first.ticks.size(), second.ticks.size());
  for (std::size_t i = 0; i < first.ticks.size(); ++i) {
    ASSERT_EQ(first.ticks[i].position, second.ticks[i].position) << "tick " << i;
    ASSERT_EQ(first.ticks[i].command_acceleration, second.ticks[i].command_acceleration);
  }
  gusts.seed = 4;
  const FlightLog other = fly(ControllerKind::cmpcc, gusts, 3.0);
  EXPECT_NE(first.ticks.back().position, other.ticks.back().position);
}

TEST(FlightRun, PercentilesUseNearestRank) {
  std::vector<double> samples;
  for (int i = 100; i >= 1; --i) samples.push_back(i);
  const Percentiles p = percentiles(samples);
  EXPECT_DOUBLE_EQ(p.median, 50.0);
  EXPECT_DOUBLE_EQ(p.p90, 90.0);
  EXPECT_DOUBLE_EQ(p.p99, 99.0);
  EXPECT_DOUBLE_EQ(p.max, 100.0);
  EXPECT_DOUBLE_EQ(percentiles({}).max, 0.0);
}

TEST(FlightRun, InvalidSettingsAreRejected) {
  const scenario::Scenario calm = scenario::builtinScenario("figure-eight-calm");
  FlightSettings settings;
  settings.command_rate = 300.0;  // 1/300 s is not a multiple of the 1 ms simulator step
  EXPECT_THROW(runFlight(calm.reference, calm.corridor, settings), std::invalid_argument);
  settings = FlightSettings{};
  settings.laps = 0.0;
  EXPECT_THROW(runFlight(calm.reference, calm.corridor, settings), std::invalid_argument);
}

}  // namespace
}  // namespace cmpcc::sim
