#pragma once
/// @file
/// A flight's files (documented in docs/run-output.md): per controller `log_<name>.csv` (one row
/// per command tick, bit-reproducible) and `timing_<name>.csv` (wall-clock solve times), then
/// `summary.json` (the metrics), `report_data.json` (what the HTML report draws) and
/// `report.html`.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "cmpcc/run/run_result.hpp"
#include "cmpcc/scenario/scenario.hpp"
#include "cmpcc/sim/flight_metrics.hpp"
#include "cmpcc/sim/flight_run.hpp"

namespace cmpcc::run {

/// One column of the run log (log_<controller>.csv): its name and its value at a tick (an integer
/// field as a double, exactly). The Python package makes its in-memory logs from the same table.
struct FlightLogColumn {
  const char* name;
  double (*value)(const sim::FlightTick& tick);
  bool integer;  ///< written as an integer
};
/// The run log's columns in file order (docs/run-output.md).
const std::vector<FlightLogColumn>& flightLogColumns();

/// The run log CSV: a header row, then one row per command tick (flightLogColumns).
void writeFlightLog(std::ostream& out, const sim::FlightLog& log);
/// The wall-clock timing CSV: one row per planner step.
void writeTimingLog(std::ostream& out, const sim::FlightLog& log);
/// The metrics of one controller as summary.json has them: every entry of
/// sim::flightMetricDescription() the flight has (sim::hasMetric) at its dotted key.
nlohmann::json metricsToJson(const sim::FlightMetrics& metrics);
/// report_data.json's `metrics`: the description as data (key, label, unit, group, controllers,
/// kind, decimals), in table order, for the report's metrics table (docs/report.md).
nlohmann::json metricDescriptionJson();
/// summary.json: per controller (by sim::toString name) its metricsToJson.
nlohmann::json runSummary(const RunResult& result);
/// report_data.json (format cmpcc-report-data, version 2; docs/report.md).
nlohmann::json reportData(const scenario::Scenario& scenario, const RunResult& result);

/// report_data.json's `world` section: bounds, boxes (centre, half extents, rotation as a unit
/// quaternion [w, x, y, z]), cylinders, and every point flat (the report writer decimates them).
nlohmann::json worldJson(const planning::World& world);
/// report_data.json's `taught_path`: flat waypoints and whether the path is closed.
nlohmann::json taughtPathJson(const planning::TaughtPath& path);

/// More files of a run (`cmpcc fly --bag`): called by writeRunDirectory after the run's own
/// files with the folder being filled (the staging folder while `directory` is new, see
/// io::writeDirectory), so that they are kept or lost together with the run folder.
using ExtraRunFiles = std::function<void(const std::filesystem::path& folder)>;

/// Writes every file into `directory` (created if missing), then calls `extra` if set. Each file
/// is written to a temporary name and renamed, so an error leaves no partial file; a folder that
/// did not exist before is not left after an error. Returns the report's path.
/// Throws std::runtime_error naming the file on I/O failure.
std::string writeRunDirectory(const std::string& directory, const scenario::Scenario& scenario,
                              const RunResult& result, const ExtraRunFiles& extra = {});

/// What `cmpcc plan` reports about a planned scenario (plan.json; report_data.json's `plan`):
/// polyhedra, waypoints, reference duration (s) and length (m), its peak speed (m/s) and
/// acceleration (m/s^2) sampled every 1 ms, the planner's limits, the world's obstacle counts,
/// `time_profile` (whether the reference is the path re-timed by a separate time profile) and
/// then `path_duration_s` (the path's own duration), and `planning_time_s` (wall clock, as
/// measured by the caller).
nlohmann::json planSummary(const scenario::Scenario& scenario, double planning_time_s);

/// time_profile.csv: one row per node k of the profile: time t_k (s), path parameter s_k (s of
/// the path's own time), ds/dt at the node, and the d2s/dt2 (1/s) held from t_k to t_k+1 (0 on
/// the last node, which no cell follows).
std::string timeProfileCsv(const planning::TimeProfile& profile);

/// `cmpcc plan`'s files in `directory` (created if missing): corridor.yaml (cmpcc-corridor),
/// reference.yaml (cmpcc-trajectory; what `fly` flies), with a time profile also
/// path_reference.yaml (the planner's C2 path in its own time) and time_profile.csv, plan.json
/// (`plan`), summary.json (`{}`: no flights), report_data.json (no controllers; the world, the
/// taught path and `plan`) and report.html. Each file is written to a temporary name and renamed.
/// Returns the report's path.
std::string writePlanDirectory(const std::string& directory, const scenario::Scenario& scenario,
                               const nlohmann::json& plan);

}  // namespace cmpcc::run
