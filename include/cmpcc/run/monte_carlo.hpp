#pragma once
/// @file
/// Monte Carlo studies (`cmpcc montecarlo`, docs/run-output.md "Monte Carlo study"): R flights
/// of CMPCC and of the tracking baseline on the same random draws, run on worker threads,
/// summarised, written to a folder, split into shards and merged again.
///
/// Everything in runs.jsonl and summary.json is a function of the scenario, the study's spec and
/// the flights (bit-reproducible); wall-clock solve times go to timing.jsonl and timing.json, so
/// that the same study gives the same bytes whatever the number of threads or shards.

#include <atomic>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cmpcc/run/controller_options.hpp"
#include "cmpcc/run/monte_carlo_draw.hpp"
#include "cmpcc/scenario/scenario.hpp"
#include "cmpcc/sim/flight_metrics.hpp"

namespace cmpcc::run {

/// `--sweep NAME:MIN:MAX:STEPS`: `quantity` held at `steps` values evenly spaced on [min, max].
struct Sweep {
  DrawQuantity quantity = DrawQuantity::hit;
  double min = 0.0;
  double max = 0.0;
  int steps = 1;

  /// Value of step k (min for a single step).
  double value(int k) const;
  /// NAME:MIN:MAX:STEPS with the numbers in their shortest exact form.
  std::string text() const;
  /// Throws std::invalid_argument: min > max, non-finite, steps < 1, or a value outside the
  /// quantity's domain (negative magnitude, factor <= 0).
  void validate() const;
};
/// Parses NAME:MIN:MAX:STEPS (NAME a sweepName). Throws std::invalid_argument saying what is
/// wrong with `text`.
Sweep parseSweep(const std::string& text);

/// `--shard I/N`: this process runs the indices i with i % N == I (0-based).
struct Shard {
  std::uint64_t index = 0;
  std::uint64_t count = 1;
};
/// Parses I/N (0 <= I < N). Throws std::invalid_argument saying what is wrong with `text`.
Shard parseShard(const std::string& text);

/// What a study is: everything its draws and flights depend on.
struct StudySpec {
  /// The --scenario argument as given (a built-in name or a file), for the replay commands.
  std::string scenario_argument;
  std::string scenario_name;
  std::uint64_t seed = 1;
  /// R: runs per controller, or per sweep step.
  std::uint64_t runs = 0;
  std::optional<Sweep> sweep;
  Shard shard;
  /// Overrides of the scenario's flight length (0: the scenario's laps / fly to the end).
  double laps = 0.0;
  double duration = 0.0;
  /// Overrides of the scenario's controller settings, the same in every run of the study.
  ControllerOptions controller;
  scenario::MonteCarloSettings ranges;

  /// Run indices of the whole study: runs x sweep steps. Run i of a sweep is step i / runs with
  /// draw i % runs, so every step sees the same draws of the other quantities.
  std::uint64_t totalRuns() const;
  /// Throws std::invalid_argument naming the field: runs == 0, a bad sweep or shard, negative
  /// laps or duration, controller options that make the controller's settings invalid,
  /// invalid ranges.
  void validate() const;
  /// The indices this shard runs, increasing.
  std::vector<std::uint64_t> shardIndices() const;
  /// The `cmpcc fly` command that flies run `index` alone, bit for bit as in the study.
  std::string replayCommand(std::uint64_t index) const;
};

/// The flight settings of a run (resolveFlightSettings): the scenario's with the spec's laps,
/// duration and controller options, no plan snapshots, then `draw` (none: before the draw).
sim::FlightSettings studyFlightSettings(const scenario::Scenario& scenario, const StudySpec& spec,
                                        const MonteCarloDraw* draw = nullptr);
/// Run `index`'s draw (drawRun with the spec's seed, sweep step and ranges).
MonteCarloDraw studyDraw(const StudySpec& spec, std::uint64_t index, double nominal_duration_s);

/// Metrics as run::metricsToJson gives them without the wall-clock entries (solve_us, step_us,
/// wall_time_s, real_time_factor), and those entries alone.
nlohmann::json reproducibleMetricsJson(const sim::FlightMetrics& metrics);
nlohmann::json wallClockMetricsJson(const sim::FlightMetrics& metrics);

struct StudyProgress {
  std::uint64_t done = 0;
  std::uint64_t total = 0;
  double elapsed_s = 0.0;
};

struct StudyOptions {
  /// Worker threads; 0: std::thread::hardware_concurrency() (at least 1).
  unsigned jobs = 0;
  /// When it becomes true, workers take no new run; the runs in flight finish.
  const std::atomic<bool>* cancel = nullptr;
  /// Called after each finished run (from a worker thread, one call at a time).
  std::function<void(const StudyProgress&)> progress;
};

struct StudyResult {
  StudySpec spec;
  /// One runs.jsonl object per finished run, by increasing index: index, sweep step value (with a
  /// sweep), the draw, reproducible metrics of "cmpcc" and "tracking", the replay command.
  std::vector<nlohmann::json> runs;
  /// One timing.jsonl object per finished run, same order: index and wall-clock metrics.
  std::vector<nlohmann::json> timings;
  /// Every index of the shard finished (not cancelled).
  bool complete = false;
  double wall_time_s = 0.0;    ///< whole study; summed over shards after a merge
  unsigned jobs = 1;           ///< worker threads (0 after a merge)
  unsigned merged_shards = 0;  ///< shard folders joined by mergeStudies (0: not merged)
};

/// Runs the spec's shard of the study. Deterministic: the same scenario and spec give the same
/// runs whatever the jobs. Throws std::invalid_argument on an invalid spec, and rethrows the
/// first error of a flight (after the other workers stopped).
StudyResult runStudy(const scenario::Scenario& scenario, const StudySpec& spec,
                     const StudyOptions& options = {});

/// The whole study (shard 0/1) from runs flown elsewhere, e.g. by runStudy on shards in other
/// processes (the Python package's Dask tasks): runs and timings (their runs.jsonl and
/// timing.jsonl objects) sorted by index. Throws std::invalid_argument naming the run when one
/// is not in the study, given twice, missing, or its timing is missing.
StudyResult assembleStudy(const StudySpec& spec, std::vector<nlohmann::json> runs,
                          std::vector<nlohmann::json> timings, double wall_time_s, unsigned jobs);

/// summary.json (docs/run-output.md): the spec, how many runs were done, whether complete, and
/// per controller the success rate with its Wilson interval and the metric distributions; with
/// a sweep, per step and the largest passing magnitudes.
nlohmann::json studySummary(const StudyResult& result);
/// timing.json: wall-clock solve and step times over the runs, the study's wall time and rate.
nlohmann::json studyTiming(const StudyResult& result);

/// Writes runs.jsonl, timing.jsonl, summary.json, timing.json and report.html into `directory`
/// (created if missing), each to a temporary name and renamed; everything is formatted before
/// the first file is written. Returns the report's path. Throws std::runtime_error naming the
/// file on I/O failure.
std::string writeStudyDirectory(const std::string& directory, const StudyResult& result);

/// Reads the study folders written by writeStudyDirectory (the shards of one study) and joins
/// them. Throws std::runtime_error naming the folder and the field when a folder is unreadable,
/// the shards' scenario, seed, runs, sweep, flight length or ranges differ, a run is in two
/// shards, or any run of the study is missing.
StudyResult mergeStudies(const std::vector<std::string>& directories);

}  // namespace cmpcc::run
