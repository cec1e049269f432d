#pragma once
/// @file
/// What a Monte Carlo study is (`cmpcc montecarlo`, docs/run-output.md "Monte Carlo study"): the
/// scenario, seed, runs, optional sweep and shard, flight length, controller options and draw
/// ranges, and its JSON (summary.json's `study`), from which a merge reads the spec back.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cmpcc/run/controller_options.hpp"
#include "cmpcc/run/monte_carlo_draw.hpp"
#include "cmpcc/scenario/monte_carlo_settings.hpp"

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

/// summary.json's `study`: scenario, scenario_argument, seed, runs, total_runs, sweep (null or
/// quantity, min, max, steps, text), laps, duration, controller, montecarlo (the ranges), shard.
nlohmann::json studySpecJson(const StudySpec& spec);
/// The spec of a summary.json's `study`, validated. A study written before the controller options
/// existed has none. Throws nlohmann::json::exception for a missing or mistyped field and
/// std::invalid_argument for an invalid spec.
StudySpec studySpecFromJson(const nlohmann::json& study);

}  // namespace cmpcc::run
