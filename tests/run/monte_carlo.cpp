// Monte Carlo studies: draws, statistics, the threaded runner, shards and merge, replay by
// `cmpcc fly`, and the command line's checks. Flights are 0.2 laps (4 s; 0.1 laps under the
// sanitizers) of the calm figure-eight so the whole file stays fast.

#include "cmpcc/run/monte_carlo.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_test_support.hpp"
#include "cmpcc/run/study_files.hpp"
#include "cmpcc/run/study_runner.hpp"
#include "cmpcc/run/study_statistics.hpp"
#include "cmpcc/run/study_summary.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/scenario/scenario_flight.hpp"
#include "support/build_kind.hpp"

namespace cmpcc::run {
namespace {

using scenario::MonteCarloSettings;
using test::readFile;
using test::runCmpcc;
using test::scratchDirectory;

constexpr double kShortLaps = test::kSanitizedBuild ? 0.1 : 0.2;
const std::string kShortLapsText = test::kSanitizedBuild ? "0.1" : "0.2";

const scenario::Scenario& calmLap() {
  static const scenario::Scenario lap = scenario::builtinScenario("figure-eight-calm");
  return lap;
}

StudySpec shortStudy(std::uint64_t runs) {
  StudySpec spec;
  spec.scenario_argument = "figure-eight-calm";
  spec.scenario_name = calmLap().name;
  spec.seed = 11;
  spec.runs = runs;
  spec.laps = kShortLaps;
  spec.ranges = calmLap().montecarlo;
  return spec;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream stream(text);
  std::string line;
  while (std::getline(stream, line)) out.push_back(line);
  return out;
}

// ---- draws --------------------------------------------------------------------------------------

TEST(MonteCarloDraw, SameSeedAndIndexSameDrawOtherIndexOrSeedAnother) {
  MonteCarloSettings ranges;
  ranges.obstacle_speed.enabled = true;
  const MonteCarloDraw a = drawRun(5, 17, ranges, std::nullopt, 20.0);
  const MonteCarloDraw again = drawRun(5, 17, ranges, std::nullopt, 20.0);
  EXPECT_EQ(drawJson(a).dump(), drawJson(again).dump());
  EXPECT_EQ(a.magnitude, again.magnitude);
  const MonteCarloDraw next = drawRun(5, 18, ranges, std::nullopt, 20.0);
  const MonteCarloDraw other_seed = drawRun(6, 17, ranges, std::nullopt, 20.0);
  for (const DrawQuantity q : drawQuantities()) {
    EXPECT_TRUE(a.isApplied(q)) << sweepName(q);
    EXPECT_NE(a.value(q), next.value(q)) << sweepName(q);
    EXPECT_NE(a.value(q), other_seed.value(q)) << sweepName(q);
    const scenario::DrawRange& range = rangeOf(ranges, q);
    EXPECT_GE(a.value(q), range.min) << sweepName(q);
    EXPECT_LE(a.value(q), range.max) << sweepName(q);
  }
  EXPECT_NE(a.hit_time_s, next.hit_time_s);
  EXPECT_NE(a.obstacle_crossing, next.obstacle_crossing);
  EXPECT_NE(a.obstacle_radius_m, next.obstacle_radius_m);
  EXPECT_NE(a.noise_seed, next.noise_seed);
  // Hits within the flight's first 80 %, horizontal by default.
  EXPECT_LE(a.hit_time_s, 0.8 * 20.0);
  EXPECT_NEAR(a.hit_direction.norm(), 1.0, 1e-12);
  EXPECT_EQ(a.hit_direction.z(), 0.0);
  EXPECT_NEAR(a.offset_direction.norm(), 1.0, 1e-12);
}

TEST(MonteCarloDraw, EachQuantityHasItsOwnStream) {
  MonteCarloSettings ranges;
  const MonteCarloDraw all = drawRun(3, 4, ranges, std::nullopt, 10.0);
  ranges.wind_speed.enabled = false;
  ranges.mass_factor = {true, 1.05, 1.05};
  const MonteCarloDraw changed = drawRun(3, 4, ranges, std::nullopt, 10.0);
  EXPECT_FALSE(changed.isApplied(DrawQuantity::wind));
  EXPECT_EQ(changed.value(DrawQuantity::wind), 0.0);
  EXPECT_EQ(changed.value(DrawQuantity::mass), 1.05);
  EXPECT_EQ(changed.value(DrawQuantity::hit), all.value(DrawQuantity::hit));
  EXPECT_EQ(changed.value(DrawQuantity::gust), all.value(DrawQuantity::gust));
  EXPECT_EQ(changed.hit_direction, all.hit_direction);
  // A fixed (swept) quantity is applied even when its range is off; the rest stay as drawn.
  const MonteCarloDraw fixed = drawRun(3, 4, ranges, FixedQuantity{DrawQuantity::wind, 6.0}, 10.0);
  EXPECT_TRUE(fixed.isApplied(DrawQuantity::wind));
  EXPECT_EQ(fixed.value(DrawQuantity::wind), 6.0);
  EXPECT_EQ(fixed.wind_direction, all.wind_direction);
  EXPECT_EQ(fixed.value(DrawQuantity::hit), all.value(DrawQuantity::hit));
}

TEST(MonteCarloDraw, MagnitudesAreUniformAndSphereDirectionsUnbiased) {
  MonteCarloSettings ranges;
  ranges.hit_direction = scenario::DirectionDistribution::sphere;
  const int n = static_cast<int>(test::repetitions(4000, 1000));
  double hit_sum = 0.0;
  Eigen::Vector3d direction_sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const MonteCarloDraw draw = drawRun(1, static_cast<std::uint64_t>(i), ranges, std::nullopt, 1);
    hit_sum += draw.value(DrawQuantity::hit);
    direction_sum += draw.hit_direction;
  }
  // Uniform on [0, 3]: mean 1.5, std 3 / sqrt(12); 4 standard errors. A unit vector uniform on
  // the sphere has per-axis variance 1/3.
  EXPECT_NEAR(hit_sum / n, 1.5, 4.0 * (3.0 / std::sqrt(12.0)) / std::sqrt(n));
  EXPECT_LT((direction_sum / n).norm(), 4.0 * std::sqrt(1.0 / 3.0 / n) * std::sqrt(3.0));
}

TEST(MonteCarloDraw, ApplyAddsTheDrawToTheFlightSettings) {
  scenario::Scenario scenario = scenario::builtinScenario("figure-eight-fan");
  sim::FlightSettings settings = scenario::flightSettings(scenario);
  settings.simulator.disturbances.mismatch.mass_factor = 1.2;
  const std::size_t fans = settings.simulator.disturbances.fans.size();
  ASSERT_GT(fans, 0u);
  MonteCarloSettings ranges;
  const MonteCarloDraw draw = drawRun(2, 0, ranges, std::nullopt, 20.0);
  sim::FlightSettings flown = settings;
  applyDraw(draw, ranges, flown);
  const sim::DisturbanceSpec& spec = flown.simulator.disturbances;
  EXPECT_EQ(spec.fans.size(), fans);
  ASSERT_EQ(spec.impulses.size(), settings.simulator.disturbances.impulses.size() + 1);
  const sim::ImpulseDisturbance& hit = spec.impulses.back();
  EXPECT_NEAR(hit.force.norm() * hit.duration, draw.value(DrawQuantity::hit), 1e-12);
  EXPECT_EQ(hit.start_time, draw.hit_time_s);
  EXPECT_NEAR((spec.constant_wind - settings.simulator.disturbances.constant_wind).norm(),
              draw.value(DrawQuantity::wind), 1e-12);
  ASSERT_EQ(spec.gusts.size(), settings.simulator.disturbances.gusts.size() + 1);
  EXPECT_EQ(spec.gusts.back().intensity, draw.value(DrawQuantity::gust));
  EXPECT_DOUBLE_EQ(spec.mismatch.mass_factor, 1.2 * draw.value(DrawQuantity::mass));
  EXPECT_EQ(spec.mismatch.motor_factor, draw.value(DrawQuantity::motor));
  EXPECT_EQ(flown.simulator.odometry.delay, draw.value(DrawQuantity::delay));
  EXPECT_EQ(flown.simulator.odometry.position_noise_std, draw.value(DrawQuantity::position_noise));
  EXPECT_NEAR(flown.initial_position_offset.norm(), draw.value(DrawQuantity::offset), 1e-12);
  EXPECT_EQ(spec.seed, draw.noise_seed);

  ranges.keep_scenario_disturbances = false;
  sim::FlightSettings alone = settings;
  applyDraw(draw, ranges, alone);
  EXPECT_TRUE(alone.simulator.disturbances.fans.empty());
  EXPECT_EQ(alone.simulator.disturbances.impulses.size(), 1u);
  EXPECT_EQ(alone.simulator.disturbances.mismatch.mass_factor, draw.value(DrawQuantity::mass));
}

// ---- statistics ---------------------------------------------------------------------------------

TEST(StudyStatistics, WilsonIntervalMatchesHandComputedValues) {
  // (p + z^2/2n -+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n) at z = 1.96, n = 10, evaluated to
  // 40 digits.
  Interval i = wilsonInterval(0, 10);
  EXPECT_NEAR(i.low, 0.0, 1e-12);
  EXPECT_NEAR(i.high, 0.2775401687666165761, 1e-12);
  i = wilsonInterval(10, 10);
  EXPECT_NEAR(i.low, 0.7224598312333834239, 1e-12);
  EXPECT_NEAR(i.high, 1.0, 1e-12);
  i = wilsonInterval(7, 10);
  EXPECT_NEAR(i.low, 0.3967732199795651975, 1e-12);
  EXPECT_NEAR(i.high, 0.8922107125137881721, 1e-12);
  i = wilsonInterval(0, 0);
  EXPECT_EQ(i.low, 0.0);
  EXPECT_EQ(i.high, 1.0);
  EXPECT_THROW(wilsonInterval(3, 2), std::invalid_argument);
}

TEST(StudyStatistics, LargestPassingValueStopsAtTheFirstFailingStep) {
  // 19/20 = 95 % passes the point estimate; 18/20 fails, and the later 20/20 does not count.
  const std::vector<SweepPoint> twenty = {
      {1.0, 20, 20}, {2.0, 20, 20}, {3.0, 20, 19}, {4.0, 20, 18}, {5.0, 20, 20}};
  EXPECT_EQ(largestPassingValue(twenty, 0.95, PassCriterion::point_estimate), 3.0);
  // 20/20 has a Wilson lower bound of 0.839: nothing passes the conservative criterion.
  EXPECT_EQ(largestPassingValue(twenty, 0.95, PassCriterion::lower_bound), std::nullopt);
  // 100/100: lower bound 1 / (1 + 1.96^2 / 100) = 0.963 passes, 98/100 (0.930) fails.
  const std::vector<SweepPoint> hundred = {{0.5, 100, 100}, {1.0, 100, 100}, {1.5, 100, 98}};
  EXPECT_EQ(largestPassingValue(hundred, 0.95, PassCriterion::lower_bound), 1.0);
  EXPECT_EQ(largestPassingValue(hundred, 0.95, PassCriterion::point_estimate), 1.5);
  EXPECT_EQ(largestPassingValue({{1.0, 20, 10}}, 0.95, PassCriterion::point_estimate),
            std::nullopt);
  EXPECT_EQ(largestPassingValue({{1.0, 0, 0}}, 0.95, PassCriterion::point_estimate), std::nullopt);
}

ControllerRecord syntheticFlight(bool completed, double clearance) {
  ControllerRecord record;
  record.metrics.completed = completed;
  record.metrics.reached_end = true;
  record.metrics.max_tracking_error_m = 0.1;
  record.metrics.max_time_lag_s = 0.2;
  record.metrics.min_clearance_m = clearance;
  record.metrics.corridor_exits = completed ? 0 : 1;
  return record;
}

TEST(StudyStatistics, SummaryOfASyntheticSweepTable) {
  // hit:0:4:5 with 20 runs per step; CMPCC succeeds 20, 20, 19, 12, 20 times, the baseline 20,
  // 17, 10, 2, 20 times: the last step passes again, which must not count.
  StudyResult result;
  result.spec = shortStudy(20);
  result.spec.sweep = parseSweep("hit:0:4:5");
  const int cmpcc_successes[] = {20, 20, 19, 12, 20};
  const int tracking_successes[] = {20, 17, 10, 2, 20};
  for (std::uint64_t i = 0; i < result.spec.totalRuns(); ++i) {
    const int step = static_cast<int>(i / 20);
    const int j = static_cast<int>(i % 20);
    RunRecord run;
    run.index = i;
    run.controllers = {syntheticFlight(j < cmpcc_successes[step], 0.01 * j - 0.05),
                       syntheticFlight(j < tracking_successes[step], -0.1)};
    result.runs.push_back(run);
  }
  result.complete = true;
  const nlohmann::json summary = studySummary(result);
  const nlohmann::json& sweep = summary["sweep"];
  EXPECT_EQ(sweep["largest_95"]["cmpcc"]["point_estimate"], 2.0);
  EXPECT_EQ(sweep["largest_95"]["tracking"]["point_estimate"], 0.0);
  EXPECT_TRUE(sweep["largest_95"]["cmpcc"]["lower_bound"].is_null());
  EXPECT_EQ(sweep["steps"][3]["cmpcc"]["successes"], 12);
  EXPECT_EQ(sweep["steps"][1]["value"], 1.0);
  const nlohmann::json& cmpcc = summary["controllers"]["cmpcc"];
  EXPECT_EQ(cmpcc["successes"], 91);
  EXPECT_EQ(cmpcc["runs"], 100);
  const Interval interval = wilsonInterval(91, 100);
  EXPECT_EQ(cmpcc["wilson_95"][0], interval.low);
  // Clearances -0.05 .. 0.14 in 0.01 steps, five of each: the nearest-rank p1 of 100 samples is
  // the lowest, p10 the 10th lowest (-0.04).
  EXPECT_NEAR(cmpcc["min_clearance_m"]["min"].get<double>(), -0.05, 1e-12);
  EXPECT_NEAR(cmpcc["min_clearance_m"]["p10"].get<double>(), -0.04, 1e-12);
  EXPECT_NEAR(cmpcc["min_clearance_m"]["p1"].get<double>(), -0.05, 1e-12);
  EXPECT_EQ(cmpcc["corridor_exits"]["runs"], 9);
  EXPECT_EQ(summary["complete"], true);
}

// ---- the runner ---------------------------------------------------------------------------------

TEST(MonteCarloStudy, OneOrTwoThreadsGiveTheSameBytes) {
  const std::size_t runs = test::repetitions(6, 3);
  const StudySpec spec = shortStudy(runs);
  StudyOptions one;
  one.jobs = 1;
  StudyOptions two;
  two.jobs = 2;
  const StudyResult a = runStudy(calmLap(), spec, one);
  const StudyResult b = runStudy(calmLap(), spec, two);
  ASSERT_TRUE(a.complete);
  ASSERT_TRUE(b.complete);
  EXPECT_EQ(b.jobs, 2u);
  const auto dir = scratchDirectory("montecarlo_threads");
  writeStudyDirectory((dir / "one").string(), a);
  writeStudyDirectory((dir / "two").string(), b);
  const std::string written = readFile(dir / "one" / "runs.jsonl");
  ASSERT_EQ(lines(written).size(), runs);
  EXPECT_EQ(written, readFile(dir / "two" / "runs.jsonl"));
  EXPECT_EQ(readFile(dir / "one" / "summary.json"), readFile(dir / "two" / "summary.json"));
  // The draws really differ between runs, and so do the flights.
  EXPECT_FALSE(a.runs[0].draw == a.runs[1].draw);
  EXPECT_NE(a.runs[0].controllers[0].metrics.max_tracking_error_m,
            a.runs[1].controllers[0].metrics.max_tracking_error_m);
  EXPECT_EQ(a.runs[2].index, 2u);
}

TEST(MonteCarloStudy, CancellingKeepsTheFinishedRunsAsAPartialResult) {
  std::atomic<bool> cancel{false};
  StudyOptions options;
  options.jobs = 1;
  options.cancel = &cancel;
  std::uint64_t calls = 0;
  options.progress = [&](const StudyProgress& progress) {
    ++calls;
    EXPECT_EQ(progress.total, 8u);
    if (progress.done == 3) cancel = true;
  };
  const StudyResult result = runStudy(calmLap(), shortStudy(8), options);
  EXPECT_EQ(calls, 3u);
  EXPECT_FALSE(result.complete);
  ASSERT_EQ(result.runs.size(), 3u);
  EXPECT_EQ(result.runs[2].index, 2u);
  const auto dir = scratchDirectory("montecarlo_cancel");
  writeStudyDirectory(dir.string(), result);
  const nlohmann::json summary = nlohmann::json::parse(readFile(dir / "summary.json"));
  EXPECT_EQ(summary["complete"], false);
  EXPECT_EQ(summary["runs_done"], 3);
  EXPECT_EQ(summary["runs_planned"], 8);
  EXPECT_EQ(summary["controllers"]["cmpcc"]["runs"], 3);
  EXPECT_EQ(lines(readFile(dir / "runs.jsonl")).size(), 3u);
  EXPECT_NE(readFile(dir / "report.html").find("Partial result"), std::string::npos);
}

TEST(MonteCarloStudy, SpecAndArgumentsAreChecked) {
  EXPECT_THROW(parseShard("2/2"), std::invalid_argument);
  EXPECT_THROW(parseShard("1"), std::invalid_argument);
  EXPECT_THROW(parseShard("-1/2"), std::invalid_argument);
  EXPECT_EQ(parseShard("1/3").index, 1u);
  EXPECT_THROW(parseSweep("hit:1:0:3"), std::invalid_argument);
  EXPECT_THROW(parseSweep("hot:0:1:3"), std::invalid_argument);
  EXPECT_THROW(parseSweep("mass:0:1:3"), std::invalid_argument);
  EXPECT_THROW(parseSweep("wind:0:1:0"), std::invalid_argument);
  const Sweep sweep = parseSweep("wind:0:8:9");
  EXPECT_EQ(sweep.value(3), 3.0);
  EXPECT_EQ(sweep.value(8), 8.0);
  EXPECT_EQ(sweep.text(), "wind:0:8:9");
  StudySpec spec = shortStudy(5);
  spec.shard = {1, 3};
  EXPECT_EQ(spec.shardIndices(), (std::vector<std::uint64_t>{1, 4}));
  spec.runs = 0;
  EXPECT_THROW(runStudy(calmLap(), spec), std::invalid_argument);
}

// ---- the command line ---------------------------------------------------------------------------

const std::string kStudyArguments = "montecarlo --scenario figure-eight-calm --laps " +
                                    kShortLapsText + " --seed 3 --runs 4 --jobs 2";

// `cmpcc merge --out DIR/out DIR/folder...`.
test::CommandRun runMerge(const std::filesystem::path& dir, const std::string& out,
                          const std::vector<std::string>& folders) {
  std::string arguments = "merge --out '" + (dir / out).string() + "'";
  for (const std::string& folder : folders) arguments += " '" + (dir / folder).string() + "'";
  return runCmpcc(arguments, dir);
}

nlohmann::json withoutWallClock(nlohmann::json metrics) {
  for (const char* key :
       {"solve_us", "step_us", "step_cpu_us", "wall_time_s", "real_time_factor"}) {
    metrics.erase(key);
  }
  return metrics;
}

// Flies run's replay command (`cmpcc fly ...`) into dir / "replay": both controllers' metrics
// must be the run's, bit for bit (a study's run adds its failure_cause, which `cmpcc fly` does
// not classify).
void expectReplayFliesTheRun(const nlohmann::json& run, const std::filesystem::path& dir) {
  const std::string replay = run["replay"].get<std::string>();
  ASSERT_EQ(replay.rfind("cmpcc fly ", 0), 0u) << replay;
  const auto flown = runCmpcc(
      replay.substr(6) + " --no-undisturbed --out '" + (dir / "replay").string() + "'", dir);
  ASSERT_EQ(flown.exit_code, 0) << flown.err;
  const nlohmann::json summary = nlohmann::json::parse(readFile(dir / "replay" / "summary.json"));
  for (const char* controller : {"cmpcc", "tracking"}) {
    nlohmann::json flown_in_study = run[controller];
    EXPECT_TRUE(flown_in_study.contains("failure_cause")) << controller;
    flown_in_study.erase("failure_cause");
    EXPECT_EQ(withoutWallClock(summary[controller]).dump(), flown_in_study.dump()) << controller;
  }
}

TEST(MonteCarloCommand, MergedShardsEqualTheUnshardedStudyByteForByte) {
  const auto dir = scratchDirectory("montecarlo_shards");
  const auto whole = runCmpcc(kStudyArguments + " --out '" + (dir / "whole").string() + "'", dir);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  EXPECT_NE(whole.out.find("success"), std::string::npos);
  for (int shard = 0; shard < 2; ++shard) {
    const auto run = runCmpcc(kStudyArguments + " --shard " + std::to_string(shard) + "/2 --out '" +
                                  (dir / ("shard" + std::to_string(shard))).string() + "'",
                              dir);
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  EXPECT_EQ(lines(readFile(dir / "shard1" / "runs.jsonl")).size(), 2u);
  const auto merge = runMerge(dir, "merged", {"shard1", "shard0"});
  ASSERT_EQ(merge.exit_code, 0) << merge.err;
  EXPECT_EQ(readFile(dir / "merged" / "runs.jsonl"), readFile(dir / "whole" / "runs.jsonl"));
  EXPECT_EQ(readFile(dir / "merged" / "summary.json"), readFile(dir / "whole" / "summary.json"));
  const std::string report = readFile(dir / "merged" / "report.html");
  EXPECT_NE(report.find("<svg"), std::string::npos);
  EXPECT_NE(
      report.find("cmpcc fly --scenario figure-eight-calm --montecarlo-seed 3 --montecarlo-run "),
      std::string::npos);
  EXPECT_EQ(report.find("<script"), std::string::npos);

  // Bad merges: a shard twice, a shard missing, shards of different studies.
  const auto twice = runMerge(dir, "bad", {"shard0", "whole"});
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.err.find("run 0 is in both"), std::string::npos) << twice.err;
  const auto missing = runMerge(dir, "bad", {"shard0"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("2 of 4 runs are missing (1, 3)"), std::string::npos) << missing.err;
  const auto other =
      runCmpcc("montecarlo --scenario figure-eight-calm --laps " + kShortLapsText +
                   " --seed 4 --runs 4 --shard 1/2 --out '" + (dir / "other").string() + "'",
               dir);
  ASSERT_EQ(other.exit_code, 0) << other.err;
  const auto mismatched = runMerge(dir, "bad", {"shard0", "other"});
  EXPECT_EQ(mismatched.exit_code, 2);
  EXPECT_NE(mismatched.err.find("study.seed is 4 but 3"), std::string::npos) << mismatched.err;
  const auto not_a_study = runMerge(dir, "bad", {"nowhere"});
  EXPECT_EQ(not_a_study.exit_code, 2);
  EXPECT_NE(not_a_study.err.find("nowhere/summary.json: cannot open"), std::string::npos)
      << not_a_study.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad"));
}

TEST(MonteCarloCommand, FlyReplaysOneRunOfTheStudyBitForBit) {
  const auto dir = scratchDirectory("montecarlo_replay");
  const std::string sweep = " --sweep wind:1:3:2 --runs 2";
  const auto study =
      runCmpcc("montecarlo --scenario figure-eight-calm --laps " + kShortLapsText +
                   " --seed 3 --jobs 2" + sweep + " --out '" + (dir / "study").string() + "'",
               dir);
  ASSERT_EQ(study.exit_code, 0) << study.err;
  const std::vector<std::string> runs = lines(readFile(dir / "study" / "runs.jsonl"));
  ASSERT_EQ(runs.size(), 4u);
  // Run 3: the second sweep step (3 m/s of wind) with draw 1.
  const nlohmann::json run = nlohmann::json::parse(runs[3]);
  EXPECT_EQ(run["sweep_value"], 3.0);
  EXPECT_EQ(run["draw"]["wind_speed_mps"], 3.0);
  expectReplayFliesTheRun(run, dir);
  // The other draw of the same step is a different flight.
  const nlohmann::json neighbour = nlohmann::json::parse(runs[2]);
  EXPECT_NE(neighbour["cmpcc"].dump(), run["cmpcc"].dump());
}

TEST(MonteCarloCommand, ControllerOptionsFlyEveryRunAndTheReplay) {
  const auto dir = scratchDirectory("montecarlo_controller_options");
  const std::string study = "montecarlo --scenario figure-eight-calm --laps " + kShortLapsText +
                            " --seed 3 --runs 2 --jobs 2";
  const std::string options = " --horizon 12 --tube-margin 0.08 --no-observer";
  const auto with = runCmpcc(study + options + " --out '" + (dir / "with").string() + "'", dir);
  ASSERT_EQ(with.exit_code, 0) << with.err;
  EXPECT_NE(with.out.find("controller options: --horizon 12 --tube-margin 0.08 --no-observer"),
            std::string::npos)
      << with.out;
  const auto without = runCmpcc(study + " --out '" + (dir / "without").string() + "'", dir);
  ASSERT_EQ(without.exit_code, 0) << without.err;
  const nlohmann::json summary = nlohmann::json::parse(readFile(dir / "with" / "summary.json"));
  EXPECT_NE(readFile(dir / "with" / "report.html")
                .find("controller options <code>--horizon 12 --tube-margin 0.08 --no-observer"),
            std::string::npos);
  EXPECT_EQ(readFile(dir / "without" / "report.html").find("controller options"),
            std::string::npos);
  // The settings the options assign (a study written before recorded the options' names,
  // {"horizon": 12, "tube_margin": 0.08, "no_observer": true}, which reads as the same).
  EXPECT_EQ(summary["study"]["controller"],
            nlohmann::json::parse(R"({"set": {"disturbance_observer.enabled": false,
                                              "mpc.horizon": 12, "mpc.tube_margin": 0.08}})"));
  EXPECT_EQ(
      nlohmann::json::parse(readFile(dir / "without" / "summary.json"))["study"]["controller"],
      nlohmann::json::object());
  const std::vector<std::string> runs = lines(readFile(dir / "with" / "runs.jsonl"));
  const std::vector<std::string> plain = lines(readFile(dir / "without" / "runs.jsonl"));
  ASSERT_EQ(runs.size(), 2u);
  ASSERT_EQ(plain.size(), 2u);
  const nlohmann::json run = nlohmann::json::parse(runs[1]);
  const nlohmann::json plain_run = nlohmann::json::parse(plain[1]);
  // The options are CMPCC's: its flight changes, the tracking baseline's does not.
  EXPECT_NE(run["cmpcc"].dump(), plain_run["cmpcc"].dump());
  EXPECT_EQ(run["tracking"].dump(), plain_run["tracking"].dump());
  // The replay repeats them and flies the same run bit for bit.
  EXPECT_NE(run["replay"].get<std::string>().find(options), std::string::npos) << run["replay"];
  expectReplayFliesTheRun(run, dir);
  // Shards flown with other controller options are not one study.
  const std::string shard = study + " --shard 1/2 --out '" + (dir / "shard").string() + "'";
  ASSERT_EQ(runCmpcc(shard, dir).exit_code, 0);
  const auto merged = runMerge(dir, "merged", {"with", "shard"});
  EXPECT_EQ(merged.exit_code, 2);
  EXPECT_NE(merged.err.find("study.controller is {} but"), std::string::npos) << merged.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "merged"));
  // A shard written before studies had controller options (no study.controller) is a shard of
  // the study without options.
  nlohmann::json older = nlohmann::json::parse(readFile(dir / "shard" / "summary.json"));
  older["study"].erase("controller");
  std::ofstream(dir / "shard" / "summary.json") << older.dump(2) << "\n";
  const std::string other = study + " --shard 0/2 --out '" + (dir / "other").string() + "'";
  ASSERT_EQ(runCmpcc(other, dir).exit_code, 0);
  const auto joined = runMerge(dir, "joined", {"other", "shard"});
  EXPECT_EQ(joined.exit_code, 0) << joined.err;
  EXPECT_EQ(readFile(dir / "joined" / "runs.jsonl"), readFile(dir / "without" / "runs.jsonl"));
}

