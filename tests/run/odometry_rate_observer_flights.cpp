// The disturbance observer at odometry rate in closed-loop flights of the studies' draws: the
// figure-eight's fan edge, where the once-per-step update let the vehicle drift before the
// estimate caught up, and run 126 of the room study, which the per-step update let flip; and a
// hit after which the position loop's tilt cap cuts the recovery's command.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "cmpcc/run/monte_carlo.hpp"
#include "cmpcc/run/monte_carlo_draw.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/scenario/scenario_flight.hpp"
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

// The 5 N s hit `figure-eight-calm --hit 11,-35.36,-35.36,0,0.1` at odometry rate: after it
// the plan asks for up to 17 m/s^2, the position loop's 60 degree cap cuts it, and unmodelled
// that cut is read as a push (measured: up to the estimate's bound of 10 m/s^2 from 11.4 s on,
// 0.3 s or four time constants after the hit's end; the vehicle swings out again: 4 exits against
// the baseline's 1). With envelope.model_vehicle_cut the observer is fed what the vehicle could
// do (measured: 0.88 m/s^2, 2 exits, 0.23 m less error; docs/decisions.md, "The position loop's
// cut in the observer"). The baseline's single exit is not reached: the second swing is the
// plan's braking, which the cap cuts too.
struct HitFlight {
  double max_estimate_after = 0.0;  ///< largest horizontal estimate from 11.4 s on (m/s^2)
  sim::FlightMetrics metrics;
};

HitFlight flyTheDiagonalHit(bool model_cut) {
  scenario::Scenario calm = scenario::builtinScenario("figure-eight-calm");
  sim::ImpulseDisturbance hit;
  hit.start_time = 11.0;
  hit.duration = 0.1;
  hit.force = Eigen::Vector3d(-35.36, -35.36, 0.0);
  calm.disturbances.impulses.push_back(hit);
  sim::FlightSettings settings = scenario::flightSettings(calm);
  settings.cmpcc.disturbance_observer.odometry_rate = true;
  settings.cmpcc.envelope.model_vehicle_cut = model_cut;
  const sim::FlightLog log = sim::runFlight(calm.reference, calm.corridor, settings);
  HitFlight flight;
  for (const sim::FlightTick& tick : log.ticks) {
    if (tick.time >= 11.4) {
      flight.max_estimate_after =
          std::max(flight.max_estimate_after, tick.disturbance_estimate.head<2>().norm());
    }
  }
  flight.metrics = sim::computeMetrics(log);
  return flight;
}

TEST(OdometryRateObserverFlights, AfterAHitThePositionLoopsCutIsNotReadAsAPush) {
  const HitFlight modelled = flyTheDiagonalHit(true);
  const HitFlight unmodelled = flyTheDiagonalHit(false);
  std::printf(
      "diagonal 5 N s hit: estimate after it up to %.2f m/s^2 modelled, %.2f not; exits %d and "
      "%d, largest error %.3f and %.3f m\n",
      modelled.max_estimate_after, unmodelled.max_estimate_after, modelled.metrics.corridor_exits,
      unmodelled.metrics.corridor_exits, modelled.metrics.max_tracking_error_m,
      unmodelled.metrics.max_tracking_error_m);
  EXPECT_LT(modelled.max_estimate_after, 1.5);
  EXPECT_GT(unmodelled.max_estimate_after, 5.0);
  EXPECT_LE(modelled.metrics.corridor_exits, 2);
  EXPECT_GE(unmodelled.metrics.corridor_exits, 3);
  EXPECT_LT(modelled.metrics.max_tracking_error_m, unmodelled.metrics.max_tracking_error_m - 0.1);
}

}  // namespace
}  // namespace cmpcc::run
