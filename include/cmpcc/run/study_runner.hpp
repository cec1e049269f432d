#pragma once
/// @file
/// Runs a Monte Carlo study's shard (`cmpcc montecarlo`) on worker threads: per run its draw, a
/// flight of CMPCC and one of the tracking baseline, their metrics and failure causes, as a
/// RunRecord. Deterministic whatever the number of threads: a run depends on its index alone.

#include <atomic>
#include <cstdint>
#include <functional>

#include "cmpcc/run/study_result.hpp"
#include "cmpcc/run/study_spec.hpp"
#include "cmpcc/scenario/scenario.hpp"

namespace cmpcc::run {

struct StudyProgress {
  std::uint64_t done = 0;
  std::uint64_t total = 0;
  double elapsed_s = 0.0;
};

struct StudyOptions {
  /// Worker threads; 0: std::thread::hardware_concurrency() (at least 1).
  unsigned jobs = 0;
  /// When it becomes true, workers take no new run; the runs in flight finish.
  const std::atomic<bool>* cancel = nullptr;
  /// Called after each finished run (from a worker thread, one call at a time).
  std::function<void(const StudyProgress&)> progress;
};

/// Flies run `index` of the study: its draw (studyDraw) resolved with the spec's settings
/// (studyFlightSettings), both controllers, their metrics and failure causes, and the replay
/// command. `nominal_duration_s` is nominalFlightDuration of the settings before the draw.
RunRecord flyStudyRun(const scenario::Scenario& scenario, const StudySpec& spec,
                      double nominal_duration_s, std::uint64_t index);

/// Runs the spec's shard of the study. Deterministic: the same scenario and spec give the same
/// runs whatever the jobs. Throws std::invalid_argument on an invalid spec, and rethrows the
/// first error of a flight (after the other workers stopped).
StudyResult runStudy(const scenario::Scenario& scenario, const StudySpec& spec,
                     const StudyOptions& options = {});

}  // namespace cmpcc::run
