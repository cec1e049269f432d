#include "cmpcc/scenario/scenario_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cmpcc/io/load_error.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/scenario/scenario_flight.hpp"

namespace cmpcc::scenario {
namespace {

const std::string kExamples = std::string(CMPCC_SOURCE_DIR) + "/examples/";

std::string writeScenario(const std::string& name, const std::string& body) {
  const auto dir = std::filesystem::path(CMPCC_BINARY_DIR) / "test-scratch" / "scenario_file" /
                   ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << "format: cmpcc-scenario\nversion: 1\nreference: " << kExamples
                      << "lap_reference.yaml\ncorridor: " << kExamples << "lap_corridor.yaml\n"
                      << body;
  return path.string();
}

void expectError(const std::string& body, const std::string& field, const std::string& value) {
  const std::string path = writeScenario("bad.yaml", body);
  try {
    loadScenario(path);
    FAIL() << "accepted: " << body;
  } catch (const io::LoadError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(field), std::string::npos) << what;
    EXPECT_NE(what.find(value), std::string::npos) << what;
  }
}

TEST(ScenarioFile, TheShippedExampleLoadsWithItsDisturbances) {
  const Scenario scenario = loadScenario(kExamples + "lap_fan_scenario.yaml");
  EXPECT_EQ(scenario.name, "lap-fan");
  EXPECT_TRUE(scenario.reference.isClosed());
  EXPECT_DOUBLE_EQ(scenario.reference.duration(), 20.0);
  EXPECT_EQ(scenario.corridor.size(), 36u);
  ASSERT_EQ(scenario.disturbances.fans.size(), 1u);
  EXPECT_DOUBLE_EQ(scenario.disturbances.fans[0].wind.x(), 8.0);
  ASSERT_EQ(scenario.disturbances.impulses.size(), 1u);
  EXPECT_DOUBLE_EQ(scenario.disturbances.impulses[0].start_time, 11.0);
  EXPECT_DOUBLE_EQ(scenario.laps, 1.0);
}

TEST(ScenarioFile, EveryPartParses) {
  const Scenario scenario = loadScenario(writeScenario(
      "full.yaml",
      "laps: 2.5\njerk_limit: 25\ndisturbances:\n  seed: 9\n  constant_wind: [1, 2, 3]\n  fans:\n"
      "    - cylinder: {point: [0, 0, 0], direction: [0, 0, 2], radius: 0.5, length: 2}\n"
      "      wind: [0, 0, -4]\n  gusts:\n    - {intensity: 0.5}\n"
      "  mismatch: {mass_factor: 1.1}\n"));
  EXPECT_DOUBLE_EQ(scenario.laps, 2.5);
  EXPECT_DOUBLE_EQ(scenario.jerk_limit, 25.0);
  EXPECT_EQ(scenario.disturbances.seed, 9u);
  EXPECT_DOUBLE_EQ(scenario.disturbances.constant_wind.z(), 3.0);
  EXPECT_EQ(scenario.disturbances.fans[0].region.shape, sim::RegionShape::cylinder);
  EXPECT_DOUBLE_EQ(scenario.disturbances.gusts[0].correlation_time, 0.5);
  EXPECT_DOUBLE_EQ(scenario.disturbances.mismatch.mass_factor, 1.1);
  EXPECT_DOUBLE_EQ(scenario.disturbances.mismatch.drag_factor, 1.0);
}

TEST(ScenarioFile, BadFieldsNameFileFieldAndValue) {
  expectError(
      "disturbances:\n  fans:\n    - box: {min: [0, 0, 0], max: [1, 1, 1]}\n"
      "      wind: [1, x, 0]\n",
      "disturbances.fans[0].wind[1]", "x");
  expectError("disturbances:\n  impulses:\n    - {force: [1, 2], start: 1, duration: 1}\n",
              "disturbances.impulses[0].force", "[1, 2]");
  expectError("laps: -1\n", "laps", "-1");
  expectError("disturbances:\n  seed: 1.5\n", "disturbances.seed", "1.5");
  expectError("disturbances:\n  fans:\n    - wind: [1, 0, 0]\n", "disturbances.fans[0]", "");
  expectError("disturbances:\n  gusts:\n    - {intensity: .nan}\n",
              "disturbances.gusts[0].intensity", "nan");
}

TEST(ScenarioFile, FaultsParseAndBadOnesNameTheField) {
  const Scenario scenario = loadScenario(
      writeScenario("faults.yaml",
                    "faults:\n  odometry:\n    - {kind: dropout, start: 4, duration: 0.2}\n"
                    "    - {kind: nan, start: 2}\n  solve_latency: 0.07\n"));
  ASSERT_EQ(scenario.faults.odometry.size(), 2u);
  EXPECT_EQ(scenario.faults.odometry[0].kind, sim::OdometryFaultKind::dropout);
  EXPECT_DOUBLE_EQ(scenario.faults.odometry[0].start_time, 4.0);
  EXPECT_DOUBLE_EQ(scenario.faults.odometry[0].duration, 0.2);
  EXPECT_EQ(scenario.faults.odometry[1].kind, sim::OdometryFaultKind::nan);
  EXPECT_DOUBLE_EQ(scenario.faults.odometry[1].duration, 0.0);
  EXPECT_DOUBLE_EQ(scenario.faults.solve_latency, 0.07);
  expectError("faults:\n  odometry:\n    - {kind: nans, start: 1}\n", "faults.odometry[0].kind",
              "nans");
  expectError("faults:\n  odometry:\n    - {kind: nan, start: -1}\n", "faults.odometry[0].start",
              "-1");
  expectError("faults:\n  latency: 0.1\n", "faults.latency", "latency");
}

// The entries are read by their descriptions (sim/disturbance_fields.hpp): every field of an
// entry is known (a misspelt optional one was silently left at its default before), a required
// one is missing by name, and a value out of range fails at its line with the range.
TEST(ScenarioFile, DisturbanceEntriesAreReadByTheirDescription) {
  expectError("disturbances:\n  gusts:\n    - {intensity: 1, correlation_tme: 2}\n",
              "disturbances.gusts[0].correlation_tme", "unknown field");
  expectError("disturbances:\n  impulses:\n    - {force: [1, 0, 0], duration: 1}\n",
              "disturbances.impulses[0]", "missing field 'start'");
  expectError("disturbances:\n  impulses:\n    - {force: [1, 0, 0], start: 1, duration: -0.5}\n",
              "line 7, disturbances.impulses[0].duration", "-0.5 is not >= 0");
  expectError(
      "disturbances:\n  fans:\n    - cylinder: {point: [0, 0, 0], direction: [0, 0, 1], "
      "radius: 0, length: 1}\n      wind: [1, 0, 0]\n",
      "disturbances.fans[0].cylinder.radius", "0 is not > 0");
  expectError(
      "disturbances:\n  fans:\n    - box: {min: [0, 0, 0], max: [1, 1, 1], mid: 1}\n"
      "      wind: [1, 0, 0]\n",
      "disturbances.fans[0].box.mid", "unknown field");
  expectError("disturbances:\n  constant_wind: [0, 100.5, 0]\n", "disturbances.constant_wind",
              "0,100.5,0 is not in [-100, 100] (y)");
  expectError("disturbances:\n  mismatch: {mass_factor: 1, drag: 2}\n",
              "disturbances.mismatch.drag", "unknown field");
  expectError("faults:\n  solve_latency: -1e-9\n", "faults.solve_latency", "-1e-09 is not >= 0");
  expectError("faults:\n  odometry:\n    - {kind: nan, start: 1, durration: 2}\n",
              "faults.odometry[0].durration", "unknown field");
  const Scenario scenario = loadScenario(writeScenario(
      "every.yaml",
      "disturbances:\n  constant_wind: [1, 2, 3]\n"
      "  impulses:\n    - {force: [4, 5, 6], start: 7, duration: 0.25}\n"
      "  fans:\n    - cylinder: {point: [1, 1, 0], direction: [0, 0, 2], radius: 0.5, length: 3}\n"
      "      wind: [0, 0, -4]\n"
      "  gusts:\n    - {intensity: 0.5}\n  mismatch: {drag_factor: 0}\n"));
  const sim::DisturbanceSpec& spec = scenario.disturbances;
  EXPECT_EQ(spec.constant_wind, Eigen::Vector3d(1, 2, 3));
  ASSERT_EQ(spec.impulses.size(), 1u);
  EXPECT_EQ(spec.impulses[0].force, Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(spec.impulses[0].start_time, 7.0);
  EXPECT_EQ(spec.impulses[0].duration, 0.25);
  ASSERT_EQ(spec.fans.size(), 1u);
  EXPECT_EQ(spec.fans[0].region.shape, sim::RegionShape::cylinder);
  EXPECT_EQ(spec.fans[0].region.axis_direction, Eigen::Vector3d(0, 0, 2));
  EXPECT_EQ(spec.fans[0].region.length, 3.0);
  EXPECT_EQ(spec.fans[0].wind, Eigen::Vector3d(0, 0, -4));
  ASSERT_EQ(spec.gusts.size(), 1u);
  EXPECT_EQ(spec.gusts[0].correlation_time, 0.5);  // the struct's default
  EXPECT_EQ(spec.mismatch.drag_factor, 0.0);
  EXPECT_EQ(spec.mismatch.mass_factor, 1.0);
}

// Found by the scenario fuzz target (fuzz/corpus/scenario/huge_seed.yaml): a seed beyond 2^64
// was cast from double to std::uint64_t (undefined behaviour); a misspelt disturbance was
// silently ignored.
TEST(ScenarioFile, SeedsAreExactIntegersAndDisturbanceKeysAreChecked) {
  expectError("disturbances:\n  seed: 94444444444444444444444444444444444444\n",
              "disturbances.seed", "94444444444444444444444444444444444444");
  expectError("disturbances:\n  seed: 9.4e37\n", "disturbances.seed", "9.4e37");
  expectError("disturbances:\n  seed: -1\n", "disturbances.seed", "-1");
  expectError("disturbances:\n  imqulses: []\n", "disturbances.imqulses", "imqulses");
  EXPECT_EQ(loadScenario(writeScenario("max.yaml", "disturbances:\n  seed: 18446744073709551615\n"))
                .disturbances.seed,
            18446744073709551615u);
  EXPECT_EQ(loadScenario(writeScenario("e.yaml", "disturbances:\n  seed: 1e3\n")).disturbances.seed,
            1000u);
}

TEST(ScenarioFile, MissingFileAndWrongFormatAreErrors) {
  EXPECT_THROW(loadScenario(kExamples + "no-such-scenario.yaml"), io::LoadError);
  const auto dir = std::filesystem::path(CMPCC_BINARY_DIR) / "test-scratch" / "scenario_file" /
                   ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "format.yaml") << "format: cmpcc-corridor\nversion: 1\n";
  try {
    loadScenario((dir / "format.yaml").string());
    FAIL();
  } catch (const io::LoadError& error) {
    EXPECT_NE(std::string(error.what()).find("cmpcc-corridor"), std::string::npos);
  }
}

TEST(ScenarioFile, JerkLimitIsOptionalAndChecked) {
  EXPECT_DOUBLE_EQ(loadScenario(writeScenario("none.yaml", "laps: 1\n")).jerk_limit, 0.0);
  EXPECT_DOUBLE_EQ(loadScenario(writeScenario("some.yaml", "jerk_limit: 25\n")).jerk_limit, 25.0);
  expectError("jerk_limit: -3\n", "jerk_limit", "-3");
  expectError("jerk_limit: fast\n", "jerk_limit", "fast");
  expectError("jerk_limit: .inf\n", "jerk_limit", ".inf");
}

TEST(ScenarioFile, MonteCarloRangesAreRangesNumbersOrOff) {
  const Scenario defaults = loadScenario(writeScenario("defaults.yaml", ""));
  EXPECT_DOUBLE_EQ(defaults.montecarlo.hit_impulse.max, MonteCarloSettings{}.hit_impulse.max);
  EXPECT_TRUE(defaults.montecarlo.keep_scenario_disturbances);
  const Scenario scenario = loadScenario(
      writeScenario("montecarlo.yaml",
                    "montecarlo:\n  hit_impulse: [0.5, 2]\n  wind_speed: 3\n  gust_intensity: off\n"
                    "  hit_direction: sphere\n  hit_duration: 0.05\n  motor_factor: [0.9, 1]\n"
                    "  scenario_disturbances: false\n"));
  const MonteCarloSettings& m = scenario.montecarlo;
  EXPECT_TRUE(m.hit_impulse.enabled);
  EXPECT_DOUBLE_EQ(m.hit_impulse.min, 0.5);
  EXPECT_DOUBLE_EQ(m.hit_impulse.max, 2.0);
  EXPECT_DOUBLE_EQ(m.wind_speed.min, 3.0);
  EXPECT_DOUBLE_EQ(m.wind_speed.max, 3.0);
  EXPECT_FALSE(m.gust_intensity.enabled);
  EXPECT_EQ(m.hit_direction, DirectionDistribution::sphere);
  EXPECT_DOUBLE_EQ(m.hit_duration, 0.05);
  EXPECT_DOUBLE_EQ(m.motor_factor.min, 0.9);
  EXPECT_FALSE(m.keep_scenario_disturbances);
  // Untouched ranges keep their defaults.
  EXPECT_DOUBLE_EQ(m.start_offset.max, MonteCarloSettings{}.start_offset.max);
}

TEST(ScenarioFile, BadMonteCarloRangesNameTheField) {
  expectError("montecarlo:\n  wind_speed: [3, 1]\n", "wind_speed.max", "1");
  expectError("montecarlo:\n  hit_impulse: [-1, 1]\n", "hit_impulse.min", "-1");
  expectError("montecarlo:\n  mass_factor: [0, 1]\n", "mass_factor.min", "0");
  expectError("montecarlo:\n  hit_time: [0, 1.5]\n", "hit_time.max", "1.5");
  expectError("montecarlo:\n  wind_sped: 3\n", "montecarlo.wind_sped", "wind_sped");
  expectError("montecarlo:\n  hit_direction: up\n", "montecarlo.hit_direction", "up");
  expectError("montecarlo:\n  start_offset: [0, 1, 2]\n", "montecarlo.start_offset",
              "expected [min, max]");
}

// The montecarlo: keys are the drawn quantities of monteCarloRangeFields(), each read into its
// range and checked against the table's bounds (all of them start at 0).
TEST(ScenarioFile, EveryDrawnRangeOfTheTableIsAKeyCheckedByItsBounds) {
  ASSERT_EQ(monteCarloRangeFields().size(), 14u);
  for (const DrawRangeField& field : monteCarloRangeFields()) {
    const std::string key = field.description.key;
    ASSERT_EQ(field.description.lower, 0.0) << key;
    expectError("montecarlo:\n  " + key + ": [-1, 0.5]\n", "MonteCarloSettings." + key + ".min",
                "-1");
    const Scenario loaded =
        loadScenario(writeScenario("good.yaml", "montecarlo:\n  " + key + ": [0.25, 0.5]\n"));
    EXPECT_EQ((loaded.montecarlo.*field.range).min, 0.25) << key;
    EXPECT_EQ((loaded.montecarlo.*field.range).max, 0.5) << key;
  }
}

TEST(BuiltinScenarios, NamesResolveAndUnknownNamesAreListed) {
  // The hand-made laps (the planner-made ones: tests/scenario/world_scenario.cpp).
  for (const std::string name :
       {"figure-eight", "figure-eight-calm", "figure-eight-fan", "figure-eight-hit"}) {
    const Scenario scenario = builtinScenario(name);
    EXPECT_EQ(scenario.name, name);
    EXPECT_EQ(scenario.corridor.size(), 40u);
    EXPECT_DOUBLE_EQ(scenario.jerk_limit, 30.0);
    EXPECT_FALSE(scenario.world);
  }
  EXPECT_EQ(builtinScenarioNames().front(), "room");  // the default
  EXPECT_THROW(figureEightCorridor(0.1), std::invalid_argument);
  EXPECT_THROW(figureEightCorridor(2.0), std::invalid_argument);
  EXPECT_TRUE(builtinScenario("figure-eight-calm").disturbances.fans.empty());
  EXPECT_FALSE(builtinScenario("figure-eight").disturbances.impulses.empty());
  try {
    builtinScenario("nope");
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("figure-eight-hit"), std::string::npos);
  }
}

}  // namespace
}  // namespace cmpcc::scenario

