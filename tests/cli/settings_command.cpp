// `cmpcc settings` and the generic `--set KEY=VALUE` of `cmpcc fly` and `cmpcc montecarlo`
// through the executable: the table, a setting reaching the flight (the solver's iteration cap),
// the study's record and replay, and bad assignments exiting 2 with nothing written.

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_test_support.hpp"
#include "cmpcc/mpc/settings_description.hpp"
#include "cmpcc/planning/global_planner.hpp"

namespace cmpcc {
namespace {

using test::readFile;
using test::runCmpcc;
using test::scratchDirectory;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The largest value of the `iterations` column of timing_cmpcc.csv.
int largestIterations(const std::string& timing) {
  std::istringstream lines(timing);
  std::string line;
  std::getline(lines, line);  // time,solve_us,step_us,iterations,step_cpu_us
  int largest = -1;
  while (std::getline(lines, line)) {
    std::istringstream cells(line);
    std::string cell;
    for (int column = 0; column < 4; ++column) std::getline(cells, cell, ',');
    largest = std::max(largest, std::stoi(cell));
  }
  return largest;
}

TEST(SettingsCommand, JsonAndMarkdownListEverySetting) {
  const auto scratch = scratchDirectory("settings_command");
  const test::CommandRun json = runCmpcc("settings --json", scratch);
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json table = nlohmann::json::parse(json.out);
  const std::vector<SettingDescription>& all = controllerSettingsDescription();
  ASSERT_EQ(table.size(), all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(table[i].at("key").get<std::string>(), all[i].key);
    EXPECT_EQ(table[i].at("rule").get<std::string>(), all[i].rule);
    for (const char* field : {"kind", "unit", "default", "lower", "upper", "help"}) {
      EXPECT_TRUE(table[i].contains(field)) << all[i].key << "." << field;
    }
  }
  EXPECT_EQ(table[1].at("key"), "mpc.horizon");
  EXPECT_EQ(table[1].at("default"), 20);
  const test::CommandRun markdown = runCmpcc("settings --markdown", scratch);
  ASSERT_EQ(markdown.exit_code, 0) << markdown.err;
  EXPECT_TRUE(
      contains(markdown.out,
               "| `solver.max_iterations` (`--max-iterations`) | integer |  | 25 | [1, 1000] |"))
      << markdown.out;
  // A flight's default where it is not the library's: the simulated vehicle's jerk bound.
  EXPECT_TRUE(contains(markdown.out,
                       "| `mpc.jerk_limit` (`--jerk-limit`) | vector3 | m/s^3 | "
                       "8,8,8 (a flight: 30,30,30) | [0.01, 1000] |"))
      << markdown.out;
  EXPECT_TRUE(contains(markdown.out, "| `odometry.delay` | real | s | 0 | [0, 10] |"))
      << markdown.out;
  EXPECT_TRUE(contains(markdown.out,
                       "| `montecarlo.wind_speed` | range | m/s | 0,4 | min <= max, "
                       "each >= 0 |"))
      << markdown.out;
  EXPECT_TRUE(contains(markdown.out, "# Planner settings")) << markdown.out;
  EXPECT_TRUE(contains(markdown.out, "| `planner.dt` | real | s | 0.02 | [0.005, 0.1] |"))
      << markdown.out;
  const test::CommandRun text = runCmpcc("settings", scratch);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_TRUE(contains(text.out,
                       "mpc.jerk_limit  --jerk-limit  vector3  m/s^3  default 8,8,8 (a flight: "
                       "30,30,30)"))
      << text.out;
}

TEST(SettingsCommand, PlannerListsEveryPlannerSetting) {
  const auto scratch = scratchDirectory("settings_planner");
  const test::CommandRun json = runCmpcc("settings --planner --json", scratch);
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json table = nlohmann::json::parse(json.out);
  const SettingFields<planning::PlannerSettings> fields = planning::plannerSettingFields();
  ASSERT_EQ(table.size(), fields.size());
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const SettingDescription& setting = fields.first[i].description;
    EXPECT_EQ(table[i].at("key").get<std::string>(), std::string("planner.") + setting.key);
    EXPECT_EQ(table[i].at("rule").get<std::string>(), settingRuleText(setting));
    EXPECT_EQ(table[i].at("lower").get<double>(), setting.lower);
    EXPECT_EQ(table[i].at("upper").get<double>(), setting.upper);
  }
  EXPECT_EQ(table[5].at("key"), "planner.dt");
  EXPECT_EQ(table[5].at("default"), 0.02);
  const test::CommandRun text = runCmpcc("settings --planner", scratch);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_TRUE(contains(text.out, "planner.max_speed  real  m/s  default 4  range [0.5, 50]"))
      << text.out;
  EXPECT_FALSE(contains(text.out, "mpc.horizon")) << text.out;
  EXPECT_NE(runCmpcc("settings --planner --markdown", scratch).exit_code, 0);
}

TEST(SettingsCommand, SetReachesTheSolversIterationCapInFly) {
  const auto scratch = scratchDirectory("settings_fly");
  const std::string fly =
      "fly --scenario figure-eight-calm --controller cmpcc --no-undisturbed --duration 2 ";
  const test::CommandRun free_run =
      runCmpcc(fly + "--out '" + (scratch / "free").string() + "'", scratch);
  ASSERT_EQ(free_run.exit_code, 0) << free_run.err;
  const test::CommandRun capped = runCmpcc(
      fly + "--set solver.max_iterations=1 --out '" + (scratch / "capped").string() + "'", scratch);
  ASSERT_EQ(capped.exit_code, 0) << capped.err;
  // A warm solve and its cold retry: at most 2 iterations a step with the cap at 1.
  EXPECT_GT(largestIterations(readFile(scratch / "free" / "timing_cmpcc.csv")), 2);
  EXPECT_LE(largestIterations(readFile(scratch / "capped" / "timing_cmpcc.csv")), 2);
}

// A setting whose table entry names an option (withOption) is that option on both commands, with
// the description's help, and flies as its --set does: the iteration cap is one such entry.
TEST(SettingsCommand, ANamedSettingIsAnOptionOfFlyAndMontecarloThatFliesAsItsSet) {
  const auto scratch = scratchDirectory("settings_named");
  int named = 0;
  for (const char* command : {"fly", "montecarlo"}) {
    const test::CommandRun help = runCmpcc(std::string(command) + " --help", scratch);
    ASSERT_EQ(help.exit_code, 0) << help.err;
    for (const SettingDescription& setting : controllerSettingsDescription()) {
      if (setting.option == nullptr) continue;
      ++named;
      EXPECT_TRUE(contains(help.out, std::string("--") + setting.option)) << command;
      EXPECT_TRUE(contains(
          help.out, std::string(setting.option_is_switch ? "sets " : "the setting ") + setting.key))
          << command;
    }
  }
  EXPECT_GE(named, 2 * 15);  // the 13 options older than the description's, and 2 more
  // The --jerk-limit help says what a flight uses: 30 unless the scenario states its own.
  const test::CommandRun fly_help = runCmpcc("fly --help", scratch);
  EXPECT_TRUE(contains(fly_help.out,
                       "default 30,30,30 unless the scenario states its own, "
                       "8,8,8 in ControllerSettings"))
      << fly_help.out;
  const std::string fly =
      "fly --scenario figure-eight-calm --controller cmpcc --no-undisturbed --duration 2 ";
  const test::CommandRun by_option =
      runCmpcc(fly + "--max-iterations 1 --out '" + (scratch / "option").string() + "'", scratch);
  ASSERT_EQ(by_option.exit_code, 0) << by_option.err;
  const test::CommandRun by_set = runCmpcc(
      fly + "--set solver.max_iterations=1 --out '" + (scratch / "set").string() + "'", scratch);
  ASSERT_EQ(by_set.exit_code, 0) << by_set.err;
  EXPECT_LE(largestIterations(readFile(scratch / "option" / "timing_cmpcc.csv")), 2);
  EXPECT_EQ(readFile(scratch / "option" / "log_cmpcc.csv"),
            readFile(scratch / "set" / "log_cmpcc.csv"));
  // Each option the commands had before it was a description entry flies as its setting: all of
  // them at once (values that change the flight, each its own), by option and by --set.
  const test::CommandRun by_options = runCmpcc(
      fly +
          "--rho 0.02 --horizon 16 --vt-max 1.05 --jerk-limit 12 --observer-gain 0.3 "
          "--progress-rate-weight 0.2 --clock-weight 0.7 --tube-margin 0.08 "
          "--tube-slack-weight 300 --no-observer --no-lag-compensation --hard-tube --no-tube "
          "--out '" +
          (scratch / "legacy_options").string() + "'",
      scratch);
  ASSERT_EQ(by_options.exit_code, 0) << by_options.err;
  const test::CommandRun by_sets = runCmpcc(
      fly +
          "--set mpc.progress_weight=0.02 --set mpc.horizon=16 --set mpc.progress_rate_max=1.05 "
          "--set mpc.jerk_limit=12,12,12 --set disturbance_observer.gain=0.3 "
          "--set mpc.progress_rate_weight=0.2 --set mpc.clock_weight=0.7 "
          "--set mpc.tube_margin=0.08 --set mpc.tube_slack_weight=300 "
          "--set disturbance_observer.enabled=false --set acceleration_lag=0,0,0 "
          "--set mpc.soft_tube=false --set mpc.tube_constraints=false --out '" +
          (scratch / "legacy_sets").string() + "'",
      scratch);
  ASSERT_EQ(by_sets.exit_code, 0) << by_sets.err;
  EXPECT_EQ(readFile(scratch / "legacy_options" / "log_cmpcc.csv"),
            readFile(scratch / "legacy_sets" / "log_cmpcc.csv"));
  // A later --set of the same key wins over the option.
  const test::CommandRun both =
      runCmpcc(fly + "--max-iterations 1 --set solver.max_iterations=25 --out '" +
                   (scratch / "both").string() + "'",
               scratch);
  ASSERT_EQ(both.exit_code, 0) << both.err;
  EXPECT_GT(largestIterations(readFile(scratch / "both" / "timing_cmpcc.csv")), 2);
  // With none of them (the cap back at its default) the flight is another.
  EXPECT_NE(readFile(scratch / "legacy_options" / "log_cmpcc.csv"),
            readFile(scratch / "both" / "log_cmpcc.csv"));
  // Bad values: exit 2 naming the option, the setting and the value, nothing written.
  for (const char* command :
       {"fly --scenario figure-eight-calm --duration 0.1", "montecarlo --runs 1 --duration 0.1"}) {
    for (const char* value : {"0", "2.5", "many"}) {
      const auto out = scratch / "bad";
      const test::CommandRun run = runCmpcc(
          std::string(command) + " --max-iterations " + value + " --out '" + out.string() + "'",
          scratch);
      EXPECT_EQ(run.exit_code, 2) << command << " " << value;
      EXPECT_TRUE(contains(run.err, "--max-iterations")) << run.err;
      EXPECT_TRUE(contains(run.err, "solver.max_iterations")) << run.err;
      EXPECT_TRUE(contains(run.err, value)) << run.err;
      EXPECT_FALSE(std::filesystem::exists(out));
    }
  }
}

TEST(SettingsCommand, MontecarloRecordsSetAndItsReplayRepeatsIt) {
  const auto scratch = scratchDirectory("settings_montecarlo");
  const auto out = scratch / "study";
  const test::CommandRun study = runCmpcc(
      "montecarlo --scenario room --runs 2 --seed 5 --duration 1 --jobs 1 "
      "--set solver.max_iterations=30 --set mpc.jerk_limit=20,20,10 --out '" +
          out.string() + "'",
      scratch);
  ASSERT_EQ(study.exit_code, 0) << study.err;
  const nlohmann::json summary = nlohmann::json::parse(readFile(out / "summary.json"));
  EXPECT_EQ(summary["study"]["controller"].dump(),
            R"({"set":{"mpc.jerk_limit":[20.0,20.0,10.0],"solver.max_iterations":30}})");
  std::istringstream runs(readFile(out / "runs.jsonl"));
  std::string line;
  ASSERT_TRUE(static_cast<bool>(std::getline(runs, line)));
  const nlohmann::json first = nlohmann::json::parse(line);
  const std::string replay = first.at("replay").get<std::string>();
  // Each assignment by the setting's own option where it has one.
  EXPECT_TRUE(contains(replay, " --jerk-limit 20,20,10 --max-iterations 30")) << replay;
  ASSERT_EQ(replay.rfind("cmpcc ", 0), 0u) << replay;
  const auto replayed = scratch / "replay";
  const test::CommandRun again = runCmpcc(
      replay.substr(6) + " --controller cmpcc --no-undisturbed --out '" + replayed.string() + "'",
      scratch);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const nlohmann::json flown = nlohmann::json::parse(readFile(replayed / "summary.json"));
  EXPECT_EQ(flown["cmpcc"]["rms_tracking_error_m"], first["cmpcc"]["rms_tracking_error_m"]) << line;
}

TEST(SettingsCommand, BadSetExitsTwoNamingTheFlagKeyAndValueAndWritesNothing) {
  const auto scratch = scratchDirectory("settings_bad");
  const auto out = scratch / "run";
  struct Case {
    std::string assignment;
    std::vector<std::string> named;
  };
  const std::vector<Case> cases = {
      {"solver.max_iterations=0", {"solver.max_iterations", "0", "[1, 1000]"}},
      {"solver.max_iterations=2.5", {"solver.max_iterations", "2.5", "integer"}},
      {"mpc.dt=1e-9", {"mpc.dt", "1e-09", "[0.005, 1]"}},
      {"mpc.jerk_limit=1,2", {"mpc.jerk_limit", "1,2"}},
      {"mpc.soft_tube=maybe", {"mpc.soft_tube", "maybe"}},
      {"mpc.bogus=1", {"mpc.bogus", "unknown"}},
      {"mpc.horizon", {"mpc.horizon", "KEY=VALUE"}},
  };
  for (const char* command :
       {"fly --scenario figure-eight-calm --duration 0.1", "montecarlo --runs 1 --duration 0.1"}) {
    for (const Case& c : cases) {
      const test::CommandRun run = runCmpcc(
          std::string(command) + " --set " + c.assignment + " --out '" + out.string() + "'",
          scratch);
      EXPECT_EQ(run.exit_code, 2) << command << " --set " << c.assignment;
      EXPECT_TRUE(contains(run.err, "--set")) << run.err;
      for (const std::string& part : c.named) EXPECT_TRUE(contains(run.err, part)) << run.err;
      EXPECT_FALSE(std::filesystem::exists(out)) << command << " --set " << c.assignment;
    }
    // A rule between two fields: checked before anything is written too.
    const test::CommandRun run = runCmpcc(
        std::string(command) + " --set mpc.progress_rate_min=2 --out '" + out.string() + "'",
        scratch);
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_TRUE(contains(run.err, "mpc.progress_rate_max")) << run.err;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

}  // namespace
}  // namespace cmpcc
