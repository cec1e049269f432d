#include "cmpcc/run/study_merge.hpp"

#include <filesystem>
#include <map>
#include <stdexcept>

#include "cmpcc/run/study_files.hpp"

namespace cmpcc::run {

StudyResult assembleStudy(const StudySpec& spec, std::vector<RunRecord> runs, double wall_time_s,
                          unsigned jobs) {
  StudyResult result;
  result.spec = spec;
  result.spec.shard = Shard{};
  result.spec.validate();
  const std::uint64_t total = result.spec.totalRuns();
  std::map<std::uint64_t, RunRecord> run_of;
  for (RunRecord& run : runs) {
    const std::uint64_t i = run.index;
    if (i >= total) {
      throw std::invalid_argument("run " + std::to_string(i) + " is not in the study (" +
                                  std::to_string(total) + " runs)");
    }
    if (!run_of.emplace(i, std::move(run)).second) {
      throw std::invalid_argument("run " + std::to_string(i) + " is given twice");
    }
  }
  for (std::uint64_t i = 0; i < total; ++i) {
    const auto found = run_of.find(i);
    if (found == run_of.end()) {
      throw std::invalid_argument("run " + std::to_string(i) + " of " + std::to_string(total) +
                                  " is missing");
    }
    result.runs.push_back(std::move(found->second));
  }
  result.complete = true;
  result.wall_time_s = wall_time_s;
  result.jobs = jobs;
  return result;
}

StudyResult mergeStudies(const std::vector<std::string>& directories) {
  if (directories.empty()) throw std::runtime_error("merge: no study folders given");
  StudyResult merged;
  std::map<std::uint64_t, RunRecord> by_index;
  std::map<std::uint64_t, std::string> owner;
  for (const std::string& directory : directories) {
    StudyResult shard = readStudyDirectory(directory);
    const StudySpec& spec = shard.spec;
    if (&directory == &directories.front()) {
      merged.spec = spec;
    } else {
      // Compared as read (studySpecFromJson), so that a study written before a field existed
      // compares with its default.
      const nlohmann::json mine = studySpecJson(spec), theirs = studySpecJson(merged.spec);
      for (const char* key : {"scenario", "scenario_argument", "seed", "runs", "sweep", "laps",
                              "duration", "controller", "montecarlo"}) {
        if (mine.at(key) != theirs.at(key)) {
          const std::string summary_path =
              (std::filesystem::path(directory) / "summary.json").string();
          throw std::runtime_error(summary_path + ": study." + key + " is " + mine.at(key).dump() +
                                   " but " + theirs.at(key).dump() + " in " + directories.front() +
                                   ": not shards of one study");
        }
      }
    }
    for (RunRecord& run : shard.runs) {
      const std::uint64_t index = run.index;
      if (index >= spec.totalRuns()) {
        throw std::runtime_error(directory + ": runs.jsonl: run " + std::to_string(index) +
                                 " is not in the study (" + std::to_string(spec.totalRuns()) +
                                 " runs)");
      }
      const auto [it, inserted] = owner.emplace(index, directory);
      if (!inserted) {
        throw std::runtime_error("merge: run " + std::to_string(index) + " is in both " +
                                 it->second + " and " + directory + " (overlapping shards)");
      }
      by_index[index] = std::move(run);
    }
    merged.wall_time_s += shard.wall_time_s;
    ++merged.merged_shards;
  }
  std::vector<std::uint64_t> missing;
  for (std::uint64_t i = 0; i < merged.spec.totalRuns(); ++i) {
    if (by_index.count(i) == 0) missing.push_back(i);
  }
  if (!missing.empty()) {
    std::string list;
    for (std::size_t k = 0; k < missing.size() && k < 10; ++k) {
      list += (k == 0 ? "" : ", ") + std::to_string(missing[k]);
    }
    if (missing.size() > 10) list += ", ...";
    throw std::runtime_error("merge: " + std::to_string(missing.size()) + " of " +
                             std::to_string(merged.spec.totalRuns()) + " runs are missing (" +
                             list + "): a shard was not given or did not finish");
  }
  merged.spec.shard = Shard{};
  for (auto& [index, run] : by_index) merged.runs.push_back(std::move(run));
  merged.complete = true;
  merged.jobs = 0;
  return merged;
}

}  // namespace cmpcc::run
