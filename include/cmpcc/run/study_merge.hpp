#pragma once
/// @file
/// One Monte Carlo study from its parts: the runs flown by shards in other processes (the Python
/// package's Dask tasks) or the folders of `cmpcc montecarlo --shard` (`cmpcc merge`). The merged
/// study's files are those of the study flown whole, byte for byte but for the wall clock.

#include <string>
#include <vector>

#include "cmpcc/run/study_result.hpp"

namespace cmpcc::run {

/// The whole study (shard 0/1) of `spec` from runs flown elsewhere, sorted by index. Throws
/// std::invalid_argument naming the run when one is not in the study, given twice or missing.
StudyResult assembleStudy(const StudySpec& spec, std::vector<RunRecord> runs, double wall_time_s,
                          unsigned jobs);

/// Reads the study folders written by writeStudyDirectory (the shards of one study) and joins
/// them. Throws std::runtime_error naming the folder and the field when a folder is unreadable
/// (readStudyDirectory), the shards' scenario, seed, runs, sweep, flight length, controller
/// options or ranges differ, a run is in two shards, or any run of the study is missing.
StudyResult mergeStudies(const std::vector<std::string>& directories);

}  // namespace cmpcc::run
