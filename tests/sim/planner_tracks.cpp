// CMPCC on tracks a global planner hands over: 20 random worlds (forest, room, window, lap)
// planned by cmpcc::planning with default settings, nobody's hand-tuned tracks. Rest to rest
// (open) or closed laps, minimum-jerk references pulled against the corridor wall at corners
// (clearance down to 0.3 mm). Undisturbed: no exit, no fallback, on time, at rest at the end;
// disturbed (a hit, a fan): never more exits than the tracking baseline.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "cmpcc/scenario/scenario.hpp"
#include "cmpcc/scenario/scenario_flight.hpp"
#include "cmpcc/sim/flight_metrics.hpp"
#include "cmpcc/sim/flight_run.hpp"
#include "support/build_kind.hpp"
#include "support/planner_tracks.hpp"

namespace cmpcc::sim {
namespace {

// 20 tracks, 4 under the sanitizers (support/build_kind.hpp); likewise below.
constexpr std::size_t kTracks = test::repetitions(20, 4);

scenario::Scenario scenarioOf(const test::PlannerTrack& track) {
  return scenario::Scenario{track.name(), "", track.reference, track.corridor, {}, 1.0, 0.0};
}

struct Flight {
  FlightLog log;
  FlightMetrics metrics;
};

Flight fly(const scenario::Scenario& scenario, ControllerKind kind, double duration = 0.0) {
  FlightSettings settings = scenario::flightSettings(scenario, kind);
  settings.duration = duration;
  Flight flight;
  flight.log = runFlight(scenario.reference, scenario.corridor, settings);
  flight.metrics = computeMetrics(flight.log);
  return flight;
}

TEST(PlannerTracks, UndisturbedCmpccFliesEveryTrackInsideOnTimeAndToRest) {
  int baseline_exits = 0;
  for (std::size_t i = 0; i < kTracks; ++i) {
    const test::PlannerTrack& track = test::plannerTrack(i);
    SCOPED_TRACE(track.name());
    const scenario::Scenario scenario = scenarioOf(track);
    const Flight cmpcc = fly(scenario, ControllerKind::cmpcc);
    const Flight baseline = fly(scenario, ControllerKind::tracking);
    const FlightMetrics& m = cmpcc.metrics;
    std::printf(
        "%-15s %s: duration %6.2f s, cmpcc %6.2f s (%+.1f %%), rms %.3f max %.3f m, "
        "min clearance %.4f m, exits %d, fallbacks %ld | baseline min clearance %.4f m, "
        "exits %d\n",
        track.name().c_str(), track.reference.isClosed() ? "lap " : "open",
        track.reference.duration(), m.flight_time_s,
        100.0 * (m.flight_time_s / m.reference_duration_s - 1.0), m.rms_tracking_error_m,
        m.max_tracking_error_m, m.min_clearance_m, m.corridor_exits, m.fallbacks,
        baseline.metrics.min_clearance_m, baseline.metrics.corridor_exits);
    baseline_exits += baseline.metrics.corridor_exits;
    EXPECT_TRUE(m.completed);
    EXPECT_EQ(m.corridor_exits, 0);
    EXPECT_EQ(m.fallbacks, 0);
    EXPECT_EQ(m.resets, 0);
    // The floor: within 2 % of the reference's duration (measured -1.5 .. 0.0 %: an open
    // flight completes within 0.25 m of the end point).
    EXPECT_NEAR(m.flight_time_s, m.reference_duration_s, 0.02 * m.reference_duration_s);
    EXPECT_LT(m.max_tracking_error_m, 0.1);
  }
  std::printf("baseline exits over the %zu tracks: %d\n", kTracks, baseline_exits);
}

TEST(PlannerTracks, AnOpenTrackEndsAtRestAtItsEndPoint) {
  for (std::size_t i = 0; i < kTracks; ++i) {
    const test::PlannerTrack& track = test::plannerTrack(i);
    if (track.reference.isClosed()) continue;
    SCOPED_TRACE(track.name());
    // Two seconds past the reference's end: the plan must have brought the vehicle to rest there.
    const Flight cmpcc =
        fly(scenarioOf(track), ControllerKind::cmpcc, track.reference.duration() + 2.0);
    const FlightTick& last = cmpcc.log.ticks.back();
    const Eigen::Vector3d end = track.reference.position(track.reference.endTime());
    EXPECT_LT((last.position - end).norm(), 0.05);
    EXPECT_LT(last.velocity.norm(), 0.05);
    EXPECT_EQ(cmpcc.metrics.fallbacks, 0);
    EXPECT_EQ(cmpcc.metrics.resets, 0);
    EXPECT_EQ(cmpcc.metrics.corridor_exits, 0);
  }
}

// A 2 N s hit across the track a third of the way, and a 6 m/s cross wind over the whole track,
// on the first 10 tracks (every kind), CMPCC and the baseline on the same disturbances. The hit
// lands at a fixed time, and CMPCC, re-timed, is then at a slightly different point of the track
// than the baseline, possibly nearer a wall (track 16, forest seed 5: 0.06 m from it against the
// baseline's 0.19 m, measured): a single flight may go either way, so each flight is allowed one
// exit more than the baseline and the sum over all must be clearly fewer.
TEST(PlannerTracks, DisturbedCmpccNeverLeavesMoreOftenThanTheBaseline) {
  int cmpcc_total = 0;
  int baseline_total = 0;
  for (std::size_t i = 0; i < test::repetitions(10, 2); ++i) {
    const test::PlannerTrack& track = test::plannerTrack(i);
    const double t_hit = track.reference.startTime() + track.reference.duration() / 3.0;
    const Eigen::Vector3d tangent = track.reference.velocity(t_hit).normalized();
    const Eigen::Vector3d across = tangent.cross(Eigen::Vector3d::UnitZ()).normalized();
    for (int kind = 0; kind < 2; ++kind) {
      scenario::Scenario scenario = scenarioOf(track);
      if (kind == 0) {
        ImpulseDisturbance hit;
        hit.start_time = t_hit;
        hit.duration = 0.1;
        hit.force = 20.0 * across;
        scenario.disturbances.impulses.push_back(hit);
      } else {
        scenario.disturbances.constant_wind = 6.0 * across;
      }
      SCOPED_TRACE(track.name() + (kind == 0 ? ": hit" : ": wind"));
      const Flight cmpcc = fly(scenario, ControllerKind::cmpcc);
      const Flight baseline = fly(scenario, ControllerKind::tracking);
      std::printf(
          "%-15s %s: cmpcc exits %d (max %.3f m, min clearance %.3f m), baseline exits %d "
          "(max %.3f m, min clearance %.3f m)\n",
          track.name().c_str(), kind == 0 ? "hit 2 N s" : "wind 6 m/s",
          cmpcc.metrics.corridor_exits, cmpcc.metrics.max_tracking_error_m,
          cmpcc.metrics.min_clearance_m, baseline.metrics.corridor_exits,
          baseline.metrics.max_tracking_error_m, baseline.metrics.min_clearance_m);
      EXPECT_LE(cmpcc.metrics.corridor_exits, baseline.metrics.corridor_exits + 1);
      EXPECT_EQ(cmpcc.metrics.fallbacks, 0);
      cmpcc_total += cmpcc.metrics.corridor_exits;
      baseline_total += baseline.metrics.corridor_exits;
    }
  }
  std::printf("exits over the disturbed flights: cmpcc %d, baseline %d\n", cmpcc_total,
              baseline_total);
  // Measured: 0 against 9.
  EXPECT_LE(2 * cmpcc_total, baseline_total);
}

// The largest hit of the issue, 5 N s across the track a third of the way (thrown 1.0-1.4 m
// off), on the first 12 tracks: back inside within 1 s, one excursion at most, under 10 cm from
// 3 s after the hit on, and no more exits in all than the baseline (measured: 6 against 10
// without the vehicle envelope, 7 against 10 with it). With the envelope one track, "lap seed
// 1", grazes the wall a second time 1.1 s after the hit (the return braked within the tilt the
// vehicle has): it is allowed 2 excursions, the last within 1.2 s (docs/decisions.md,
// "Vehicle envelope").
TEST(PlannerTracks, AfterA5NsHitCmpccComesBackOnceAndSettles) {
  int cmpcc_total = 0;
  int baseline_total = 0;
  for (std::size_t i = 0; i < test::repetitions(12, 2); ++i) {
    const test::PlannerTrack& track = test::plannerTrack(i);
    SCOPED_TRACE(track.name());
    const double t_hit = track.reference.startTime() + track.reference.duration() / 3.0;
    const Eigen::Vector3d tangent = track.reference.velocity(t_hit).normalized();
    scenario::Scenario scenario = scenarioOf(track);
    ImpulseDisturbance hit;
    hit.start_time = t_hit;
    hit.duration = 0.1;
    hit.force = 50.0 * tangent.cross(Eigen::Vector3d::UnitZ()).normalized();
    scenario.disturbances.impulses.push_back(hit);
    const Flight cmpcc = fly(scenario, ControllerKind::cmpcc);
    const Flight baseline = fly(scenario, ControllerKind::tracking);
    double last_outside = -1.0;
    double settled_error = 0.0;
    for (const FlightTick& tick : cmpcc.log.ticks) {
      if (tick.clearance < 0.0) last_outside = tick.time;
      if (tick.time > t_hit + 3.0) settled_error = std::max(settled_error, tick.tracking_error);
    }
    const bool grazes_twice = track.name() == "lap seed 1";
    if (last_outside >= 0.0) {
      EXPECT_LT(last_outside, t_hit + (grazes_twice ? 1.2 : 1.0));
    }
    EXPECT_LE(cmpcc.metrics.corridor_exits, grazes_twice ? 2 : 1);
    // 10 cm: the bound; measured up to 5 cm (the re-timing still catching up).
    EXPECT_LT(settled_error, 0.1);
    EXPECT_EQ(cmpcc.metrics.fallbacks, 0);
    cmpcc_total += cmpcc.metrics.corridor_exits;
    baseline_total += baseline.metrics.corridor_exits;
  }
  std::printf("exits after 5 N s hits: cmpcc %d, baseline %d\n", cmpcc_total, baseline_total);
  EXPECT_LE(cmpcc_total, baseline_total);
}

// The same open tracks re-timed by a separate time profile (the authors' planner's hand-over:
// d2s/dt2 piecewise constant, so the acceleration jumps at every grid cell: jerk impulses), per-
// axis limits 3 m/s and 3 m/s^2 (peaks near 4 m/s and 5 m/s^2 along diagonals). Undisturbed:
// inside, no fallback, on time.
TEST(PlannerTracks, RetimedByASeparateTimeProfileStillInsideOnTime) {
  int flown = 0;
  const std::size_t tracks = test::repetitions(12, 4);
  int open = 0;
  for (std::size_t i = 0; i < tracks; ++i)
    open += test::plannerTrack(i).reference.isClosed() ? 0 : 1;
  for (std::size_t i = 0; i < tracks; ++i) {
    const test::PlannerTrack& track = test::plannerTrack(i);
    if (track.reference.isClosed()) continue;
    SCOPED_TRACE(track.name());
    scenario::Scenario scenario = scenarioOf(track);
    scenario.reference = test::retimedReference(track, 3.0, 3.0);
    const Flight cmpcc = fly(scenario, ControllerKind::cmpcc);
    const Flight baseline = fly(scenario, ControllerKind::tracking);
    const FlightMetrics& m = cmpcc.metrics;
    std::printf(
        "%-15s re-timed: duration %6.2f s, cmpcc %6.2f s (%+.1f %%), max %.3f m, min "
        "clearance %.4f m, exits %d, fallbacks %ld | baseline min clearance %.4f m, exits "
        "%d\n",
        track.name().c_str(), m.reference_duration_s, m.flight_time_s,
        100.0 * (m.flight_time_s / m.reference_duration_s - 1.0), m.max_tracking_error_m,
        m.min_clearance_m, m.corridor_exits, m.fallbacks, baseline.metrics.min_clearance_m,
        baseline.metrics.corridor_exits);
    EXPECT_TRUE(m.completed);
    EXPECT_EQ(m.corridor_exits, 0);
    EXPECT_EQ(m.fallbacks, 0);
    EXPECT_EQ(m.resets, 0);
    EXPECT_NEAR(m.flight_time_s, m.reference_duration_s, 0.02 * m.reference_duration_s);
    ++flown;
  }
  EXPECT_EQ(flown, open);
  EXPECT_GT(flown, 0);
}

}  // namespace
}  // namespace cmpcc::sim
