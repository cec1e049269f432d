#pragma once
/// @file
/// One run of a Monte Carlo study, typed: what the runner flies (run::runStudy), the summary and
/// the report read, and the study files hold as one runs.jsonl line and one timing.jsonl line
/// (study_files.hpp, the only place it meets JSON).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cmpcc/run/failure_cause.hpp"
#include "cmpcc/run/monte_carlo_draw.hpp"
#include "cmpcc/sim/flight_metrics.hpp"
#include "cmpcc/sim/metric_description.hpp"

namespace cmpcc::run {

/// The controllers of every study run, in the order of RunRecord::controllers.
inline constexpr std::array<sim::ControllerKind, 2> kStudyControllers = {
    sim::ControllerKind::cmpcc, sim::ControllerKind::tracking};

/// One controller's flight in a run.
struct ControllerRecord {
  /// computeMetrics of the flight. The wall-clock figures (isWallClockMetric) are timing.jsonl's,
  /// the others runs.jsonl's.
  sim::FlightMetrics metrics;
  /// Why it failed (none when it completed); std::nullopt for a run of a study written before
  /// failure causes existed.
  std::optional<FailureCause> failure_cause = FailureCause::none;
  /// The keys (sim::flightMetricDescription) that a run read from a study written before those
  /// metrics existed did not have: their metrics hold the defaults, the summary does not
  /// aggregate them and the files do not write them back. Empty for a run flown now.
  std::vector<std::string> absent_metrics;

  /// Whether the metric of `key` is absent (absent_metrics).
  bool isAbsent(const std::string& key) const;
};

struct RunRecord {
  /// Index in the study; with a sweep, of step index / spec.runs and draw index % spec.runs.
  std::uint64_t index = 0;
  /// The swept quantity's value of the run's step (studies with a sweep only).
  std::optional<double> sweep_value;
  /// The draw as the files hold it (recordedDraw).
  MonteCarloDraw draw;
  /// By kStudyControllers.
  std::array<ControllerRecord, 2> controllers;
  /// The `cmpcc fly` command that replays the run (StudySpec::replayCommand).
  std::string replay;

  const ControllerRecord& controller(sim::ControllerKind kind) const;
  ControllerRecord& controller(sim::ControllerKind kind);
};

/// `draw` without what runs.jsonl does not hold: the magnitudes of quantities not applied, the
/// hit's time and direction without a hit, the wind's direction without wind and the offset's
/// without an offset are the defaults. Applying it gives the same flight as `draw`.
MonteCarloDraw recordedDraw(const MonteCarloDraw& draw);

/// A wall-clock figure (solve_us.*, step_us.*, step_cpu_us.*, wall_time_s, real_time_factor):
/// in timing.jsonl, never in runs.jsonl, so that a study's runs are bit-reproducible.
bool isWallClockMetric(const sim::MetricDescription& metric);

/// Exact equality of everything the files hold (the metrics through their description).
bool operator==(const MonteCarloDraw& a, const MonteCarloDraw& b);
bool operator==(const ControllerRecord& a, const ControllerRecord& b);
bool operator==(const RunRecord& a, const RunRecord& b);
inline bool operator!=(const RunRecord& a, const RunRecord& b) { return !(a == b); }

}  // namespace cmpcc::run
