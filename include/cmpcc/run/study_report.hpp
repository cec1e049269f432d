#pragma once
/// @file
/// report.html of a Monte Carlo study: one self-contained page (inline CSS and SVG charts, no
/// scripts, nothing fetched) with the success rates and their intervals, the metric
/// distributions, the success rate against each drawn magnitude (binned) and against a swept
/// one, and the worst runs with the commands that replay them (docs/run-output.md).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cmpcc/run/run_record.hpp"

namespace cmpcc::run {

/// The page for a study's summary.json (studySummary), its runs and timing.json (studyTiming).
std::string studyReportHtml(const nlohmann::json& summary, const std::vector<RunRecord>& runs,
                            const nlohmann::json& timing);

}  // namespace cmpcc::run
