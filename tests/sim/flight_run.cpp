// Closed-loop flights of CMPCC and the tracking baseline on the simulated quadrotor.

#include "cmpcc/sim/flight_run.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/sim/flight_metrics.hpp"
#include "support/measured.hpp"
#include "trajectory/test_curves.hpp"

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
  // Bounds ~3x the measured values (0.37 mm rms, 1.29 mm max; re-measure: run this executable,
  // it prints them). A 5 cm command offset or a 100x jerk weight (tests/mutation) fails them.
  CMPCC_EXPECT_MEASURED_LT("cmpcc rms tracking error (m)", metrics.rms_tracking_error_m, 1.2e-3);
  CMPCC_EXPECT_MEASURED_LT("cmpcc max tracking error (m)", metrics.max_tracking_error_m, 4e-3);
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
  // ~3x the measured 0.80 mm rms and 1.42 mm max.
  CMPCC_EXPECT_MEASURED_LT("tracking rms tracking error (m)", metrics.rms_tracking_error_m, 2.5e-3);
  CMPCC_EXPECT_MEASURED_LT("tracking max tracking error (m)", metrics.max_tracking_error_m, 4.5e-3);
  EXPECT_EQ(metrics.planner_steps, 0);
}

// From rest on a sampled path that first backs up by 6 mm: the start is a false minimum of the
// distance right behind the moving vehicle, and before the projection crossed such ridges
// forward (ProjectionSettings::ridge_tolerance) the re-timing stayed at t = 0 for the whole flight.
TEST(FlightRun, FromRestOnAPathThatFirstBacksUpCmpccStillSetsOff) {
  const Trajectory path = test::backingStartTrajectory();
  Polyhedron::Normals normals(6, 3);
  normals << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  Eigen::VectorXd offsets(6);
  offsets << 5.0, 1.0, 1.0, 1.0, 2.0, 0.0;
  const Corridor box({Polyhedron(normals, offsets)});
  FlightSettings settings;
  settings.flying_start = false;
  const FlightLog log = runFlight(path, box, settings);
  EXPECT_TRUE(log.completed);
  // Measured 3.80 s for the 4 s track (done within 0.25 m of the end); a stuck start times out
  // after 2 x 4 + 5 s.
  CMPCC_EXPECT_MEASURED_LT("backing start flight time (s)", log.flight_time, 4.5);
  settings.cmpcc.projection.ridge_tolerance = 0.0;
  const FlightLog stuck = runFlight(path, box, settings);
  EXPECT_FALSE(stuck.reached_end);
  EXPECT_LT(stuck.ticks.back().position.x(), 0.2);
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
  // Independently of the log's clearance column and of flight_metrics.cpp: a position is outside
  // when no box of the corridor contains it (the largest -signedDistance over them is < 0); the
  // ticks come at 100 Hz, so the time outside is 10 ms per outside tick after the first.
  const Corridor corridor = scenario::builtinScenario("figure-eight-calm").corridor;
  int outside_ticks = 0;
  int exits = 0;
  bool was_outside = false;
  for (std::size_t i = 0; i < log.ticks.size(); ++i) {
    double deepest = -1e300;
    for (const Polyhedron& box : corridor.polyhedra()) {
      deepest = std::max(deepest, -box.signedDistance(log.ticks[i].position));
    }
    const bool outside = deepest < 0.0;
    if (outside && i > 0) ++outside_ticks;
    if (outside && !was_outside) ++exits;
    was_outside = outside;
  }
  EXPECT_EQ(metrics.corridor_exits, exits);
  EXPECT_NEAR(metrics.time_outside_s, 0.01 * outside_ticks, 1e-9);
  EXPECT_GT(outside_ticks, 0);
}

TEST(FlightRun, MetricsOfAHandMadeLog) {
  // Eight ticks 10 ms apart: errors 0..0.7 cm, two excursions (ticks 2-4 and 6).
  FlightLog log;
  log.reached_end = true;
  log.flight_time = 0.07;
  log.reference_duration = 0.07;
  const double clearance[8] = {0.2, 0.1, -0.05, -0.3, -0.01, 0.05, -0.02, 0.4};
  for (int i = 0; i < 8; ++i) {
    FlightTick tick;
    tick.time = 0.01 * i;
    tick.closest_time = 0.01 * i;
    tick.tracking_error = 0.001 * i;
    tick.clearance = clearance[i];
    tick.velocity = Eigen::Vector3d(0.0, 0.5 * i, 0.0);  // 0.5 m/s per 10 ms: 50 m/s^2
    log.ticks.push_back(tick);
  }
  const FlightMetrics metrics = computeMetrics(log);
  EXPECT_EQ(metrics.corridor_exits, 2);
  EXPECT_NEAR(metrics.time_outside_s, 0.04, 1e-12);  // ticks 2, 3, 4, 6
  EXPECT_DOUBLE_EQ(metrics.min_clearance_m, -0.3);
  EXPECT_DOUBLE_EQ(metrics.max_tracking_error_m, 0.007);
  // sqrt(sum i^2 / 8) mm = sqrt(140 / 8) mm.
  EXPECT_NEAR(metrics.rms_tracking_error_m, 1e-3 * std::sqrt(140.0 / 8.0), 1e-15);
  EXPECT_NEAR(metrics.max_speed_mps, 3.5, 1e-15);
  EXPECT_NEAR(metrics.max_acceleration_mps2, 50.0, 1e-9);
  EXPECT_NEAR(metrics.final_time_lag_s, 0.0, 1e-15);
}

