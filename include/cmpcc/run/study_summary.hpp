#pragma once
/// @file
/// The statistics of a Monte Carlo study over its RunRecords, as summary.json and timing.json
/// hold them (docs/run-output.md "Monte Carlo study").

#include <nlohmann/json.hpp>

#include "cmpcc/run/study_result.hpp"

namespace cmpcc::run {

/// summary.json: the spec, how many runs were done, whether complete, and per controller the
/// success rate with its Wilson interval, the metric distributions the metric description asks
/// for (sim::StudyStatistic; a metric absent from some run is left out), the timeouts and the
/// failed runs by cause; with a sweep, per step and the largest passing magnitudes.
nlohmann::json studySummary(const StudyResult& result);
/// timing.json: wall-clock solve and step times over the runs, the study's wall time and rate.
nlohmann::json studyTiming(const StudyResult& result);

}  // namespace cmpcc::run
