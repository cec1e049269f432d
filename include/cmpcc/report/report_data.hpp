#pragma once
/// @file
/// Checking and shrinking a run's report inputs (summary.json and report_data.json, specified in
/// docs/report.md) before they are inlined into report.html.

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace cmpcc::report {

/// Size budget of the data inlined into a report. The defaults keep a 60 s flight's report
/// (two controllers, plans with tubes) near 2 MB including the ~0.6 MB bundle.
struct ReportLimits {
  /// Samples kept per controller time series (and for the undisturbed time profile). Longer
  /// series are strided; corridor exits and entries and the extreme samples are always kept.
  std::size_t max_series_samples = 3000;
  /// Reference samples kept (strided, last sample kept).
  std::size_t max_reference_samples = 2000;
  /// Numbers kept over all plans (horizon and tube coordinates); whole plans are strided.
  std::size_t max_plan_numbers = 150000;
  /// Points of the world's point cloud kept (every k-th point); `world.points_total` tells the
  /// page how many there were.
  std::size_t max_world_points = 20000;
  /// Significant decimal digits every floating-point number is rounded to (1..17). 6 digits is
  /// 0.1 mm at 100 m and 0.1 ms at 100 s, below anything a plot or the 3D view can show.
  int significant_digits = 6;

  /// Throws std::invalid_argument naming the field when a limit is zero or out of range.
  void validate() const;
};

/// Checks report_data.json's content against format version 1. `file` is only used in messages.
/// Throws cmpcc::io::LoadError naming the file, the field path (e.g.
/// "controllers.cmpcc.series.x[12]") and the offending value.
void validateReportData(const nlohmann::json& data, const std::string& file);

/// Checks summary.json: an object of controllers, each with the required metrics. Throws
/// cmpcc::io::LoadError naming the file and the field.
void validateSummary(const nlohmann::json& summary, const std::string& file);

/// A validated report_data with series, reference, plans and the undisturbed profile decimated to
/// `limits` and floating-point numbers rounded; the input is not modified.
nlohmann::json shrinkReportData(const nlohmann::json& data, const ReportLimits& limits);

}  // namespace cmpcc::report