TEST(MonteCarloCommand, BadArgumentsExitWithTwoAndWriteNothing) {
  const auto dir = scratchDirectory("montecarlo_arguments");
  const std::string out = " --out '" + (dir / "out").string() + "'";
  const std::string base = "montecarlo --scenario figure-eight-calm --laps " + kShortLapsText;
  const struct {
    std::string arguments;
    std::string message;
  } cases[] = {
      {base + " --runs 4 --shard 2/2", "--shard '2/2'"},
      {base + " --runs 4 --shard x", "--shard 'x'"},
      {base + " --runs 0", "--runs"},
      {base + " --runs many", "--runs"},
      {base + " --runs 4 --sweep bogus:1:2:3", "unknown quantity 'bogus'"},
      {base + " --runs 4 --sweep hit:2:1:3", "MIN 2 > MAX 1"},
      {base + " --runs 4 --sweep hit:0:1:0", "STEPS '0'"},
      {base + " --runs 4 --jobs 0", "--jobs"},
      {base + " --runs 4 --horizon 2", "--horizon"},
      {base + " --runs 4 --tube-margin -0.1", "--tube-margin"},
      {"montecarlo --scenario no-such-scenario.yaml --runs 4", "no-such-scenario.yaml"},
  };
  for (const auto& c : cases) {
    const auto run = runCmpcc(c.arguments + out, dir);
    EXPECT_EQ(run.exit_code, 2) << c.arguments;
    EXPECT_NE(run.err.find(c.message), std::string::npos) << c.arguments << "\n" << run.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out")) << c.arguments;
  }
}

}  // namespace
}  // namespace cmpcc::run
