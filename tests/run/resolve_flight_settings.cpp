// run::resolveFlightSettings, the one writer of a flight's settings: the simulated vehicle's
// defaults, then the scenario, then the options, then the Monte Carlo draw, each step over the
// one before; and the callers (prepareFlight, studyFlightSettings) flying what it resolves.

#include "cmpcc/run/resolve_flight_settings.hpp"

#include <gtest/gtest.h>

#include "cmpcc/run/flight_request.hpp"
#include "cmpcc/run/monte_carlo.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/scenario/scenario_flight.hpp"

namespace cmpcc::run {
namespace {

ControllerOptions jerkOption(const char* text) {
  ControllerOptions options;
  addSetting(options, optionAssignment(*findSetting("mpc.jerk_limit"), text));
  return options;
}

// The jerk bound of each step: the library's 8 is never a simulated flight's; the simulated
// vehicle's 30 unless the scenario states its own; an option over both.
TEST(ResolveFlightSettings, EachStepWinsOverTheOneBefore) {
  EXPECT_EQ(MpcSettings{}.jerk_limit, Eigen::Vector3d::Constant(8.0));
  scenario::Scenario scenario = scenario::builtinScenario("figure-eight-calm");
  scenario.jerk_limit = 0.0;
  EXPECT_EQ(resolveFlightSettings(scenario, {}).cmpcc.mpc.jerk_limit,
            Eigen::Vector3d::Constant(scenario::kSimulatedVehicleJerkLimit));
  EXPECT_EQ(scenario::simulatedFlightDefaults().cmpcc.mpc.jerk_limit,
            Eigen::Vector3d::Constant(scenario::kSimulatedVehicleJerkLimit));
  scenario.jerk_limit = 12.0;
  EXPECT_EQ(resolveFlightSettings(scenario, {}).cmpcc.mpc.jerk_limit,
            Eigen::Vector3d::Constant(12.0));
  FlightOverrides overrides;
  overrides.controller = jerkOption("3");
  EXPECT_EQ(resolveFlightSettings(scenario, overrides).cmpcc.mpc.jerk_limit,
            Eigen::Vector3d::Constant(3.0));
  // No override leaves the scenario's settings as scenario::flightSettings gives them.
  const sim::FlightSettings plain = resolveFlightSettings(scenario, {});
  const sim::FlightSettings direct = scenario::flightSettings(scenario);
  for (const SettingDescription& setting : controllerSettingsDescription()) {
    EXPECT_EQ(settingValue(plain.cmpcc, setting), settingValue(direct.cmpcc, setting))
        << setting.key;
  }
  EXPECT_EQ(plain.laps, direct.laps);
  EXPECT_EQ(plain.plan_snapshot_every, direct.plan_snapshot_every);
}

// A scenario's solve latency is kept unless the option gives one (`cmpcc fly` wrote 0 over it).
TEST(ResolveFlightSettings, AnOptionNotGivenKeepsTheScenariosValue) {
  scenario::Scenario scenario = scenario::builtinScenario("figure-eight-calm");
  scenario.faults.solve_latency = 0.02;
  scenario.laps = 2.0;
  FlightRequest request;
  EXPECT_EQ(prepareFlight(request, scenario).settings.faults.solve_latency, 0.02);
  EXPECT_EQ(prepareFlight(request, scenario).settings.laps, 2.0);
  request.injected_latency = 0.01;
  request.laps = 0.5;
  request.duration = 3.0;
  const sim::FlightSettings changed = prepareFlight(request, scenario).settings;
  EXPECT_EQ(changed.faults.solve_latency, 0.01);
  EXPECT_EQ(changed.laps, 0.5);
  EXPECT_EQ(changed.duration, 3.0);
  // A study and a fly of the same scenario and options resolve the same settings (but for the
  // study's plan snapshots).
  StudySpec spec;
  spec.controller = jerkOption("20,20,10");
  spec.laps = 0.5;
  request.controller = spec.controller;
  request.injected_latency = 0.0;
  request.duration = 0.0;
  const sim::FlightSettings study = studyFlightSettings(scenario, spec);
  const sim::FlightSettings fly = prepareFlight(request, scenario).settings;
  EXPECT_EQ(study.faults.solve_latency, 0.02);
  EXPECT_EQ(fly.faults.solve_latency, 0.02);
  EXPECT_EQ(study.cmpcc.mpc.jerk_limit, Eigen::Vector3d(20, 20, 10));
  EXPECT_EQ(fly.cmpcc.mpc.jerk_limit, study.cmpcc.mpc.jerk_limit);
  EXPECT_EQ(study.plan_snapshot_every, 0);
  EXPECT_GT(fly.plan_snapshot_every, 0);
}

// The draw comes last: on top of the options, of every seed (draws from several seeds and runs).
TEST(ResolveFlightSettings, TheDrawIsAppliedLastAndAsTheStudyAppliesIt) {
  const scenario::Scenario scenario = scenario::builtinScenario("room");
  FlightOverrides overrides;
  overrides.duration = 4.0;
  const sim::FlightSettings undrawn = resolveFlightSettings(scenario, overrides);
  for (const std::uint64_t seed : {1u, 7u}) {
    for (const std::uint64_t run : {0u, 3u}) {
      const MonteCarloDraw draw = drawRun(seed, run, scenario.montecarlo, std::nullopt,
                                          nominalFlightDuration(scenario.reference, undrawn));
      const DrawStep step{draw, scenario.montecarlo};
      const sim::FlightSettings drawn = resolveFlightSettings(scenario, overrides, &step);
      sim::FlightSettings by_hand = undrawn;
      applyDraw(draw, scenario.montecarlo, by_hand);
      EXPECT_EQ(drawn.simulator.disturbances.seed, by_hand.simulator.disturbances.seed);
      EXPECT_EQ(drawn.simulator.odometry.seed, by_hand.simulator.odometry.seed);
      EXPECT_EQ(drawn.simulator.odometry.delay, by_hand.simulator.odometry.delay);
      EXPECT_EQ(drawn.initial_position_offset, by_hand.initial_position_offset);
      EXPECT_EQ(drawn.simulator.disturbances.impulses.size(),
                by_hand.simulator.disturbances.impulses.size());
      EXPECT_EQ(drawn.duration, 4.0);
      EXPECT_NE(drawn.simulator.odometry.seed, undrawn.simulator.odometry.seed);
    }
  }
}

}  // namespace
}  // namespace cmpcc::run
