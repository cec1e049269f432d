#pragma once
/// @file
/// A Monte Carlo study's folder (docs/run-output.md "Monte Carlo study"): runs.jsonl (one line
/// per RunRecord: index, sweep value, draw, per controller the reproducible metrics and the
/// failure cause, replay), timing.jsonl (per run the wall-clock metrics), summary.json,
/// timing.json and report.html. The records meet JSON here and nowhere else.

#include <cstddef>
#include <string>
#include <vector>

#include "cmpcc/run/run_record.hpp"
#include "cmpcc/run/study_result.hpp"

namespace cmpcc::run {

/// The run's runs.jsonl line (without the newline): the metrics as run::metricsToJson gives them
/// without the wall-clock ones and without absent_metrics, failure_cause null for none.
std::string runLine(const RunRecord& run);
/// The run's timing.jsonl line (without the newline): index and per controller the wall-clock
/// metrics (isWallClockMetric).
std::string timingLine(const RunRecord& run);

/// The record of a runs.jsonl line, its wall-clock metrics left at their defaults. A metric the
/// line does not have goes into absent_metrics (a study written before it existed); a real
/// metric written as null (not finite) is read as NaN. Throws std::invalid_argument
/// "FILE: line LINE: FIELD: what is wrong" for invalid JSON, a missing or mistyped field or an
/// unknown failure cause.
RunRecord parseRunLine(const std::string& text, const std::string& file, std::size_t line);
/// The run index of a timing.jsonl line. Throws as parseRunLine.
std::uint64_t timingLineIndex(const std::string& text, const std::string& file, std::size_t line);
/// Reads a timing.jsonl line into `run`'s wall-clock metrics. Throws as parseRunLine, and when
/// the line's index is not run.index.
void parseTimingLine(const std::string& text, const std::string& file, std::size_t line,
                     RunRecord& run);

/// Runs from their runs.jsonl and timing.jsonl lines given apart and in any order (the Python
/// package's Dask tasks; "runs" and "timings" stand for the files in errors), in the order of
/// `run_lines`, each with the timing line of its index. Throws std::invalid_argument as
/// parseRunLine, or naming the run whose timing is missing.
std::vector<RunRecord> parseRunsAndTimings(const std::vector<std::string>& run_lines,
                                           const std::vector<std::string>& timing_lines);

/// Writes runs.jsonl, timing.jsonl, summary.json, timing.json and report.html into `directory`
/// (created if missing), each to a temporary name and renamed; everything is formatted before
/// the first file is written. Returns the report's path. Throws std::runtime_error naming the
/// file on I/O failure.
std::string writeStudyDirectory(const std::string& directory, const StudyResult& result);

/// A folder written by writeStudyDirectory: its spec (with its shard), its runs with their
/// timings, whether complete, and the wall time, jobs and merged shards of timing.json. Throws
/// std::runtime_error naming the file (and the line and field) when a file is unreadable or not
/// a study's, or when runs.jsonl, timing.jsonl and summary.json's runs_done do not agree.
StudyResult readStudyDirectory(const std::string& directory);

}  // namespace cmpcc::run