TEST(FlightRun, SolveLatencyKeepsThePreviousPlanUntilTheStepTimeHasPassed) {
  // Every plan kept (plan_snapshot_every = 1): plan k starts at t_k = 0.05 k, and its stage 1 is
  // at t_k + 0.05 = t_{k+1}. The command tick at t_k comes from plan k (its initial state)
  // without the latency and from plan k-1 (its stage 1, the state it predicted for t_k) with it.
  // The latency is injected (20 ms, under the 50 ms step), not measured: the same on every
  // machine, however loaded (the measured one has its own test below).
  const scenario::Scenario calm = scenario::builtinScenario("figure-eight-calm");
  FlightSettings settings;
  settings.duration = 1.0;
  settings.plan_snapshot_every = 1;
  for (const bool latency : {false, true}) {
    settings.faults.solve_latency = latency ? 0.02 : 0.0;
    const FlightLog log = runFlight(calm.reference, calm.corridor, settings);
    ASSERT_GE(log.plans.size(), 20u);
    EXPECT_EQ(log.skipped_planner_steps, 0);
    double from_new = 0.0, from_old = 0.0;
    std::size_t compared = 0;
    for (std::size_t k = 1; k < log.plans.size(); ++k) {
      ++compared;
      const FlightTick& tick = log.ticks[5 * k];
      ASSERT_NEAR(tick.time, log.plans[k].time, 1e-9);
      from_new = std::max(from_new, (tick.command_position - log.plans[k].positions[0]).norm());
      from_old = std::max(from_old, (tick.command_position - log.plans[k - 1].positions[1]).norm());
    }
    // The QP keeps the dynamics to its equality tolerance: a stage-1 state and the plan sampled
    // there agree to well under 1e-6 m. The new plan starts at the measured state, the old one's
    // prediction of it is off by the tracking error (~1e-4 m).
    EXPECT_GE(compared, 19u);
    if (latency) {
      EXPECT_LT(from_old, 1e-6);
      EXPECT_GT(from_new, 1e-5);
    } else {
      EXPECT_EQ(from_new, 0.0);
      EXPECT_GT(from_old, 1e-5);
    }
    // Before the first plan there is no previous one: the first command is the first plan's.
    EXPECT_LT(
        (log.ticks.front().command_position - calm.reference.position(calm.reference.startTime()))
            .norm(),
        1e-9)
        << (latency ? "with" : "without") << " latency";
  }
}

// The measured latency (wall clock, so not reproducible): a smoke test. However long the steps
// took, every planner step due was either planned or skipped (busy with the previous solve).
TEST(FlightRun, MeasuredSolveLatencyPlansOrSkipsEveryStepDue) {
  const scenario::Scenario calm = scenario::builtinScenario("figure-eight-calm");
  FlightSettings settings;
  settings.duration = 1.0;
  settings.plan_snapshot_every = 1;
  const FlightLog undelayed = runFlight(calm.reference, calm.corridor, settings);
  ASSERT_EQ(undelayed.skipped_planner_steps, 0);
  settings.apply_solve_latency = true;
  const FlightLog log = runFlight(calm.reference, calm.corridor, settings);
  EXPECT_GE(log.plans.size(), 1u);
  EXPECT_EQ(log.plans.size() + static_cast<std::size_t>(log.skipped_planner_steps),
            undelayed.plans.size());
  EXPECT_EQ(log.ticks.size(), undelayed.ticks.size());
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

TEST(FlightRun, InitialPositionOffsetMovesTheStartOnly) {
  const scenario::Scenario calm = scenario::builtinScenario("figure-eight-calm");
  FlightSettings settings;
  settings.controller = ControllerKind::tracking;
  settings.duration = 0.05;
  const FlightLog on_track = runFlight(calm.reference, calm.corridor, settings);
  settings.initial_position_offset = Eigen::Vector3d(0.03, -0.04, 0.05);
  const FlightLog offset = runFlight(calm.reference, calm.corridor, settings);
  // The first tick is the initial state; the command (the reference) is the same.
  EXPECT_LT((offset.ticks.front().position - on_track.ticks.front().position -
             settings.initial_position_offset)
                .norm(),
            1e-12);
  EXPECT_EQ(offset.ticks.front().velocity, on_track.ticks.front().velocity);
  EXPECT_EQ(offset.ticks.front().command_position, on_track.ticks.front().command_position);
  settings.initial_position_offset.x() = std::nan("");
  EXPECT_THROW(runFlight(calm.reference, calm.corridor, settings), std::invalid_argument);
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
  // The ranges of flightSettingFields(), named with the value in shortest round-trip form.
  const auto message = [](const FlightSettings& bad) -> std::string {
    try {
      bad.validate();
    } catch (const std::invalid_argument& error) {
      return error.what();
    }
    return "";
  };
  settings = FlightSettings{};
  settings.laps = 0.0;
  EXPECT_EQ(message(settings), "FlightSettings.laps: 0 is not in (0, 100]");
  settings = FlightSettings{};
  settings.timeout_factor = 1e300;
  EXPECT_EQ(message(settings), "FlightSettings.timeout_factor: 1e+300 is not in [1, 10]");
  settings = FlightSettings{};
  settings.command_rate = 1e-9;
  EXPECT_EQ(message(settings), "FlightSettings.command_rate: 1e-09 is not in [1, 1000]");
  settings = FlightSettings{};
  settings.duration = 3600.5;
  EXPECT_EQ(message(settings), "FlightSettings.duration: 3600.5 is not in [0, 3600]");
}

}  // namespace
}  // namespace cmpcc::sim
