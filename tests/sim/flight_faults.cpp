// Faults in closed-loop CMPCC flights: the controller keeps commanding finite values, says in the
// log and the summary what went wrong and which fallback it flew, and comes back inside the
// corridor and onto the reference once the fault ends (where that is physically possible).
//
// Fault times sit 10 ms after a planner step (steps every 50 ms), so which steps a fault hits
// does not depend on the rounding of the flight clock.
//
// Every flight is the undisturbed figure-eight lap (1.3-1.8 m/s, a corridor of boxes 0.5 m
// half-width and 0.35 m half-height) for a few seconds. The settled tracking error of that lap
// is about 1 mm (tests/sim/flight_run.cpp); the recovery bounds below are a few times the values
// measured after each fault, printed as "[ measured ]" lines.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include "cmpcc/run/run_output.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/scenario/scenario_flight.hpp"
#include "cmpcc/sim/flight_metrics.hpp"
#include "cmpcc/sim/flight_run.hpp"
#include "support/measured.hpp"

namespace cmpcc::sim {
namespace {

struct Flight {
  FlightLog log;
  FlightMetrics metrics;
};

struct FaultFlight {
  scenario::Scenario scenario = scenario::builtinScenario("figure-eight-calm");
  FlightSettings settings;

  explicit FaultFlight(double duration) {
    settings = scenario::flightSettings(scenario, ControllerKind::cmpcc);
    settings.duration = duration;
    settings.plan_snapshot_every = 0;
  }

