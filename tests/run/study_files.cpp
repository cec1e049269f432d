// A study's typed run records and their files: a record survives its runs.jsonl and timing.jsonl
// lines exactly, a malformed line is named by file, line and field, and a study merged from
// partial results (shard folders, or runs assembled in any order) has the files of the study
// written whole. The records are drawn from seeds (no flights), so the file stays fast.

#include "cmpcc/run/study_files.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "cli/cli_test_support.hpp"
#include "cmpcc/run/monte_carlo.hpp"
#include "cmpcc/run/study_merge.hpp"
#include "cmpcc/run/study_summary.hpp"

namespace cmpcc::run {
namespace {

using test::readFile;
using test::scratchDirectory;

StudySpec syntheticSpec(std::uint64_t runs, bool sweep) {
  StudySpec spec;
  spec.scenario_argument = "figure-eight-calm";
  spec.scenario_name = "figure-eight-calm";
  spec.seed = 5;
  spec.runs = runs;
  spec.laps = 0.2;
  if (sweep) spec.sweep = parseSweep("wind:0:3:3");
  return spec;
}

// A number with all 53 bits of mantissa in use, so that a lossy text form would show.
double anyReal(std::mt19937_64& random) {
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-12, 12);
  return std::ldexp(mantissa(random), exponent(random));
}

// One controller's flight as a study could hold it: every figure the flight has drawn at random,
// the others at their defaults (computeMetrics leaves them so), and now and then the degenerate
// cases: no obstacles (null distance), no long-flight figures, a NaN (written as null), -0 and
// no failure cause (an old study). `absent`: the metrics an old study did not have.
ControllerRecord randomFlight(std::mt19937_64& random, const std::vector<std::string>& absent) {
  std::bernoulli_distribution coin(0.5);
  std::bernoulli_distribution rarely(0.15);
  std::uniform_int_distribution<long> count(0, 1000000);
  ControllerRecord record;
  sim::FlightMetrics& m = record.metrics;
  m.has_minutes = coin(random);
  m.has_obstacles = coin(random);
  for (const sim::MetricDescription& metric : sim::flightMetricDescription()) {
    if (!sim::hasMetric(metric, m)) continue;
    switch (metric.kind) {
      case sim::MetricKind::flag:
        metric.set(m, coin(random) ? 1.0 : 0.0);
        break;
      case sim::MetricKind::count:
        metric.set(m, static_cast<double>(count(random)));
        break;
      case sim::MetricKind::real:
        // No NaN where the summary sorts the values (there it would be no ordering).
        if (rarely(random)) {
          // Nor in the distance to obstacles: null there says the flight had none.
          const bool nan =
              metric.study == sim::StudyStatistic::none && !metric.needs_obstacles && coin(random);
          metric.set(m, nan ? std::numeric_limits<double>::quiet_NaN() : -0.0);
        } else {
          metric.set(m, anyReal(random));
        }
        break;
    }
  }
  const FailureCause causes[] = {
      FailureCause::none,    FailureCause::fault,      FailureCause::beyond_envelope,
      FailureCause::no_room, FailureCause::controller, FailureCause::collision,
      FailureCause::detour,  FailureCause::stopped};
  record.failure_cause =
      rarely(random)
          ? std::nullopt
          : std::optional<FailureCause>(causes[std::uniform_int_distribution<int>(0, 7)(random)]);
  const sim::FlightMetrics defaults;
  for (const std::string& key : absent) {
    record.absent_metrics.push_back(key);
    sim::findMetric(key)->set(m, sim::findMetric(key)->value(defaults));
  }
  return record;
}

// Metrics a run of an old study may lack (the same for both controllers: the version of the
// program that wrote it), in the order a reader meets them (runs.jsonl's, then timing.jsonl's).
// Never the outcome, nor the groups whose presence says whether the flight has them.
std::vector<std::string> randomAbsentMetrics(std::mt19937_64& random) {
  std::bernoulli_distribution rarely(0.1);
  std::vector<std::string> absent;
  for (const bool wall_clock : {false, true}) {
    for (const sim::MetricDescription& metric : sim::flightMetricDescription()) {
      if (isWallClockMetric(metric) == wall_clock && metric.group != sim::MetricGroup::outcome &&
          metric.group != sim::MetricGroup::long_flight && !metric.needs_obstacles &&
          rarely(random)) {
        absent.push_back(metric.key);
      }
    }
  }
  return absent;
}

RunRecord randomRun(std::mt19937_64& random, const StudySpec& spec, std::uint64_t index) {
  RunRecord run;
  run.index = index;
  if (spec.sweep) run.sweep_value = spec.sweep->value(static_cast<int>(index / spec.runs));
  run.draw = recordedDraw(studyDraw(spec, index, 20.0));
  const std::vector<std::string> absent = std::bernoulli_distribution(0.3)(random)
                                              ? randomAbsentMetrics(random)
                                              : std::vector<std::string>{};
  for (ControllerRecord& flight : run.controllers) flight = randomFlight(random, absent);
  run.replay = spec.replayCommand(index);
  return run;
}

StudyResult randomStudy(std::uint64_t seed, std::uint64_t runs, bool sweep) {
  std::mt19937_64 random(seed);
  StudyResult result;
  result.spec = syntheticSpec(runs, sweep);
  for (std::uint64_t i = 0; i < result.spec.totalRuns(); ++i) {
    result.runs.push_back(randomRun(random, result.spec, i));
  }
  result.complete = true;
  result.wall_time_s = 1.5;
  return result;
}

RunRecord throughLines(const RunRecord& run) {
  RunRecord read = parseRunLine(runLine(run), "runs.jsonl", 1);
  parseTimingLine(timingLine(run), "timing.jsonl", 1, read);
  return read;
}

TEST(StudyFiles, RunRecordsSurviveTheirLinesExactly) {
  int with_nan = 0;
  int with_absent = 0;
  int without_cause = 0;
  for (const std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    const StudyResult study = randomStudy(seed, 12, seed % 2 == 0);
    for (const RunRecord& run : study.runs) {
      const RunRecord read = throughLines(run);
      EXPECT_TRUE(read == run) << "seed " << seed << ", run " << run.index << "\n"
                               << runLine(run) << "\n"
                               << runLine(read);
      // And the lines of the record read are the lines it was read from, byte for byte.
      EXPECT_EQ(runLine(read), runLine(run));
      EXPECT_EQ(timingLine(read), timingLine(run));
      for (const ControllerRecord& flight : run.controllers) {
        for (const sim::MetricDescription& metric : sim::flightMetricDescription()) {
          with_nan += std::isnan(metric.value(flight.metrics)) ? 1 : 0;
        }
        with_absent += flight.absent_metrics.empty() ? 0 : 1;
        without_cause += flight.failure_cause ? 0 : 1;
      }
    }
  }
  // The degenerate cases were drawn.
  EXPECT_GT(with_nan, 0);
  EXPECT_GT(with_absent, 0);
  EXPECT_GT(without_cause, 0);
}

TEST(StudyFiles, AMalformedLineIsNamedByFileLineAndField) {
  const StudyResult study = randomStudy(7, 2, true);
  const nlohmann::json good = nlohmann::json::parse(runLine(study.runs[1]));
  const struct {
    const char* pointer;
    nlohmann::json value;
    const char* message;
  } cases[] = {
      {"/index", -1, "index: expected an unsigned integer, got number -1"},
      {"/sweep_value", "high", "sweep_value: expected a number"},
      {"/cmpcc/min_clearance_m", "0.1", "cmpcc.min_clearance_m: expected a number, got string"},
      {"/tracking/completed", 1, "tracking.completed: expected true or false"},
      {"/cmpcc/corridor_exits", 1.5, "cmpcc.corridor_exits: expected an integer"},
      {"/cmpcc/failure_cause", "gremlins", "cmpcc.failure_cause: unknown cause 'gremlins'"},
      {"/draw/noise_seed", -3, "draw.noise_seed: expected an unsigned integer"},
      {"/draw/wind_direction", {1.0, 0.0}, "draw.wind_direction: expected [x, y, z]"},
      {"/replay", 3, "replay: expected a command"},
  };
  for (const auto& c : cases) {
    nlohmann::json bad = good;
    bad[nlohmann::json::json_pointer(c.pointer)] = c.value;
    try {
      parseRunLine(bad.dump(), "shard1/runs.jsonl", 7);
      ADD_FAILURE() << c.pointer << " accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(
          std::string(error.what()).find(std::string("shard1/runs.jsonl: line 7: ") + c.message),
          std::string::npos)
          << error.what();
    }
  }
  for (const char* field : {"index", "draw", "cmpcc", "tracking", "replay"}) {
    nlohmann::json bad = good;
    bad.erase(field);
    EXPECT_THROW(
        {
          try {
            parseRunLine(bad.dump(), "runs.jsonl", 3);
          } catch (const std::invalid_argument& error) {
            EXPECT_NE(std::string(error.what())
                          .find("runs.jsonl: line 3: " + std::string(field) + ": missing"),
                      std::string::npos)
                << error.what();
            throw;
          }
        },
        std::invalid_argument);
  }
  EXPECT_THROW(
      {
        try {
          parseRunLine("{\"index\": 1,", "runs.jsonl", 2);
        } catch (const std::invalid_argument& error) {
          EXPECT_NE(std::string(error.what()).find("runs.jsonl: line 2: not valid JSON"),
                    std::string::npos)
              << error.what();
          throw;
        }
      },
      std::invalid_argument);
  RunRecord other = study.runs[0];
  try {
    parseTimingLine(timingLine(study.runs[1]), "timing.jsonl", 4, other);
    ADD_FAILURE() << "a timing line of another run accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("timing.jsonl: line 4: index: 1 is not run 0"),
              std::string::npos)
        << error.what();
  }
}

