// report_data.json spells a scenario's disturbances as the scenario file does: both come from the
// tables of sim/disturbance_fields.hpp, so the JSON block, written back into a scenario file
// (JSON is YAML), loads as the same DisturbanceSpec bit for bit.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cmpcc/run/run_output.hpp"
#include "cmpcc/scenario/scenario_file.hpp"

namespace cmpcc {
namespace {

const std::string kExamples = std::string(CMPCC_SOURCE_DIR) + "/examples/";

scenario::Scenario loadWithDisturbances(const std::string& name, const std::string& block) {
  const auto dir = std::filesystem::temp_directory_path() / "cmpcc_report_data_disturbances";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << "format: cmpcc-scenario\nversion: 1\nreference: " << kExamples
                      << "lap_reference.yaml\ncorridor: " << kExamples
                      << "lap_corridor.yaml\ndisturbances: " << block << "\n";
  return scenario::loadScenario(path.string());
}

void expectSameSpec(const sim::DisturbanceSpec& a, const sim::DisturbanceSpec& b) {
  EXPECT_EQ(a.constant_wind, b.constant_wind);
  ASSERT_EQ(a.impulses.size(), b.impulses.size());
  for (std::size_t i = 0; i < a.impulses.size(); ++i) {
    EXPECT_EQ(a.impulses[i].force, b.impulses[i].force);
    EXPECT_EQ(a.impulses[i].start_time, b.impulses[i].start_time);
    EXPECT_EQ(a.impulses[i].duration, b.impulses[i].duration);
  }
  ASSERT_EQ(a.fans.size(), b.fans.size());
  for (std::size_t i = 0; i < a.fans.size(); ++i) {
    const sim::Region& r = a.fans[i].region;
    const sim::Region& s = b.fans[i].region;
    EXPECT_EQ(r.shape, s.shape);
    EXPECT_EQ(r.box_min, s.box_min);
    EXPECT_EQ(r.box_max, s.box_max);
    EXPECT_EQ(r.axis_point, s.axis_point);
    EXPECT_EQ(r.axis_direction, s.axis_direction);
    EXPECT_EQ(r.radius, s.radius);
    EXPECT_EQ(r.length, s.length);
    EXPECT_EQ(a.fans[i].wind, b.fans[i].wind);
  }
  ASSERT_EQ(a.gusts.size(), b.gusts.size());
  for (std::size_t i = 0; i < a.gusts.size(); ++i) {
    EXPECT_EQ(a.gusts[i].intensity, b.gusts[i].intensity);
    EXPECT_EQ(a.gusts[i].correlation_time, b.gusts[i].correlation_time);
  }
  EXPECT_EQ(a.mismatch.mass_factor, b.mismatch.mass_factor);
  EXPECT_EQ(a.mismatch.drag_factor, b.mismatch.drag_factor);
  EXPECT_EQ(a.mismatch.motor_factor, b.mismatch.motor_factor);
}

TEST(ReportDataDisturbances, AreSpeltAsTheScenarioFileAndLoadBackAsTheSameSpec) {
  // Numbers that print long (0.1 + 0.2, 1/3) catch a writer that rounds.
  const scenario::Scenario original = loadWithDisturbances(
      "original.yaml",
      "{constant_wind: [0.30000000000000004, -1, 0], "
      "impulses: [{force: [-10, 6, 0], start: 11, duration: 0.1}, "
      "{force: [0, 0, 3], start: 2.5, duration: 0}], "
      "fans: [{box: {min: [1.2, 0.6, 0.5], max: [2.8, 2.4, 2.5]}, wind: [8, -8, 0]}, "
      "{cylinder: {point: [0, 0, 0], direction: [0, 0, 3], radius: 0.3333333333333333, "
      "length: 2}, wind: [0, 0, -4]}], "
      "gusts: [{intensity: 0.5, correlation_time: 0.7}, {intensity: 1}], "
      "mismatch: {mass_factor: 1.1, drag_factor: 0, motor_factor: 0.95}}");
  const nlohmann::json data = run::reportData(original, run::RunResult{});
  nlohmann::json block = data.at("disturbances");
  ASSERT_EQ(block.at("impulses").size(), 2u);
  for (nlohmann::json& hit : block["impulses"]) {
    // The one field the file does not have: where the hit landed (here: on the reference, as
    // no vehicle flew), at the reference's height of the example lap.
    ASSERT_TRUE(hit.contains("point"));
    EXPECT_EQ(hit["point"].size(), 3u);
    hit.erase("point");
  }
  EXPECT_EQ(block.at("fans")[0].at("box").at("min")[0].get<double>(), 1.2);
  EXPECT_EQ(block.at("fans")[1].at("cylinder").at("direction")[2].get<double>(), 3.0);
  EXPECT_EQ(block.at("gusts")[1].at("correlation_time").get<double>(), 0.5);
  EXPECT_FALSE(block.contains("seed"));
  const scenario::Scenario again = loadWithDisturbances("again.yaml", block.dump());
  expectSameSpec(original.disturbances, again.disturbances);
}

TEST(ReportDataDisturbances, DefaultPartsAreLeftOut) {
  const scenario::Scenario calm =
      loadWithDisturbances("calm.yaml", "{constant_wind: [0, 0, 0], mismatch: {mass_factor: 1}}");
  EXPECT_TRUE(run::reportData(calm, run::RunResult{}).at("disturbances").empty());
}

}  // namespace
}  // namespace cmpcc
