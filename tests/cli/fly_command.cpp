// `cmpcc fly`, `cmpcc bench` and `cmpcc export-qp` run end to end through the executable.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "cli/cli_test_support.hpp"
#include "cmpcc/io/qp_export.hpp"
#include "support/measured.hpp"

namespace cmpcc {
namespace {

using test::readFile;
using test::runCmpcc;
using test::scratchDirectory;

const std::string kExamples = std::string(CMPCC_SOURCE_DIR) + "/examples/";

TEST(FlyCommand, WritesSummaryLogsAndReportWithTheDocumentedKeys) {
  const auto scratch = scratchDirectory("fly_summary");
  const auto out = scratch / "run";
  const test::CommandRun run = runCmpcc(
      "fly --scenario figure-eight-calm --duration 3 --out '" + out.string() + "'", scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("rms tracking error"), std::string::npos);
  const nlohmann::json summary = nlohmann::json::parse(readFile(out / "summary.json"));
  for (const char* controller : {"cmpcc", "tracking"}) {
    ASSERT_TRUE(summary.contains(controller)) << controller;
    const nlohmann::json& metrics = summary[controller];
    for (const char* key : {"completed", "flight_time_s", "reference_duration_s",
                            "rms_tracking_error_m", "max_tracking_error_m", "min_clearance_m",
                            "corridor_exits", "time_outside_s", "solve_us", "fallbacks"}) {
      EXPECT_TRUE(metrics.contains(key)) << controller << "." << key;
    }
    EXPECT_TRUE(metrics["solve_us"].contains("median"));
    EXPECT_TRUE(metrics["solve_us"].contains("p99"));
    EXPECT_TRUE(metrics["solve_us"].contains("max"));
    // 3 s undisturbed on the example lap: no exit, and the flight is the requested 3 s.
    EXPECT_EQ(metrics["corridor_exits"].get<int>(), 0) << controller;
    // 3 s of the calm lap, measured: cmpcc 0.54 mm rms / 1.30 mm max, tracking 0.87 / 1.29 mm;
    // bounds ~3x the larger (re-measure: `build/tests/test_cli_fly_command`, it prints them).
    CMPCC_EXPECT_MEASURED_LT(std::string(controller) + " rms tracking error (m)",
                             metrics["rms_tracking_error_m"].get<double>(), 2.7e-3);
    CMPCC_EXPECT_MEASURED_LT(std::string(controller) + " max tracking error (m)",
                             metrics["max_tracking_error_m"].get<double>(), 4e-3);
  }
  EXPECT_TRUE(std::filesystem::exists(out / "log_cmpcc.csv"));
  EXPECT_TRUE(std::filesystem::exists(out / "log_tracking.csv"));
  // Wall clock and the step's thread CPU time per planner step (t = 0, 0.05, ..., 3 s) and the
  // header.
  const std::string timing = readFile(out / "timing_cmpcc.csv");
  EXPECT_EQ(timing.rfind("time,solve_us,step_us,iterations,step_cpu_us\n", 0), 0u);
  EXPECT_EQ(std::count(timing.begin(), timing.end(), '\n'), 62);
  EXPECT_TRUE(std::filesystem::exists(out / "report.html"));
  // 3 s at 100 Hz: 301 command ticks and the header.
  const std::string log = readFile(out / "log_cmpcc.csv");
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 302);
}

TEST(FlyCommand, SameInputsAndSeedGiveIdenticalLogs) {
  const auto scratch = scratchDirectory("fly_determinism");
  std::string logs[2];
  for (int i = 0; i < 2; ++i) {
    const auto out = scratch / ("run" + std::to_string(i));
    const test::CommandRun run = runCmpcc(
        "fly --scenario figure-eight --gust 0.5 --seed 7 --duration 4 --controller cmpcc "
        "--no-undisturbed --out '" +
            out.string() + "'",
        scratch);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    logs[i] = readFile(out / "log_cmpcc.csv");
  }
  EXPECT_FALSE(logs[0].empty());
  EXPECT_EQ(logs[0], logs[1]);
}

TEST(FlyCommand, ReferenceAndCorridorFilesFlyUndisturbed) {
  // CMPCC and the baseline fly a whole lap of the example files (the authors' corridor format):
  // no disturbance, no exit, on the reference.
  const auto scratch = scratchDirectory("fly_files");
  const auto out = scratch / "run";
  const test::CommandRun run = runCmpcc(
      "fly --reference '" + kExamples + "lap_reference.csv' --corridor '" + kExamples +
          "lap_corridor_authors.yaml' --controller both --laps 1 --out '" + out.string() + "'",
      scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json data = nlohmann::json::parse(readFile(out / "report_data.json"));
  EXPECT_TRUE(data["disturbances"].empty());
  const nlohmann::json summary = nlohmann::json::parse(readFile(out / "summary.json"));
  for (const char* controller : {"cmpcc", "tracking"}) {
    ASSERT_TRUE(summary.contains(controller)) << controller;
    const nlohmann::json& metrics = summary[controller];
    EXPECT_TRUE(metrics["completed"].get<bool>()) << controller;
    EXPECT_EQ(metrics["corridor_exits"].get<int>(), 0) << controller;
    EXPECT_EQ(metrics["fallbacks"].get<int>(), 0) << controller;
    EXPECT_NEAR(metrics["reference_duration_s"].get<double>(), 20.0, 1e-9) << controller;
    // Measured: cmpcc 0.37 mm rms / 1.31 mm max, tracking 0.80 / 1.42 mm; bounds ~3x of the
    // larger (the default jerk bound of file-based flights may change: re-measure by running
    // `build/tests/test_cli_fly_command`, it prints them).
    CMPCC_EXPECT_MEASURED_LT(std::string(controller) + " rms tracking error (m)",
                             metrics["rms_tracking_error_m"].get<double>(), 2.5e-3);
    CMPCC_EXPECT_MEASURED_LT(std::string(controller) + " max tracking error (m)",
                             metrics["max_tracking_error_m"].get<double>(), 4.5e-3);
  }
  // CMPCC planned every 50 ms of the lap.
  CMPCC_EXPECT_MEASURED_GT("cmpcc planner steps", summary["cmpcc"]["planner_steps"].get<double>(),
                           0.95 * 20.0 / 0.05);
}

TEST(FlyCommand, BadInputExitsTwoNamingTheProblemAndWritesNothing) {
  const auto scratch = scratchDirectory("fly_bad");
  const auto out = scratch / "run";
  test::CommandRun run = runCmpcc("fly --reference '" + kExamples + "missing.yaml' --corridor '" +
                                      kExamples + "lap_corridor.yaml' --out '" + out.string() + "'",
                                  scratch);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("missing.yaml"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(out));

  run = runCmpcc("fly --scenario figure-eight --hit 1,2,3 --out '" + out.string() + "'", scratch);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--hit"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(out));

  run = runCmpcc("fly --scenario no-such-scenario --out '" + out.string() + "'", scratch);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("no-such-scenario"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_TRUE(run.out.empty()) << run.out;

  run = runCmpcc("fly --observer-gain 2 --out '" + out.string() + "'", scratch);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--observer-gain"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(FlyCommand, SolveLatencyDelaysEachPlanByItsMeasuredTime) {
  // With --solve-latency a plan is used only once its measured step time has passed: the command
  // of the tick at a planner step still comes from the previous plan, so the flight differs from
  // the one without; it still flies inside the corridor on the reference.
  const auto scratch = scratchDirectory("fly_latency");
  std::string logs[2];
  for (int i = 0; i < 2; ++i) {
    const auto out = scratch / (i == 0 ? "plain" : "latency");
    const test::CommandRun run =
        runCmpcc(std::string("fly --scenario figure-eight-calm --controller cmpcc --duration 3 ") +
                     (i == 1 ? "--solve-latency " : "") + "--out '" + out.string() + "'",
                 scratch);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    logs[i] = readFile(out / "log_cmpcc.csv");
    const nlohmann::json metrics = nlohmann::json::parse(readFile(out / "summary.json"))["cmpcc"];
    EXPECT_EQ(metrics["corridor_exits"].get<int>(), 0);
    EXPECT_EQ(metrics["fallbacks"].get<int>(), 0);
    // Measured 0.54 mm either way (a ~0.1 ms latency); bound ~3x.
    CMPCC_EXPECT_MEASURED_LT(std::string(i == 1 ? "latency" : "plain") + " rms tracking error (m)",
                             metrics["rms_tracking_error_m"].get<double>(), 1.7e-3);
  }
  ASSERT_FALSE(logs[0].empty());
  EXPECT_NE(logs[0], logs[1]) << "--solve-latency had no effect on the flight";
  // The same rows, header and 301 ticks.
  EXPECT_EQ(std::count(logs[1].begin(), logs[1].end(), '\n'), 302);
}

TEST(FlyCommand, InjectedFaultsAreFlownAndReportedInTheSummaryAndTheLog) {
  // A NaN sample at the planner step of 1.05 s, a 0.2 s dropout from 2.01 s (steps 2.05 to 2.20)
  // and a 70 ms solve latency (every other step skipped): 1 + 4 estimates rejected.
  const auto scratch = scratchDirectory("fly_faults");
  const auto out = scratch / "run";
  const test::CommandRun run = runCmpcc(
      "fly --scenario figure-eight-calm --controller cmpcc --duration 3 --no-undisturbed "
      "--odometry-fault nan,1.01,0 --odometry-fault dropout,2.01,0.2 --injected-latency 0.07 "
      "--out '" +
          out.string() + "'",
      scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("rejected estimates"), std::string::npos) << run.out;
  const nlohmann::json metrics = nlohmann::json::parse(readFile(out / "summary.json"))["cmpcc"];
  EXPECT_EQ(metrics["corridor_exits"].get<int>(), 0);
  // With every other step skipped the dropout's window holds steps 2.05 and 2.15 only.
  EXPECT_EQ(metrics["faulted_odometry_steps"].get<int>(), 3);
  EXPECT_EQ(metrics["rejected_estimates"].get<int>(), 3);
  EXPECT_EQ(metrics["failed_solves"].get<int>(), 0);
  EXPECT_NEAR(metrics["skipped_planner_steps"].get<double>(), 30.0, 1.0);
  const std::string log = readFile(out / "log_cmpcc.csv");
  EXPECT_NE(log.substr(0, log.find('\n')).find(",failure"), std::string::npos);

  const test::CommandRun bad = runCmpcc(
      "fly --scenario figure-eight-calm --odometry-fault spike,1,0 --out '" + out.string() + "2'",
      scratch);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--odometry-fault"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("spike"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(out.string() + "2"));
}

TEST(FlyCommand, ObserverOffIsThePapersControllerAndLosesTheFan) {
  // The default scenario's fan with and without the disturbance observer (docs/decisions.md).
  const auto scratch = scratchDirectory("fly_observer");
  const auto with = scratch / "with";
  const auto without = scratch / "without";
  ASSERT_EQ(runCmpcc("fly --scenario figure-eight-fan --controller cmpcc --no-undisturbed --out '" +
                         with.string() + "'",
                     scratch)
                .exit_code,
            0);
  ASSERT_EQ(runCmpcc("fly --scenario figure-eight-fan --controller cmpcc --no-undisturbed "
                     "--no-observer --out '" +
                         without.string() + "'",
                     scratch)
                .exit_code,
            0);
  const auto exits = [](const std::filesystem::path& run) {
    return nlohmann::json::parse(readFile(run / "summary.json"))["cmpcc"]["corridor_exits"]
        .get<int>();
  };
  EXPECT_EQ(exits(with), 0);
  EXPECT_GE(exits(without), 1);
}

TEST(VersionCommand, PrintsTheProjectVersion) {
  const auto scratch = scratchDirectory("version");
  const test::CommandRun run = runCmpcc("version", scratch);
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_EQ(run.out, std::string("cmpcc ") + CMPCC_PROJECT_VERSION + "\n");
}

TEST(BenchCommand, JsonHasOneRowPerHorizonWithTheDocumentedKeys) {
  const auto scratch = scratchDirectory("bench_json");
  const test::CommandRun run =
      runCmpcc("bench --horizons 10,20 --steps 60 --profile --json", scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json rows = nlohmann::json::parse(run.out);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["N"].get<int>(), 10);
  EXPECT_EQ(rows[1]["N"].get<int>(), 20);
  for (const nlohmann::json& row : rows) {
    for (const char* key : {"N", "median_us", "p99_us", "max_us", "cpu_median_us", "cpu_p90_us",
                            "cpu_p99_us", "cpu_max_us", "mean_iterations", "fallbacks"}) {
      EXPECT_TRUE(row.contains(key)) << key;
    }
    EXPECT_GT(row["cpu_median_us"].get<double>(), 0.0);
    EXPECT_LE(row["cpu_median_us"].get<double>(), row["cpu_max_us"].get<double>());
    for (const char* stage : {"projection", "tubes", "qp_build", "solve"}) {
      EXPECT_GT(row["profile_median_us"][stage].get<double>(), 0.0) << stage;
    }
    EXPECT_GT(row["median_us"].get<double>(), 0.0);
    EXPECT_LE(row["median_us"].get<double>(), row["p99_us"].get<double>());
    EXPECT_LE(row["p99_us"].get<double>(), row["max_us"].get<double>());
    EXPECT_GT(row["mean_iterations"].get<double>(), 1.0);
  }
}

TEST(ExportQpCommand, WritesEveryKthStepWithASolutionThatMatchesItsObjective) {
  const auto scratch = scratchDirectory("export_qp");
  const auto out = scratch / "qps";
  const test::CommandRun run = runCmpcc(
      "export-qp --reference '" + kExamples + "lap_reference.yaml' --corridor '" + kExamples +
          "lap_corridor.yaml' --every 20 --steps 60 --out '" + out.string() + "'",
      scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const char* name : {"step_00000.qp", "step_00020.qp", "step_00040.qp"}) {
    ASSERT_TRUE(std::filesystem::exists(out / name)) << name;
    const io::ExportedQp exported = io::readQp((out / name).string());
    EXPECT_EQ(exported.solution.size(), exported.qp.n);
    EXPECT_NEAR(exported.qp.objective(exported.solution), exported.objective,
                1e-9 * (1.0 + std::abs(exported.objective)));
    // The exported solution satisfies l <= Ax <= u to the solver's tolerance.
    Eigen::VectorXd ax = Eigen::VectorXd::Zero(exported.qp.m);
    for (const Triplet& entry : exported.qp.A) {
      ax(entry.row) += entry.value * exported.solution(entry.col);
    }
    for (int i = 0; i < exported.qp.m; ++i) {
      EXPECT_GE(ax(i), exported.qp.l(i) - 1e-5) << name << " row " << i;
      EXPECT_LE(ax(i), exported.qp.u(i) + 1e-5) << name << " row " << i;
    }
  }
  EXPECT_FALSE(std::filesystem::exists(out / "step_00010.qp"));
}

TEST(ExportQpCommand, WithoutFilesExportsTheBuiltInLapAndRejectsAReferenceAlone) {
  const auto scratch = scratchDirectory("export_qp_builtin");
  const auto out = scratch / "qps";
  const test::CommandRun run =
      runCmpcc("export-qp --every 5 --steps 6 --out '" + out.string() + "'", scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const io::ExportedQp exported = io::readQp((out / "step_00005.qp").string());
  EXPECT_NEAR(exported.qp.objective(exported.solution), exported.objective,
              1e-9 * (1.0 + std::abs(exported.objective)));
  const auto alone = scratch / "alone";
  const test::CommandRun half = runCmpcc(
      "export-qp --reference '" + kExamples + "lap_reference.yaml' --out '" + alone.string() + "'",
      scratch);
  EXPECT_EQ(half.exit_code, 2);
  EXPECT_NE(half.err.find("--reference and --corridor go together"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(alone));
}

}  // namespace
}  // namespace cmpcc
