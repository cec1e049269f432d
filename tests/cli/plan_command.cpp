// `cmpcc plan`, `cmpcc scenario random` and `--scenario` with a world in `check` and `fly`: the
// built executable, its exit codes, messages and files.

#include <gtest/gtest.h>

#include "support/build_kind.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/cli_test_support.hpp"
#include "cmpcc/io/corridor_file.hpp"
#include "cmpcc/io/trajectory_file.hpp"
#include "cmpcc/scenario/scenario_file.hpp"

namespace {

using cmpcc::test::CommandRun;
using cmpcc::test::readFile;
using cmpcc::test::runCmpcc;

std::filesystem::path scratch() {
  // One folder per test: ctest runs the tests of this file in parallel processes.
  return cmpcc::test::scratchDirectory(
      std::string("plan_command/") +
      ::testing::UnitTest::GetInstance()->current_test_info()->name());
}

std::string quote(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST(ScenarioRandom, SameSeedSameBytesAndTheFileLoads) {
  const auto dir = scratch();
  const CommandRun first =
      runCmpcc("scenario random --seed 5 --kind window --out " + quote(dir / "a.yaml"), dir);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(first.out.find("wrote"), std::string::npos);
  const CommandRun again =
      runCmpcc("scenario random --seed 5 --kind window --out " + quote(dir / "b.yaml"), dir);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const std::string text = readFile(dir / "a.yaml");
  EXPECT_EQ(text, readFile(dir / "b.yaml"));
  EXPECT_EQ(text, cmpcc::scenario::randomScenarioYaml(5, cmpcc::planning::WorldKind::window));
  const CommandRun other =
      runCmpcc("scenario random --seed 6 --kind window --out " + quote(dir / "c.yaml"), dir);
  ASSERT_EQ(other.exit_code, 0) << other.err;
  EXPECT_NE(text, readFile(dir / "c.yaml"));
  // The default kind is room.
  ASSERT_EQ(runCmpcc("scenario random --seed 5 --out " + quote(dir / "d.yaml"), dir).exit_code, 0);
  EXPECT_NE(readFile(dir / "d.yaml").find("random-room-5"), std::string::npos);
}

TEST(ScenarioRandom, BadSeedOrKindExits2AndWritesNothing) {
  const auto dir = scratch();
  const auto out = dir / "s.yaml";
  for (const std::string seed : {"-1", "abc", "1.5", "99999999999999999999"}) {
    const CommandRun run = runCmpcc("scenario random --seed " + seed + " --out " + quote(out), dir);
    EXPECT_EQ(run.exit_code, 2) << seed;
    EXPECT_NE(run.err.find("--seed"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("'" + seed + "'"), std::string::npos) << run.err;
  }
  const CommandRun kind = runCmpcc("scenario random --seed 1 --kind cave --out " + quote(out), dir);
  EXPECT_EQ(kind.exit_code, 2);
  EXPECT_NE(kind.err.find("--kind: expected forest, room, window, lap or crossing (value: 'cave')"),
            std::string::npos)
      << kind.err;
  EXPECT_EQ(runCmpcc("scenario random --seed 1", dir).exit_code, 2);  // no --out
  EXPECT_EQ(runCmpcc("scenario", dir).exit_code, 2);                  // no subcommand
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(
      runCmpcc("scenario random --seed 1 --out " + quote(dir / "no-dir" / "s.yaml"), dir).exit_code,
      2);
}

TEST(PlanCommand, WritesCorridorReferencePlanAndReport) {
  const auto dir = scratch();
  const auto out = dir / "plan";
  const CommandRun run = runCmpcc(
      "plan --scenario " + quote(std::string(CMPCC_SOURCE_DIR) + "/examples/hall_scenario.yaml") +
          " --out " + quote(out),
      dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("scenario: hall"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("world: 3 boxes, 2 cylinders, 81 points"), std::string::npos) << run.out;
  for (const char* name : {"corridor.yaml", "reference.yaml", "plan.json", "summary.json",
                           "report_data.json", "report.html"}) {
    EXPECT_TRUE(std::filesystem::exists(out / name)) << name;
  }
  // No time profile: only the planner's reference.
  EXPECT_FALSE(std::filesystem::exists(out / "time_profile.csv"));
  EXPECT_FALSE(std::filesystem::exists(out / "path_reference.yaml"));
  // The written files are the planned track: the same as planning the scenario here.
  const cmpcc::scenario::Scenario planned =
      cmpcc::scenario::loadScenario(std::string(CMPCC_SOURCE_DIR) + "/examples/hall_scenario.yaml");
  const cmpcc::Corridor corridor = cmpcc::io::loadCorridor((out / "corridor.yaml").string());
  ASSERT_EQ(corridor.size(), planned.corridor.size());
  const cmpcc::Trajectory reference = cmpcc::io::loadTrajectory((out / "reference.yaml").string());
  EXPECT_EQ(reference.duration(), planned.reference.duration());  // written exactly
  for (double t = 0.0; t <= reference.duration(); t += 0.37) {
    EXPECT_EQ(reference.position(t), planned.reference.position(t)) << t;
  }
  const nlohmann::json plan = nlohmann::json::parse(readFile(out / "plan.json"));
  EXPECT_EQ(plan["polyhedra"], corridor.size());
  EXPECT_EQ(plan["waypoints"], 5);
  EXPECT_EQ(plan["reference_duration_s"].get<double>(), reference.duration());
  // The planner bounds each axis by max_speed 4 m/s, so |v| <= 4 sqrt(3).
  EXPECT_GT(plan["max_speed_mps"].get<double>(), 1.0);
  EXPECT_LE(plan["max_speed_mps"].get<double>(), 4.0 * std::sqrt(3.0) + 1e-9);
  const nlohmann::json data = nlohmann::json::parse(readFile(out / "report_data.json"));
  EXPECT_EQ(data["world"]["boxes"].size(), 3u);
  EXPECT_EQ(data["world"]["cylinders"].size(), 2u);
  EXPECT_EQ(data["world"]["points"].size(), 3u * 81u);
  EXPECT_EQ(data["taught_path"]["waypoints"].size(), 15u);
  EXPECT_TRUE(data["controllers"].empty());
  EXPECT_EQ(readFile(out / "summary.json"), "{}\n");
  // `cmpcc report` re-creates the plan's report.
  const CommandRun report = runCmpcc("report " + quote(out), dir);
  EXPECT_EQ(report.exit_code, 0) << report.err;
}

TEST(PlanCommand, WithATimeProfileWritesThePathTheProfileAndTheRetimedReference) {
  const auto dir = scratch();
  std::string text = cmpcc::scenario::randomScenarioYaml(4, cmpcc::planning::WorldKind::window);
  const std::size_t at = text.find("time_profile: false");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::string("time_profile: false").size(), "time_profile: true");
  writeText(dir / "s.yaml", text);
  const auto out = dir / "plan";
  const CommandRun run =
      runCmpcc("plan --scenario " + quote(dir / "s.yaml") + " --out " + quote(out), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const cmpcc::scenario::Scenario planned =
      cmpcc::scenario::loadScenario((dir / "s.yaml").string());
  ASSERT_TRUE(planned.time_profile && planned.path_reference);
  // reference.yaml is what `fly` flies: the path re-timed by the profile.
  const cmpcc::Trajectory reference = cmpcc::io::loadTrajectory((out / "reference.yaml").string());
  EXPECT_EQ(reference.duration(), planned.reference.duration());
  EXPECT_NEAR(reference.duration(), planned.time_profile->duration(), 1e-9);
  const cmpcc::Trajectory path = cmpcc::io::loadTrajectory((out / "path_reference.yaml").string());
  EXPECT_EQ(path.duration(), planned.path_reference->duration());
  EXPECT_NE(path.duration(), reference.duration());
  // time_profile.csv: a header and one row per node, in the profile's numbers to 17 digits.
  std::ifstream csv(out / "time_profile.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "time_s,parameter_s,rate,d2s_dt2");
  std::size_t rows = 0;
  double last_time = 0.0, last_parameter = 0.0;
  while (std::getline(csv, line)) {
    ++rows;
    std::sscanf(line.c_str(), "%lf,%lf", &last_time, &last_parameter);
  }
  EXPECT_EQ(rows, planned.time_profile->time.size());
  EXPECT_EQ(last_time, planned.time_profile->time.back());
  EXPECT_EQ(last_parameter, planned.time_profile->parameter.back());
  const nlohmann::json plan = nlohmann::json::parse(readFile(out / "plan.json"));
  EXPECT_TRUE(plan["time_profile"].get<bool>());
  EXPECT_EQ(plan["path_duration_s"].get<double>(), path.duration());
}

// `planner: face_handovers: true`: the planned corridor's consecutive boxes only touch, `check`
// says so (and that the reference is covered), and `fly --reference --corridor` flies it.
TEST(PlanCommand, FaceHandoversMakeTouchingBoxesThatCheckAndFly) {
  const auto dir = scratch();
  std::string text = cmpcc::scenario::randomScenarioYaml(4, cmpcc::planning::WorldKind::window);
  const std::size_t at = text.find("time_profile: false");
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "face_handovers: true\n  ");
  writeText(dir / "s.yaml", text);
  const auto out = dir / "plan";
  const CommandRun run =
      runCmpcc("plan --scenario " + quote(dir / "s.yaml") + " --out " + quote(out), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const cmpcc::Corridor corridor = cmpcc::io::loadCorridor((out / "corridor.yaml").string());
  ASSERT_GE(corridor.size(), 2u);
  const std::string files = " --reference " + quote(out / "reference.yaml") + " --corridor " +
                            quote(out / "corridor.yaml");
  const CommandRun check = runCmpcc("check --json" + files, dir);
  ASSERT_EQ(check.exit_code, 0) << check.err;
  const nlohmann::json report = nlohmann::json::parse(check.out);
  EXPECT_TRUE(report["covered"].get<bool>()) << check.out;
  EXPECT_EQ(report["non_overlapping"].size(), corridor.size() - 1) << check.out;
  const CommandRun fly = runCmpcc("fly" + files + " --out " + quote(dir / "flight"), dir);
  EXPECT_EQ(fly.exit_code, 0) << fly.err;
  const nlohmann::json summary = nlohmann::json::parse(readFile(dir / "flight" / "summary.json"));
  EXPECT_EQ(summary["cmpcc"]["corridor_exits"].get<int>(), 0) << summary.dump();
}

TEST(PlanCommand, BadInputExits2AndWritesNothing) {
  const auto dir = scratch();
  const auto out = dir / "plan";
  // A bad planner field: the message names the file, the field and the value.
  const auto bad = dir / "bad.yaml";
  writeText(bad, "format: cmpcc-scenario\nversion: 1\nworld: " + std::string(CMPCC_SOURCE_DIR) +
                     "/examples/world_hall.yaml\npath: {waypoints: [[-8, 0, 1.2], [8, 0, 1.2]]}\n"
                     "planner: {corridor: sphere}\n");
  CommandRun run = runCmpcc("plan --scenario " + quote(bad) + " --out " + quote(out), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "cmpcc plan: error: " + bad.string() +
                         ": line 5, planner.corridor: expected box or polyhedron (value: "
                         "'sphere')\n");
  EXPECT_TRUE(run.out.empty());
  // A planning failure: a waypoint inside a wall.
  const auto blocked = dir / "blocked.yaml";
  writeText(blocked,
            "format: cmpcc-scenario\nversion: 1\nworld: " + std::string(CMPCC_SOURCE_DIR) +
                "/examples/world_hall.yaml\npath: {waypoints: [[-4, 2, 1.2], [8, 0, 1.2]]}\n");
  run = runCmpcc("plan --scenario " + quote(blocked) + " --out " + quote(out), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(blocked.string() + ": world + path: planning failed: path.waypoints[0]"),
            std::string::npos)
      << run.err;
  // Missing file, missing --out.
  EXPECT_EQ(runCmpcc("plan --scenario " + quote(dir / "none.yaml") + " --out " + quote(out), dir)
                .exit_code,
            2);
  EXPECT_EQ(runCmpcc("plan --scenario " + quote(bad), dir).exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CheckCommand, ScenarioOptionChecksThePlannedTrack) {
  const auto dir = scratch();
  const std::string hall = quote(std::string(CMPCC_SOURCE_DIR) + "/examples/hall_scenario.yaml");
  const CommandRun run = runCmpcc("check --scenario " + hall, dir);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("scenario: "), std::string::npos);
  EXPECT_NE(run.out.find("planned from its world and path"), std::string::npos);
  EXPECT_NE(run.out.find("result: covered"), std::string::npos) << run.out;
  const CommandRun json = runCmpcc("check --json --scenario figure-eight-calm", dir);
  EXPECT_EQ(json.exit_code, 0) << json.err;
  EXPECT_EQ(nlohmann::json::parse(json.out)["scenario"], "figure-eight-calm");
  const CommandRun both = runCmpcc("check --scenario " + hall + " --reference x.yaml", dir);
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.err.find("cannot be combined"), std::string::npos) << both.err;
  const CommandRun none = runCmpcc("check", dir);
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("unless --scenario"), std::string::npos) << none.err;
}

// plan -> check -> fly on random scenarios: the written files pass `cmpcc check`, and CMPCC
// flies the scenario undisturbed without leaving the corridor. 5 seeds per kind (20 scenarios,
// as the issue asks), one test per
// kind so that ctest runs the kinds in parallel.
void roundTrip(const std::string& kind) {
  const auto dir = scratch();
  // 5 seeds per kind, 1 under the sanitizers (support/build_kind.hpp).
  const int seeds = static_cast<int>(::cmpcc::test::repetitions(5, 1));
  for (int seed = 1; seed <= seeds; ++seed) {
    SCOPED_TRACE(kind + " seed " + std::to_string(seed));
    const auto file = dir / ("s" + std::to_string(seed) + ".yaml");
    const auto plan = dir / ("plan" + std::to_string(seed));
    const auto fly = dir / ("fly" + std::to_string(seed));
    CommandRun run = runCmpcc("scenario random --seed " + std::to_string(seed) + " --kind " + kind +
                                  " --out " + quote(file),
                              dir);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    run = runCmpcc("plan --scenario " + quote(file) + " --out " + quote(plan), dir);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    run = runCmpcc("check --reference " + quote(plan / "reference.yaml") + " --corridor " +
                       quote(plan / "corridor.yaml"),
                   dir);
    EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
    run =
        runCmpcc("fly --scenario " + quote(file) + " --controller cmpcc --out " + quote(fly), dir);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const nlohmann::json summary = nlohmann::json::parse(readFile(fly / "summary.json"));
    EXPECT_TRUE(summary["cmpcc"]["completed"].get<bool>()) << run.out;
    EXPECT_EQ(summary["cmpcc"]["corridor_exits"], 0) << run.out;
    const nlohmann::json data = nlohmann::json::parse(readFile(fly / "report_data.json"));
    EXPECT_TRUE(data.contains("world"));
  }
}

TEST(PlanRoundTrip, Forest) { roundTrip("forest"); }
TEST(PlanRoundTrip, Room) { roundTrip("room"); }
TEST(PlanRoundTrip, Window) { roundTrip("window"); }
TEST(PlanRoundTrip, Lap) { roundTrip("lap"); }

}  // namespace
