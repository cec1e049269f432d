#pragma once
/// @file
/// Writes a run's self-contained HTML flight report (3D view, plots, metrics table).

#include <string>

#include <cmpcc/report/bundle.hpp>
#include <cmpcc/report/report_data.hpp>

namespace cmpcc::report {

/// Reads RUN_DIR/summary.json and RUN_DIR/report_data.json, checks them, and writes
/// RUN_DIR/report.html with `bundle` and the (shrunk) data inlined; returns that path.
/// The file is written to a temporary name and renamed, so on any error no report.html is
/// created and an existing one is left untouched.
/// Throws cmpcc::io::LoadError (bad or missing input, naming the file and field) or
/// std::runtime_error (unwritable directory).
std::string writeReport(const std::string& run_dir, const Bundle& bundle,
                        const ReportLimits& limits = {});

/// As above with the bundle embedded at build time; throws std::runtime_error("report bundle not
/// built: run scripts/setup.sh ...") when the library was built without it.
std::string writeReport(const std::string& run_dir);

/// The complete page for already validated inputs: `summary` and `data` are inlined as given
/// (shrink `data` first; `summary` keeps its key order for the metrics table),
/// `run_name` is shown as the run's name. Inline text is escaped so that no "</script" or
/// "</style" in the data or the bundle can end its element early.
std::string renderReportHtml(const nlohmann::ordered_json& summary, const nlohmann::json& data,
                             const std::string& run_name, const Bundle& bundle);

}  // namespace cmpcc::report