namespace cmpcc::scenario {
namespace {

// The range sensor and the local cloud of a scenario file, read by their tables: a given field
// replaces the default, the others keep it, a flight flies them, and a bad value or key is an
// error naming the file, the field and the value (the rule between fields too).
TEST(ScenarioFile, RangeSensorAndLocalCloudBlocksAreReadByTheirTables) {
  const Scenario loaded = loadScenario(
      writeScenario("sensor.yaml",
                    "range_sensor:\n  rate: 5\n  latency: 0.1\nlocal_cloud:\n  obstacle_speed: "
                    "2\n  steer_within_allowance: false\n"));
  EXPECT_EQ(loaded.range_sensor.rate, 5.0);
  EXPECT_EQ(loaded.range_sensor.latency, 0.1);
  EXPECT_EQ(loaded.range_sensor.max_range, sim::RangeSensorSettings{}.max_range);
  EXPECT_EQ(loaded.local_cloud.obstacle_speed, 2.0);
  EXPECT_FALSE(loaded.local_cloud.steer_within_allowance);
  EXPECT_EQ(loaded.local_cloud.known_map_band, sim::LocalCloudSettings{}.known_map_band);
  const sim::FlightSettings flight = flightSettings(loaded);
  EXPECT_EQ(flight.range_sensor.rate, 5.0);
  EXPECT_EQ(flight.local_cloud.obstacle_speed, 2.0);
  const Scenario plain = loadScenario(writeScenario("plain.yaml", ""));
  EXPECT_EQ(plain.range_sensor.rate, sim::RangeSensorSettings{}.rate);

  expectError("range_sensor:\n  rate: 0\n", "range_sensor.rate", "0");
  expectError("range_sensor:\n  rat: 5\n", "range_sensor.rat", "rat");
  expectError("range_sensor:\n  min_range: 50\n  max_range: 40\n", "range_sensor", "min_range");
  expectError("local_cloud:\n  obstacle_speed: -1\n", "local_cloud.obstacle_speed", "-1");
  expectError("local_cloud: 3\n", "local_cloud", "3");
}

}  // namespace
}  // namespace cmpcc::scenario
