// The disturbance observer at odometry rate in closed-loop flights of the studies' draws: the
// figure-eight's fan edge, where the once-per-step update let the vehicle drift before the
// estimate caught up, and run 126 of the room study, which the per-step update let flip.

#include <gtest/gtest.h>

#include <cstdio>

#include "cmpcc/run/monte_carlo.hpp"
#include "cmpcc/run/monte_carlo_draw.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/sim/flight_metrics.hpp"
#include "cmpcc/sim/flight_run.hpp"

namespace cmpcc::run {
namespace {

struct Replay {
  sim::FlightMetrics per_step;
  sim::FlightMetrics odometry_rate;
};

// Run `index` of `cmpcc montecarlo --scenario NAME --runs 200 --seed 1`, CMPCC with the observer
// once per step and at odometry rate (everything else the study's defaults).
Replay replay(const char* name, std::uint64_t index) {
  const scenario::Scenario built = scenario::builtinScenario(name);
  StudySpec spec;
  spec.scenario_argument = name;
  spec.scenario_name = built.name;
  spec.seed = 1;
  spec.runs = 200;
  spec.ranges = built.montecarlo;
  sim::FlightSettings settings = studyFlightSettings(built, spec);
  const MonteCarloDraw draw =
      studyDraw(spec, index, nominalFlightDuration(built.reference, settings));
  applyDraw(draw, spec.ranges, settings);
  settings.controller = sim::ControllerKind::cmpcc;
  Replay result;
  settings.cmpcc.disturbance_observer.odometry_rate = false;
  result.per_step = sim::computeMetrics(sim::runFlight(built.reference, built.corridor, settings));
  settings.cmpcc.disturbance_observer.odometry_rate = true;
  result.odometry_rate =
      sim::computeMetrics(sim::runFlight(built.reference, built.corridor, settings));
  std::printf(
      "%s run %d: per step max error %.3f m, min clearance %.3f m, %d exits; at odometry rate "
      "%.3f m, %.3f m, %d exits\n",
      name, static_cast<int>(index), result.per_step.max_tracking_error_m,
      result.per_step.min_clearance_m, result.per_step.corridor_exits,
      result.odometry_rate.max_tracking_error_m, result.odometry_rate.min_clearance_m,
      result.odometry_rate.corridor_exits);
  return result;
}

// Runs 59 and 61 of the figure-eight study: the 16 m/s fan with drag factors 0.90 and 0.97 and
// 2.1 and 1.2 m/s of drawn wind. Measured (docs/decisions.md, "Disturbance observer at odometry
// rate"): the largest error 1.397 -> 0.953 m and 0.660 -> 0.477 m, and run 61 completes. The
// bounds take 0.15 m off the per-step error (a third of the smaller gain), which the update once
// per step does not reach.
TEST(OdometryRateObserverFlights, TheFigureEightsFanEdgeDriftsLess) {
  for (const std::uint64_t index : {59u, 61u}) {
    SCOPED_TRACE(::testing::Message() << "run " << index);
    const Replay flights = replay("figure-eight", index);
    EXPECT_LT(flights.odometry_rate.max_tracking_error_m,
              flights.per_step.max_tracking_error_m - 0.15);
    EXPECT_GT(flights.odometry_rate.min_clearance_m, flights.per_step.min_clearance_m + 0.1);
  }
}

// Run 126 of the room study (a 2.7 N s hit towards the wall where the track is 7 cm from it):
// with the per-step update the observer reads the fall after the flip as a push and winds up
// (3.89 m off, 1.58 m outside); at odometry rate, with the lag of its own steps modelled, the
// vehicle stays upright and within 0.3 m of the path (measured 0.295 m, 2 mm outside once).
TEST(OdometryRateObserverFlights, RoomRun126DoesNotFlip) {
  const Replay flights = replay("room", 126);
  EXPECT_LT(flights.odometry_rate.max_tracking_error_m, 0.4);
  EXPECT_GT(flights.odometry_rate.min_clearance_m, -0.02);
  EXPECT_TRUE(flights.odometry_rate.reached_end);
  EXPECT_GT(flights.per_step.max_tracking_error_m, 1.0);
}

}  // namespace
}  // namespace cmpcc::run