  Flight fly() const {
    Flight flight;
    flight.log = runFlight(scenario.reference, scenario.corridor, settings);
    flight.metrics = computeMetrics(flight.log);
    return flight;
  }
};

int countNonFiniteCommands(const FlightLog& log) {
  int count = 0;
  for (const FlightTick& tick : log.ticks) {
    if (!tick.command_position.allFinite() || !tick.command_velocity.allFinite() ||
        !tick.command_acceleration.allFinite()) {
      ++count;
    }
  }
  return count;
}

double minClearanceBetween(const FlightLog& log, double from, double to) {
  double worst = std::numeric_limits<double>::infinity();
  for (const FlightTick& tick : log.ticks) {
    if (tick.time >= from && tick.time <= to) worst = std::min(worst, tick.clearance);
  }
  return worst;
}

double maxErrorBetween(const FlightLog& log, double from, double to) {
  double worst = 0.0;
  for (const FlightTick& tick : log.ticks) {
    if (tick.time >= from && tick.time <= to) worst = std::max(worst, tick.tracking_error);
  }
  return worst;
}

// Largest distance from the vehicle to its position command: a plan started from an old or
// frozen position commands the vehicle back to where it was (along the path too, which the
// tracking error does not see).
double maxCommandOffsetBetween(const FlightLog& log, double from, double to) {
  double worst = 0.0;
  for (const FlightTick& tick : log.ticks) {
    if (tick.time >= from && tick.time <= to) {
      worst = std::max(worst, (tick.command_position - tick.position).norm());
    }
  }
  return worst;
}

// First tick time from which the vehicle stays inside the corridor to the end (-1: never).
double insideFrom(const FlightLog& log) {
  double from = -1.0;
  for (const FlightTick& tick : log.ticks) {
    if (tick.clearance < 0.0) {
      from = -1.0;
    } else if (from < 0.0) {
      from = tick.time;
    }
  }
  return from;
}

int ticksWithFailure(const FlightLog& log, FailureReason reason) {
  int count = 0;
  for (const FlightTick& tick : log.ticks) count += tick.failure == static_cast<int>(reason);
  return count;
}

// Three times the undisturbed lap's largest tracking error after its first second (0.74 mm
// measured): a fault flown through leaves the tracking as it was.
constexpr double kSettledError = 2.2e-3;

// The undisturbed lap: what every recovery is compared with.
const Flight& cleanFlight() {
  static const Flight flight = FaultFlight(8.0).fly();
  return flight;
}

// While a fault lasts the previous plan is flown without new measurements: the vehicle drifts
// from its command (0.13 mm after 0.2 s, 0.62 mm after 0.5 s measured; 7 um in the undisturbed
// lap, whose every plan starts at the measured state). 2 mm is three times the largest; a plan
// started from a sample 50 ms old would command the vehicle 65-90 mm back along the lap.
constexpr double kFaultCommandOffset = 2e-3;

TEST(FlightFaults, TheUndisturbedLapIsTheBaselineOfTheRecoveryBounds) {
  const Flight& clean = cleanFlight();
  EXPECT_EQ(countNonFiniteCommands(clean.log), 0);
  EXPECT_EQ(clean.metrics.fallbacks, 0);
  EXPECT_EQ(clean.metrics.rejected_estimates, 0);
  CMPCC_EXPECT_MEASURED_LT("undisturbed max tracking error (m)",
                           maxErrorBetween(clean.log, 1.0, 8.0), 4e-3);
  CMPCC_EXPECT_MEASURED_LT("undisturbed max command offset (m)",
                           maxCommandOffsetBetween(clean.log, 1.0, 8.0), 2e-5);
}

// 1. Every solve stops at the first iteration, far from the tolerances: nothing is ever solved.
// The chain: the previous plan (continued in time) for max_consecutive_failures = 3 steps, then
// a re-initialised cold solve, which fails too, then a stop at the current position, which is
// held while every later step retries a cold solve and fails again.
TEST(FlightFaults, AnIterationCapOfOneFallsBackToThePreviousPlanThenStopsInside) {
  FaultFlight setup(4.0);
  setup.settings.cmpcc.solver.max_iterations = 1;
  const Flight flight = setup.fly();
  const FlightLog& log = flight.log;
  EXPECT_EQ(countNonFiniteCommands(log), 0);
  const ControllerStatistics& stats = log.statistics;
  EXPECT_EQ(stats.fallbacks, stats.steps);
  EXPECT_GE(stats.failed_solves, stats.steps);
  EXPECT_EQ(stats.rejected_estimates, 0);
  // The first three steps keep the previous plan, the fourth resets and stops, every later one
  // stops again: steps - 3 resets and stops.
  EXPECT_EQ(stats.resets, stats.steps - 3);
  EXPECT_EQ(stats.stops, stats.steps - 3);
  EXPECT_EQ(flight.metrics.fallbacks, stats.steps);
  EXPECT_EQ(flight.metrics.stops, stats.steps - 3);
  for (const FlightTick& tick : log.ticks) {
    if (tick.time > 0.2) {
      EXPECT_EQ(tick.plan_source, static_cast<int>(PlanSource::stop)) << "at " << tick.time;
      EXPECT_EQ(tick.solve_status, static_cast<int>(IpmStatus::max_iterations));
    }
    EXPECT_EQ(tick.failure, static_cast<int>(FailureReason::solver_status));
  }
  // Stopping from 1.6 m/s with the position loop (4 rad/s, damping 0.88): the vehicle comes back
  // to rest at the point of the first stop (the estimate at 0.15 s), inside the corridor: the
  // loop's error decays as exp(-3.5 t), by 1.4e-6 over the 3.85 s left, so about 0.4 um remain
  // of a 0.3 m overshoot (0.5 um measured). A stop point that followed the vehicle would leave
  // it about v / Kv = 0.23 m farther on.
  const Eigen::Vector3d stop_point = log.ticks[15].command_position;
  CMPCC_EXPECT_MEASURED_GT("iteration cap 1: min clearance (m)", flight.metrics.min_clearance_m,
                           0.0);
  CMPCC_EXPECT_MEASURED_LT("iteration cap 1: final distance to the stop point (m)",
                           (log.ticks.back().position - stop_point).norm(), 2e-6);
  EXPECT_LT((log.ticks.back().command_position - stop_point).norm(), 1e-12);
  const nlohmann::json summary = run::metricsToJson(flight.metrics);
  EXPECT_EQ(summary["stops"], stats.steps - 3);
  EXPECT_EQ(summary["failed_solves"], stats.failed_solves);
}

// 2. NaN and Inf samples, single and a 0.5 s burst: each is rejected and counted, the previous
// plan (1 s long) is flown meanwhile, and the lap goes on as if nothing happened.
TEST(FlightFaults, NanAndInfOdometryIsRejectedCountedAndFlownThrough) {
  FaultFlight setup(8.0);
  setup.settings.faults.odometry = {{OdometryFaultKind::nan, 2.01, 0.0},
                                    {OdometryFaultKind::inf, 3.01, 0.0},
                                    {OdometryFaultKind::nan, 4.01, 0.5}};
  const Flight flight = setup.fly();
  const FlightLog& log = flight.log;
  EXPECT_EQ(countNonFiniteCommands(log), 0);
  EXPECT_EQ(log.faulted_odometry_steps, 1 + 1 + 10);
  EXPECT_EQ(log.statistics.rejected_estimates, 12);
  EXPECT_EQ(log.statistics.failed_solves, 0);
  EXPECT_EQ(log.statistics.stops, 0);
  EXPECT_EQ(flight.metrics.rejected_estimates, 12);
  EXPECT_EQ(run::metricsToJson(flight.metrics)["rejected_estimates"], 12);
  // The log says why: 5 command ticks per planner step carry the rejection.
  EXPECT_EQ(ticksWithFailure(log, FailureReason::invalid_estimate), 12 * 5);
  CMPCC_EXPECT_MEASURED_GT("nan/inf: min clearance (m)", flight.metrics.min_clearance_m,
                           cleanFlight().metrics.min_clearance_m - 5e-3);
  CMPCC_EXPECT_MEASURED_LT("nan/inf: max command offset during the burst (m)",
                           maxCommandOffsetBetween(log, 4.0, 4.6), kFaultCommandOffset);
  CMPCC_EXPECT_MEASURED_LT("nan/inf: max error during the burst (m)",
                           maxErrorBetween(log, 4.0, 4.6), kSettledError);
  CMPCC_EXPECT_MEASURED_LT("nan/inf: max error from 1 s after (m)", maxErrorBetween(log, 5.5, 8.0),
                           kSettledError);
}

// Before any estimate is used the controller has no plan: a NaN first sample leaves the vehicle
// on the simulator's initial hold command at the start (the uninitialised plan is at the origin).
TEST(FlightFaults, ANanFirstSampleKeepsTheInitialHoldCommand) {
  FaultFlight setup(2.0);
  setup.settings.faults.odometry = {{OdometryFaultKind::nan, 0.0, 0.0}};
  const Flight flight = setup.fly();
  const FlightLog& log = flight.log;
  EXPECT_EQ(countNonFiniteCommands(log), 0);
  EXPECT_EQ(log.statistics.rejected_estimates, 1);
  const Eigen::Vector3d start = setup.scenario.reference.position(0.0);
  EXPECT_LT((log.ticks.front().command_position - start).norm(), 1e-12);
  EXPECT_LT((log.ticks[4].command_position - start).norm(), 1e-12);
  EXPECT_GT(flight.metrics.min_clearance_m, 0.0);
  // The controller says it had nothing to fly (a stop); the flight did not fly that plan.
  EXPECT_EQ(flight.metrics.stops, 1);
  EXPECT_EQ(log.ticks.front().plan_source, static_cast<int>(PlanSource::stop));
}

// 3. 200 ms without a new sample: the planner's newest keeps its old stamp, so the controller
// rejects it as stale and flies on its previous plan, then resumes.
TEST(FlightFaults, AnOdometryDropoutIsFlownOnThePreviousPlan) {
  FaultFlight setup(8.0);
  setup.settings.faults.odometry = {{OdometryFaultKind::dropout, 4.01, 0.2}};
  const Flight flight = setup.fly();
  const FlightLog& log = flight.log;
  EXPECT_EQ(countNonFiniteCommands(log), 0);
  EXPECT_EQ(log.faulted_odometry_steps, 4);
  EXPECT_EQ(log.statistics.rejected_estimates, 4);
  EXPECT_EQ(ticksWithFailure(log, FailureReason::stale_estimate), 4 * 5);
  EXPECT_EQ(log.statistics.stops, 0);
  CMPCC_EXPECT_MEASURED_GT("dropout: min clearance (m)", flight.metrics.min_clearance_m,
                           cleanFlight().metrics.min_clearance_m - 5e-3);
  CMPCC_EXPECT_MEASURED_LT("dropout: max command offset during it (m)",
                           maxCommandOffsetBetween(log, 4.0, 4.3), kFaultCommandOffset);
  CMPCC_EXPECT_MEASURED_LT("dropout: max error during it (m)", maxErrorBetween(log, 4.0, 4.3),
                           kSettledError);
  CMPCC_EXPECT_MEASURED_LT("dropout: max error from 1 s after (m)", maxErrorBetween(log, 5.2, 8.0),
                           kSettledError);
}

// 4. A stuck estimator repeats its last values for 300 ms with fresh stamps: the stamp check
// cannot see it, the frozen-position check does.
TEST(FlightFaults, FrozenOdometryIsRejectedAndFlownThrough) {
  FaultFlight setup(8.0);
  setup.settings.faults.odometry = {{OdometryFaultKind::frozen, 4.01, 0.3}};
  const Flight flight = setup.fly();
  const FlightLog& log = flight.log;
  EXPECT_EQ(countNonFiniteCommands(log), 0);
  EXPECT_EQ(log.faulted_odometry_steps, 6);
  EXPECT_EQ(log.statistics.rejected_estimates, 6);
  EXPECT_EQ(ticksWithFailure(log, FailureReason::frozen_estimate), 6 * 5);
  CMPCC_EXPECT_MEASURED_GT("frozen: min clearance (m)", flight.metrics.min_clearance_m,
                           cleanFlight().metrics.min_clearance_m - 5e-3);
  CMPCC_EXPECT_MEASURED_LT("frozen: max command offset during it (m)",
                           maxCommandOffsetBetween(log, 4.0, 4.4), kFaultCommandOffset);
  CMPCC_EXPECT_MEASURED_LT("frozen: max error during it (m)", maxErrorBetween(log, 4.0, 4.4),
                           kSettledError);
  CMPCC_EXPECT_MEASURED_LT("frozen: max error from 1 s after (m)", maxErrorBetween(log, 5.3, 8.0),
                           kSettledError);
}

// 5. A start 0.3 m above the corridor (the boxes are 0.35 m half-height): the soft tube keeps
// every solve feasible, the slack says how far outside the plan starts, and the vehicle climbs
// down into the corridor and onto the reference.
TEST(FlightFaults, AStartOutsideTheCorridorComesBackInside) {
  FaultFlight setup(6.0);
  const Eigen::Vector3d start = setup.scenario.reference.position(0.0);
  const auto clearance = [&](double height) {
    double deepest = -1e300;
    for (const Polyhedron& box : setup.scenario.corridor.polyhedra()) {
      deepest = std::max(deepest, -box.signedDistance(start + Eigen::Vector3d(0.0, 0.0, height)));
    }
    return deepest;
  };
  // Straight up from the start, the height where the clearance is -0.3 m (it falls with height
  // above the boxes' tops): bisection.
  double low = 0.0;
  double high = 2.0;
  for (int i = 0; i < 60; ++i) {
    const double middle = 0.5 * (low + high);
    (clearance(middle) > -0.3 ? low : high) = middle;
  }
  setup.settings.initial_position_offset = Eigen::Vector3d(0.0, 0.0, 0.5 * (low + high));
  const Flight flight = setup.fly();
  const FlightLog& log = flight.log;
  EXPECT_EQ(countNonFiniteCommands(log), 0);
  EXPECT_NEAR(log.ticks.front().clearance, -0.3, 1e-3);
  EXPECT_GT(log.ticks.front().tube_slack, 0.2);
  EXPECT_EQ(flight.metrics.fallbacks, 0);
  CMPCC_EXPECT_MEASURED_LT("outside start: back inside for good at (s)", insideFrom(log), 1.0);
  EXPECT_GE(insideFrom(log), 0.0);
  CMPCC_EXPECT_MEASURED_LT("outside start: max error from 3 s on (m)",
                           maxErrorBetween(log, 3.0, 6.0), 4e-3);
}

Corridor shifted(const Corridor& corridor, const Eigen::Vector3d& shift) {
  std::vector<Polyhedron> moved;
  for (const Polyhedron& box : corridor.polyhedra()) {
    moved.emplace_back(box.normals(), box.offsets() + box.normals() * shift);
  }
  return Corridor(std::move(moved));
}

Trajectory shifted(const Trajectory& reference, const Eigen::Vector3d& shift) {
  std::vector<PolynomialSegment> segments;
  for (std::size_t i = 0; i < reference.segmentCount(); ++i) {
    PolynomialSegment segment = reference.segment(i);
    segment.coefficients.col(0) += shift;
    segments.push_back(std::move(segment));
  }
  return Trajectory(reference.startTime(), std::move(segments), reference.topology());
}

// 6. At 3 s the corridor is replaced by the same boxes 0.5 m higher: the vehicle (on the
// reference, the boxes' centre line) is 0.15 m below the new bottom. Tubes then come from the
// nearest box; the vehicle climbs in and flies the lap inside, above the reference.
TEST(FlightFaults, ACorridorSwapThatExcludesTheVehicleIsFlownIntoTheNewCorridor) {
  FaultFlight setup(8.0);
  setup.settings.faults.corridor_swaps.push_back(
      {3.0, shifted(setup.scenario.corridor, Eigen::Vector3d(0.0, 0.0, 0.5))});
  const Flight flight = setup.fly();
  const FlightLog& log = flight.log;
  EXPECT_EQ(countNonFiniteCommands(log), 0);
  CMPCC_EXPECT_MEASURED_LT("corridor swap: clearance just after (m)",
                           minClearanceBetween(log, 3.0, 3.05), -0.1);
  CMPCC_EXPECT_MEASURED_LT("corridor swap: back inside for good at (s)", insideFrom(log), 4.0);
  EXPECT_GE(insideFrom(log), 0.0);
  EXPECT_EQ(flight.metrics.stops, 0);
}

// 7. At 3 s the reference is replaced by the same lap 0.15 m higher (still 0.2 m inside the
// boxes): the re-timing carries over (no jump in t) and the vehicle settles onto the new lap.
TEST(FlightFaults, AReferenceSwapKeepsTheReTimingAndSettlesOnTheNewReference) {
  FaultFlight setup(8.0);
  setup.settings.faults.reference_swaps.push_back(
      {3.0, shifted(setup.scenario.reference, Eigen::Vector3d(0.0, 0.0, 0.15))});
  const Flight flight = setup.fly();
  const FlightLog& log = flight.log;
  EXPECT_EQ(countNonFiniteCommands(log), 0);
  double largest_jump = 0.0;
  for (std::size_t i = 1; i < log.ticks.size(); ++i) {
    largest_jump = std::max(
        largest_jump, std::abs(log.ticks[i].reference_time - log.ticks[i - 1].reference_time));
  }
  // 10 ms ticks at vt <= 1.1 are 0.011 s of t each; at the swap t moves on to the new lap's
  // closest point, which on the climbing and sinking track is a few hundredths of a second away
  // (0.037 s measured in all). A projection onto a wrong part of the lap would be seconds.
  CMPCC_EXPECT_MEASURED_LT("reference swap: largest t step per tick (s)", largest_jump, 0.06);
  CMPCC_EXPECT_MEASURED_GT("reference swap: error to the new lap just after (m)",
                           maxErrorBetween(log, 3.0, 3.05), 0.1);
  CMPCC_EXPECT_MEASURED_GT("reference swap: min clearance (m)", flight.metrics.min_clearance_m,
                           0.15);
  CMPCC_EXPECT_MEASURED_LT("reference swap: max error from 2 s after (m)",
                           maxErrorBetween(log, 5.0, 8.0), 5e-3);
  EXPECT_EQ(flight.metrics.fallbacks, 0);
}

// 8. A 10 N s sideways hit (10 m/s on a 0.98 kg vehicle) throws the vehicle metres out of the
// corridor: no plan can stay inside. The soft tube keeps the solves feasible and reports the
// slack; the vehicle brakes (60 deg tilt: about 17 m/s^2) and flies back.
TEST(FlightFaults, AHitNoPlanCanStayInsideReportsSlackAndComesBack) {
  FaultFlight setup(12.0);
  const double hit_time = 4.0;
  const Eigen::Vector3d tangent = setup.scenario.reference.velocity(hit_time).normalized();
  const Eigen::Vector3d lateral = Eigen::Vector3d::UnitZ().cross(tangent).normalized();
  setup.settings.simulator.disturbances.impulses.push_back({100.0 * lateral, hit_time, 0.1});
  const Flight flight = setup.fly();
  const FlightLog& log = flight.log;
  EXPECT_EQ(countNonFiniteCommands(log), 0);
  CMPCC_EXPECT_MEASURED_LT("10 N s hit: min clearance (m)", flight.metrics.min_clearance_m, -1.0);
  CMPCC_EXPECT_MEASURED_GT("10 N s hit: max tube slack (m)", flight.metrics.max_tube_slack_m, 0.5);
  CMPCC_EXPECT_MEASURED_LT("10 N s hit: back inside for good at (s)", insideFrom(log),
                           hit_time + 4.0);
  EXPECT_GE(insideFrom(log), 0.0);
  CMPCC_EXPECT_MEASURED_LT("10 N s hit: max error from 5 s after (m)",
                           maxErrorBetween(log, hit_time + 5.0, 12.0), 6e-3);
}

// 9. Every solve takes 70 ms of a 50 ms step: the plan of a step becomes usable 70 ms later, and
// the planner, busy meanwhile, skips the step that falls due (a 10 Hz planner with 70 ms
// latency). Deterministic: the same flight twice is the same bit for bit.
TEST(FlightFaults, ASolveLongerThanTheStepSkipsStepsAndKeepsFlyingReproducibly) {
  FaultFlight setup(8.0);
  setup.settings.faults.solve_latency = 0.07;
  const Flight flight = setup.fly();
  const FlightLog& log = flight.log;
  EXPECT_EQ(countNonFiniteCommands(log), 0);
  // Steps at 0 (flown at once), 0.05, then every 0.1 s; the ones between are skipped.
  const long due = static_cast<long>(std::lround(8.0 / 0.05)) + 1;
  EXPECT_EQ(static_cast<long>(log.timings.size()) + log.skipped_planner_steps, due);
  EXPECT_NEAR(static_cast<double>(log.skipped_planner_steps), due / 2.0, 1.0);
  EXPECT_EQ(flight.metrics.skipped_planner_steps, log.skipped_planner_steps);
  EXPECT_EQ(flight.metrics.fallbacks, 0);
  CMPCC_EXPECT_MEASURED_GT("70 ms latency: min clearance (m)", flight.metrics.min_clearance_m,
                           cleanFlight().metrics.min_clearance_m - 5e-3);
  CMPCC_EXPECT_MEASURED_LT("70 ms latency: max error from 1 s on (m)",
                           maxErrorBetween(log, 1.0, 8.0), 5e-3);
  const Flight again = setup.fly();
  ASSERT_EQ(again.log.ticks.size(), log.ticks.size());
  for (std::size_t i = 0; i < log.ticks.size(); ++i) {
    ASSERT_EQ(std::memcmp(again.log.ticks[i].position.data(), log.ticks[i].position.data(),
                          3 * sizeof(double)),
              0)
        << "tick " << i;
  }
}

TEST(FlightFaults, InvalidFaultSpecsAreRejectedNamingTheField) {
  FaultFlight setup(4.0);
  setup.settings.faults.odometry = {{OdometryFaultKind::dropout, -1.0, 0.2}};
  try {
    setup.fly();
    FAIL() << "a negative start time was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("faults.odometry[0].start: -1 is not >= 0"),
              std::string::npos)
        << error.what();
  }
  FaultFlight latency(4.0);
  latency.settings.faults.solve_latency = 1.0;  // a whole plan (20 x 0.05 s)
  EXPECT_THROW(latency.fly(), std::invalid_argument);
  FaultFlight swap(0.0);
  swap.settings.faults.reference_swaps.push_back({1.0, swap.scenario.reference});
  EXPECT_THROW(swap.fly(), std::invalid_argument);
  EXPECT_THROW(odometryFaultKindFrom("nans"), std::invalid_argument);
  EXPECT_EQ(odometryFaultKindFrom("frozen"), OdometryFaultKind::frozen);
}

}  // namespace
}  // namespace cmpcc::sim