// The study split into `count` shard folders (shard k holds the indices i % count == k).
std::vector<std::string> writeShards(const StudyResult& whole, std::uint64_t count,
                                     const std::filesystem::path& dir) {
  std::vector<std::string> folders;
  for (std::uint64_t k = 0; k < count; ++k) {
    StudyResult shard = whole;
    shard.spec.shard = {k, count};
    shard.runs.clear();
    for (const RunRecord& run : whole.runs) {
      if (run.index % count == k) shard.runs.push_back(run);
    }
    folders.push_back((dir / ("shard" + std::to_string(k))).string());
    writeStudyDirectory(folders.back(), shard);
  }
  // Merged in another order than written.
  std::reverse(folders.begin(), folders.end());
  return folders;
}

TEST(StudyMerge, PartialResultsGiveTheFilesOfTheStudyWrittenWhole) {
  const auto dir = scratchDirectory("study_merge");
  // Two shards, three of a sweep, and three of a two-run study (the third shard has no run).
  const struct {
    std::uint64_t seed;
    std::uint64_t runs;
    bool sweep;
    std::uint64_t shards;
  } studies[] = {{11, 9, false, 2}, {12, 4, true, 3}, {13, 2, false, 3}};
  for (const auto& s : studies) {
    const std::string name = std::to_string(s.seed);
    const StudyResult whole = randomStudy(s.seed, s.runs, s.sweep);
    writeStudyDirectory((dir / name / "whole").string(), whole);
    const StudyResult merged = mergeStudies(writeShards(whole, s.shards, dir / name));
    EXPECT_EQ(merged.merged_shards, s.shards);
    EXPECT_EQ(merged.wall_time_s, 1.5 * static_cast<double>(s.shards));
    ASSERT_EQ(merged.runs.size(), whole.runs.size());
    for (std::size_t k = 0; k < whole.runs.size(); ++k) {
      EXPECT_TRUE(merged.runs[k] == whole.runs[k]) << name << " run " << k;
    }
    EXPECT_EQ(studySummary(merged).dump(), studySummary(whole).dump()) << name;
    writeStudyDirectory((dir / name / "merged").string(), merged);
    for (const char* file : {"runs.jsonl", "summary.json"}) {
      EXPECT_EQ(readFile(dir / name / "merged" / file), readFile(dir / name / "whole" / file))
          << name << " " << file;
    }

    // The same runs assembled from lines in any order (the Python package's Dask tasks).
    std::vector<std::string> run_lines;
    std::vector<std::string> timing_lines;
    for (const RunRecord& run : whole.runs) {
      run_lines.push_back(runLine(run));
      timing_lines.push_back(timingLine(run));
    }
    std::mt19937_64 random(s.seed);
    std::shuffle(run_lines.begin(), run_lines.end(), random);
    std::shuffle(timing_lines.begin(), timing_lines.end(), random);
    const StudyResult assembled =
        assembleStudy(whole.spec, parseRunsAndTimings(run_lines, timing_lines), 1.5, 2);
    EXPECT_EQ(studySummary(assembled).dump(), studySummary(whole).dump()) << name;
    ASSERT_EQ(assembled.runs.size(), whole.runs.size());
    for (std::size_t k = 0; k < whole.runs.size(); ++k) {
      EXPECT_TRUE(assembled.runs[k] == whole.runs[k]) << name << " run " << k;
    }
  }
}

