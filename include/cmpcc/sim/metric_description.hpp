#pragma once
/// @file
/// The one description of the flight metrics (FlightMetrics): key, label, unit, group, which
/// controllers have the figure, how it is shown and how a Monte Carlo study aggregates it. The
/// CLI's table, summary.json (run::metricsToJson), the report's metrics table (the description
/// travels in report_data.json) and the study summary and report all iterate it, so a new metric
/// is one entry here plus the code computing it in computeMetrics.

#include <functional>
#include <string>
#include <vector>

#include "cmpcc/sim/flight_metrics.hpp"

namespace cmpcc::sim {

/// The JSON type of a metric's value in summary.json: true/false, an integer, a number.
enum class MetricKind { flag, count, real };

/// The controllers that have the figure. The tracking baseline runs no planner steps, so it has
/// no solve times, iterations, fallbacks or tube slack: consumers show "-" (summary.json keeps
/// its zeros, the keys of every controller being the same).
enum class MetricControllers { both, cmpcc_only };

/// Table sections, in the order they are shown.
enum class MetricGroup { outcome, tracking, safety, motion, controller, timing, long_flight };

/// How a Monte Carlo study summarises the metric over its runs (run::studySummary):
/// not at all, the high tail (p50, p90, p99, max: large is bad), the low tail (p50, p10, p1, min:
/// small is bad) or the total and the number of runs with any (counts).
enum class StudyStatistic { none, high_tail, low_tail, total };

struct MetricDescription {
  /// Dotted path in summary.json ("solve_us.p99", "first_minute.iterations.median").
  std::string key;
  /// Short lower-case text without the unit ("solve p99").
  std::string label;
  /// "m", "s", "m/s", "m/s^2", "us", "" (unitless).
  std::string unit;
  MetricGroup group = MetricGroup::outcome;
  MetricControllers controllers = MetricControllers::both;
  MetricKind kind = MetricKind::real;
  /// Digits after the point a table shows (real only).
  int decimals = 2;
  StudyStatistic study = StudyStatistic::none;
  /// Only a flight among true obstacles (FlightMetrics::has_obstacles) has the figure; without
  /// them summary.json writes null and the tables "-".
  bool needs_obstacles = false;
  /// The value as a double: a flag is 0 or 1, a count exact (every count is far below 2^53).
  std::function<double(const FlightMetrics&)> value;
  /// The inverse of `value`: stores a double `value` gave (0 or 1 for a flag, a count's exact
  /// value), for readers of metrics written as numbers (a study's runs.jsonl).
  std::function<void(FlightMetrics&, double)> set;
};

/// Every flight metric, grouped (MetricGroup order) and in table order within a group. The keys
/// are unique; the long_flight group is present only when FlightMetrics::has_minutes.
const std::vector<MetricDescription>& flightMetricDescription();

/// The entry of `key`, or null.
const MetricDescription* findMetric(const std::string& key);

/// Whether `metrics` has the figure: the group long_flight only for a flight of two minutes or
/// more (has_minutes), a figure that needs obstacles only among them (has_obstacles).
bool hasMetric(const MetricDescription& metric, const FlightMetrics& metrics);

/// Whether `controller` has the figure.
bool controllerHasMetric(const MetricDescription& metric, ControllerKind controller);

/// The section heading of a group ("tracking", "solver timing (wall clock)").
const char* toString(MetricGroup group);
/// "flag", "count", "real".
const char* toString(MetricKind kind);
/// "none", "high_tail", "low_tail", "total".
const char* toString(StudyStatistic statistic);

/// The label with its unit, as a table row shows it: "solve p99 (us)", "completed".
std::string labelWithUnit(const MetricDescription& metric);

/// The value as a table cell: "yes"/"no", the integer, or fixed with `decimals` digits (never
/// "-0.00").
std::string formatMetric(const MetricDescription& metric, double value);

}  // namespace cmpcc::sim
