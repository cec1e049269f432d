// What CMPCC buys under physical disturbances, on the built-in scenarios: a fan that pushes the
// tracking baseline out of the corridor but not CMPCC, and a hit that throws CMPCC half a metre
// off, after which it stays inside, rejoins the reference and re-times (lags) its progress.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/scenario/scenario_flight.hpp"
#include "cmpcc/sim/flight_metrics.hpp"
#include "cmpcc/sim/flight_run.hpp"
#include "support/measured.hpp"

namespace cmpcc::sim {
namespace {

FlightLog fly(const scenario::Scenario& scenario, const FlightSettings& settings) {
  return runFlight(scenario.reference, scenario.corridor, settings);
}

double maxError(const FlightLog& log, double from, double to) {
  double worst = 0.0;
  for (const FlightTick& tick : log.ticks) {
    if (tick.time >= from && tick.time <= to) worst = std::max(worst, tick.tracking_error);
  }
  return worst;
}

TEST(DisturbanceRejection, FanPushesTheBaselineOutOfTheCorridorButNotCmpcc) {
  const scenario::Scenario fan = scenario::builtinScenario("figure-eight-fan");
  const FlightLog cmpcc = fly(fan, scenario::flightSettings(fan, ControllerKind::cmpcc));
  const FlightLog tracking = fly(fan, scenario::flightSettings(fan, ControllerKind::tracking));
  const FlightMetrics with = computeMetrics(cmpcc);
  const FlightMetrics baseline = computeMetrics(tracking);
  // The fan blows 16 m/s across the first leg: about 10 N of drag, 1 g sideways. The baseline's
  // PD loop (16 /s^2) settles about 0.6 m off and leaves the 0.5 m half-width box.
  EXPECT_GE(baseline.corridor_exits, 1);
  EXPECT_LT(baseline.min_clearance_m, 0.0);
  EXPECT_GT(baseline.max_tracking_error_m, 0.5);
  // CMPCC estimates the push within a few steps and compensates it: the margin it keeps (about
  // 0.12 m here) is well above the vehicle's few-millimetre step-to-step motion.
  EXPECT_TRUE(with.completed);
  EXPECT_EQ(with.corridor_exits, 0);
  // Measured (re-measure: run this executable, it prints them): 0.124 m clearance (bound: 40 %
  // of it), max error 0.65 of the baseline's (bound 0.75: the claim is "clearly less"), rms
  // 0.061 m (bound ~3x).
  CMPCC_EXPECT_MEASURED_GT("fan cmpcc min clearance (m)", with.min_clearance_m, 0.05);
  CMPCC_EXPECT_MEASURED_LT("fan cmpcc max tracking error / baseline's",
                           with.max_tracking_error_m / baseline.max_tracking_error_m, 0.75);
  CMPCC_EXPECT_MEASURED_LT("fan cmpcc rms tracking error (m)", with.rms_tracking_error_m, 0.2);
  EXPECT_EQ(with.fallbacks, 0);

  // Half a second into the fan the estimate has converged to the drag the fan adds (force /
  // mass): the step change of ~11.5 m/s^2 decays by (1 - 0.5)^10 = 0.1 % in the ten 50 ms
  // observer updates, and the fan's force changes by less than 1 m/s^3 there, so the estimate's
  // 50-100 ms staleness accounts for under 1 %. What is left is a steady offset of ~1.6 m/s^2
  // (measured: worst 14.4 %, mean 9.9 % of the truth), the part of the commanded acceleration
  // the flight controller does not realise under a 1 g side load, which the estimate absorbs
  // and the truth does not contain. Bounds: worst 25 % and mean 15 %, room for that offset to
  // move with the formulation; an observer at a fifth of its gain (0.9^10 = 35 % left) fails.
  int checked = 0;
  double worst_relative = 0.0;
  double mean_relative = 0.0;
  for (std::size_t i = 0; i + 1 < cmpcc.ticks.size(); ++i) {
    const FlightTick& tick = cmpcc.ticks[i];
    bool in_fan_half_a_second = tick.disturbance_force.norm() > 5.0;
    for (std::size_t j = i; j > 0 && j + 50 > i; --j) {
      in_fan_half_a_second = in_fan_half_a_second && cmpcc.ticks[j].disturbance_force.norm() > 5.0;
    }
    if (!in_fan_half_a_second || i < 50) continue;
    const Eigen::Vector3d truth = tick.disturbance_force / QuadrotorParams().mass;
    const double relative = (tick.disturbance_estimate - truth).norm() / truth.norm();
    worst_relative = std::max(worst_relative, relative);
    EXPECT_LT(relative, 0.25) << "t " << tick.time;
    mean_relative += relative;
    ++checked;
  }
  cmpcc::test::printMeasured("fan worst relative estimate error", worst_relative, "<", 0.25);
  EXPECT_GT(checked, 20);
  CMPCC_EXPECT_MEASURED_LT("fan mean relative estimate error", mean_relative / std::max(checked, 1),
                           0.15);
}

TEST(DisturbanceRejection, WithoutTheObserverTheFanPushesCmpccOutToo) {
  // The paper's controller (no disturbance estimate, re-based on the measured state every step)
  // has no integral action: the documented reason for the observer (docs/decisions.md).
  const scenario::Scenario fan = scenario::builtinScenario("figure-eight-fan");
  FlightSettings settings = scenario::flightSettings(fan, ControllerKind::cmpcc);
  settings.cmpcc.disturbance_observer.enabled = false;
  const FlightMetrics metrics = computeMetrics(fly(fan, settings));
  EXPECT_GE(metrics.corridor_exits, 1);
}

TEST(DisturbanceRejection, AfterAHitCmpccStaysInsideRejoinsAndLags) {
  const scenario::Scenario hit = scenario::builtinScenario("figure-eight-hit");
  ASSERT_EQ(hit.disturbances.impulses.size(), 1u);
  const ImpulseDisturbance& impulse = hit.disturbances.impulses.front();
  const double hit_time = impulse.start_time;
  const FlightLog log = fly(hit, scenario::flightSettings(hit, ControllerKind::cmpcc));
  const FlightMetrics metrics = computeMetrics(log);

  // 3 N s sideways: thrown at least half a metre off the reference...
  EXPECT_GE(maxError(log, hit_time, hit_time + 2.0), 0.5);
  // ...inside the corridor throughout, and back within 10 cm two seconds later, to stay.
  EXPECT_EQ(metrics.corridor_exits, 0);
  EXPECT_GT(metrics.min_clearance_m, 0.0);
  EXPECT_TRUE(metrics.completed);
  // Rejoined: ~3x the measured 3.5 mm from 2 s after the hit on, and 1.3 mm before it.
  CMPCC_EXPECT_MEASURED_LT("hit: max error 2-6 s after (m)",
                           maxError(log, hit_time + 2.0, hit_time + 6.0), 0.011);
  CMPCC_EXPECT_MEASURED_LT("hit: max error before (m)", maxError(log, 0.0, hit_time), 4e-3);
  EXPECT_EQ(metrics.fallbacks, 0);

  // The re-timing: before the hit t runs with the clock; while the drone is off the path progress
  // slows (the paper's time profile: vt dips, measured 0.926), and the progress-rate term
  // w (vt - 1)^2 (docs/decisions.md, "Progress") brings the clock back once it has rejoined:
  // measured lag 0.0007 s three seconds after the hit (it was 0.1-0.2 s with the linear term
  // alone, which never recovers lost time).
  const auto lagAt = [&](double time) {
    for (const FlightTick& tick : log.ticks) {
      if (tick.time >= time)
        return tick.time - (tick.reference_time - log.ticks.front().reference_time);
    }
    return 0.0;
  };
  const double lag_before = lagAt(hit_time - 0.1);
  const double lag_after = lagAt(hit_time + 3.0);
  EXPECT_LT(std::abs(lag_before), 0.05);
  EXPECT_LT(std::abs(lag_after), 0.05);
  double slowest = 1.0;
  for (const FlightTick& tick : log.ticks) {
    if (tick.time > hit_time && tick.time < hit_time + 2.0) {
      slowest = std::min(slowest, tick.progress_rate);
    }
  }
  EXPECT_LT(slowest, 0.95);
}

TEST(DisturbanceRejection, ThrownOutOfANarrowCorridorCmpccComesBackAndSettles) {
  // The 3 N s hit of figure-eight-hit in the 0.5 m half-width corridor: no controller can stay
  // inside, the question is what happens next. With the tube penalty at 1e3 the return was so
  // violent that the vehicle swung from wall to wall with a growing amplitude (3 m off, 9
  // exits); the default penalty (docs/decisions.md) brings it back inside within half a second.
  scenario::Scenario calm = scenario::builtinScenario("figure-eight-calm");
  const scenario::Scenario hit = scenario::builtinScenario("figure-eight-hit");
  calm.disturbances = hit.disturbances;
  const double hit_time = hit.disturbances.impulses.front().start_time;
  const FlightLog log = fly(calm, scenario::flightSettings(calm, ControllerKind::cmpcc));
  const FlightMetrics metrics = computeMetrics(log);
  EXPECT_TRUE(metrics.reached_end);
  EXPECT_EQ(metrics.corridor_exits, 1);
  EXPECT_LT(metrics.time_outside_s, 0.5);
  double last_outside = 0.0;
  for (const FlightTick& tick : log.ticks) {
    if (tick.clearance < 0.0) last_outside = tick.time;
  }
  EXPECT_LT(last_outside, hit_time + 1.0);
  // Measured: 0.88 mm 3-6 s after the hit (bound ~3x), 0.22 s outside and a final lag of
  // 0.45 s (bounds ~2x: the lead's tube margin moves the excursion).
  CMPCC_EXPECT_MEASURED_LT("narrow hit: max error 3-6 s after (m)",
                           maxError(log, hit_time + 3.0, hit_time + 6.0), 2.7e-3);
  CMPCC_EXPECT_MEASURED_LT("narrow hit: time outside (s)", metrics.time_outside_s, 0.5);
  CMPCC_EXPECT_MEASURED_LT("narrow hit: final time lag (s)", metrics.final_time_lag_s, 1.0);
  EXPECT_EQ(metrics.fallbacks, 0);
}

TEST(DisturbanceRejection, NoisyDelayedOdometryDoesNotUnsettleTheEstimate) {
  // The estimate differences velocities 50 ms apart. Per axis, with white velocity noise s, gain g
  // and step T, d_k+1 = (1 - g) d_k + (g / T)(n_k - n_k-1) has the stationary standard deviation
  // (g / T) s sqrt(2 / (2 - g)) = 0.58 m/s^2 for s = 5 cm/s: the norm of three such has the mean
  // 1.6 x 0.58 = 0.92 and exceeds 4.5 x 0.58 = 2.6 with probability ~1e-4 per step.
  const scenario::Scenario calm = scenario::builtinScenario("figure-eight-calm");
  FlightSettings settings = scenario::flightSettings(calm, ControllerKind::cmpcc);
  settings.simulator.odometry.position_noise_std = 0.01;
  settings.simulator.odometry.velocity_noise_std = 0.05;
  settings.simulator.odometry.delay = 0.01;
  const FlightLog log = fly(calm, settings);
  const FlightMetrics metrics = computeMetrics(log);
  EXPECT_TRUE(metrics.completed);
  EXPECT_EQ(metrics.corridor_exits, 0);
  // With 1 cm position noise: measured 11.5 mm rms and 31.6 mm max; rms bound 2x (it is a mean
  // over 2000 ticks and moves little), max bound ~2x.
  CMPCC_EXPECT_MEASURED_LT("noisy rms tracking error (m)", metrics.rms_tracking_error_m, 0.025);
  CMPCC_EXPECT_MEASURED_LT("noisy max tracking error (m)", metrics.max_tracking_error_m, 0.065);
  EXPECT_EQ(metrics.fallbacks, 0);
  double largest = 0.0;
  double mean_norm = 0.0;
  for (const FlightTick& tick : log.ticks) {
    largest = std::max(largest, tick.disturbance_estimate.norm());
    mean_norm += tick.disturbance_estimate.norm() / static_cast<double>(log.ticks.size());
  }
  const double sigma = (0.5 / 0.05) * 0.05 * std::sqrt(2.0 / 1.5);
  CMPCC_EXPECT_MEASURED_LT("noisy largest estimate (m/s^2)", largest, 4.5 * sigma);
  CMPCC_EXPECT_MEASURED_LT("noisy mean estimate norm (m/s^2)", mean_norm, 1.25 * 1.6 * sigma);
}

TEST(DisturbanceRejection, DefaultScenarioBaselineExitsCmpccDoesNot) {
  const scenario::Scenario scenario =
      scenario::builtinScenario(scenario::builtinScenarioNames()[0]);
  const FlightMetrics with =
      computeMetrics(fly(scenario, scenario::flightSettings(scenario, ControllerKind::cmpcc)));
  const FlightMetrics baseline =
      computeMetrics(fly(scenario, scenario::flightSettings(scenario, ControllerKind::tracking)));
  EXPECT_GE(baseline.corridor_exits, 1);
  EXPECT_EQ(with.corridor_exits, 0);
  EXPECT_TRUE(with.completed);
}

}  // namespace
}  // namespace cmpcc::sim
