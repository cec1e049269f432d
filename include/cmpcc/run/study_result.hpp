#pragma once
/// @file
/// A Monte Carlo study's result in memory: its spec and its runs, as the runner (runStudy), the
/// merge (mergeStudies, assembleStudy) and the files (readStudyDirectory) give it, and as the
/// summary, the report and writeStudyDirectory take it.

#include <vector>

#include "cmpcc/run/run_record.hpp"
#include "cmpcc/run/study_spec.hpp"

namespace cmpcc::run {

struct StudyResult {
  StudySpec spec;
  /// The finished runs, by increasing index.
  std::vector<RunRecord> runs;
  /// Every index of the shard finished (not cancelled).
  bool complete = false;
  double wall_time_s = 0.0;    ///< whole study; summed over shards after a merge
  unsigned jobs = 1;           ///< worker threads (0 after a merge)
  unsigned merged_shards = 0;  ///< shard folders joined by mergeStudies (0: not merged)
};

}  // namespace cmpcc::run