TEST(StudyMerge, AFolderWhoseFilesDisagreeIsRefusedByName) {
  const auto dir = scratchDirectory("study_merge_refused");
  const StudyResult whole = randomStudy(21, 4, false);
  const std::vector<std::string> shards = writeShards(whole, 2, dir);
  // shards[1] is shard 0 (indices 0, 2): its second timing line is now run 0's.
  const std::string timing = readFile(std::filesystem::path(shards[1]) / "timing.jsonl");
  const std::string first = timing.substr(0, timing.find('\n') + 1);
  std::ofstream(std::filesystem::path(shards[1]) / "timing.jsonl") << first << first;
  try {
    mergeStudies(shards);
    ADD_FAILURE() << "merged";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(shards[1] + ": timing.jsonl line 2 is not run 2"),
              std::string::npos)
        << error.what();
  }
  // A bad field in runs.jsonl: the file, its line and the field.
  std::ofstream(std::filesystem::path(shards[1]) / "timing.jsonl") << timing;
  std::string runs = readFile(std::filesystem::path(shards[1]) / "runs.jsonl");
  const std::size_t replay = runs.rfind("\"replay\":");
  runs.replace(replay, 9, "\"replay\":0,\"x\":");
  std::ofstream(std::filesystem::path(shards[1]) / "runs.jsonl") << runs;
  try {
    mergeStudies(shards);
    ADD_FAILURE() << "merged";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what())
                  .find(shards[1] + "/runs.jsonl: line 2: replay: expected a command"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace cmpcc::run
