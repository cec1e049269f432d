#pragma once
/// @file
/// A flight's files (documented in docs/run-output.md): per controller `log_<name>.csv` (one row
/// per command tick, bit-reproducible) and `timing_<name>.csv` (wall-clock solve times), then
/// `summary.json` (the metrics), `report_data.json` (what the HTML report draws) and
/// `report.html`.

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "cmpcc/scenario/scenario.hpp"
#include "cmpcc/sim/flight_metrics.hpp"
#include "cmpcc/sim/flight_run.hpp"

namespace cmpcc::run {

/// One flown controller: its log and metrics.
struct FlownController {
  sim::FlightLog log;
  sim::FlightMetrics metrics;
};

/// Everything of one `cmpcc fly`.
struct RunResult {
  std::vector<FlownController> flights;
  /// CMPCC flown without the disturbances, for the report's time profile (optional).
  std::vector<sim::FlightTick> undisturbed_cmpcc;
};

/// The run log CSV: a header row, then one row per command tick.
void writeFlightLog(std::ostream& out, const sim::FlightLog& log);
/// The wall-clock timing CSV: one row per planner step.
void writeTimingLog(std::ostream& out, const sim::FlightLog& log);
/// The metrics of one controller as summary.json has them.
nlohmann::json metricsToJson(const sim::FlightMetrics& metrics);
/// report_data.json (format cmpcc-report-data, version 1; docs/report.md).
nlohmann::json reportData(const scenario::Scenario& scenario, const RunResult& result);

/// Writes every file into `directory` (created if missing). Each file is written to a temporary
/// name and renamed, so an error leaves no partial file. Returns the report's path.
/// Throws std::runtime_error naming the file on I/O failure.
std::string writeRunDirectory(const std::string& directory, const scenario::Scenario& scenario,
                              const RunResult& result);

}  // namespace cmpcc::run
