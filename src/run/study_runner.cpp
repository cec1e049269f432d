#include "cmpcc/run/study_runner.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

#include "cmpcc/run/failure_cause.hpp"
#include "cmpcc/run/monte_carlo.hpp"

namespace cmpcc::run {

RunRecord flyStudyRun(const scenario::Scenario& scenario, const StudySpec& spec,
                      double nominal_duration_s, std::uint64_t index) {
  const MonteCarloDraw draw = studyDraw(spec, index, nominal_duration_s);
  sim::FlightSettings settings = studyFlightSettings(scenario, spec, &draw);
  RunRecord run;
  run.index = index;
  if (spec.sweep) run.sweep_value = spec.sweep->value(static_cast<int>(index / spec.runs));
  run.draw = recordedDraw(draw);
  for (const sim::ControllerKind kind : kStudyControllers) {
    settings.controller = kind;
    const sim::FlightLog log = sim::runFlight(scenario.reference, scenario.corridor, settings);
    ControllerRecord& flown = run.controller(kind);
    flown.metrics = sim::computeMetrics(log);
    flown.failure_cause =
        classifyFailure(log, flown.metrics, settings, scenario.reference, scenario.corridor);
  }
  run.replay = spec.replayCommand(index);
  return run;
}

StudyResult runStudy(const scenario::Scenario& scenario, const StudySpec& spec,
                     const StudyOptions& options) {
  spec.validate();
  const auto start = std::chrono::steady_clock::now();
  const sim::FlightSettings base = studyFlightSettings(scenario, spec);
  base.validate();
  const double nominal = nominalFlightDuration(scenario.reference, base);
  const std::vector<std::uint64_t> indices = spec.shardIndices();

  std::vector<RunRecord> runs(indices.size());
  std::vector<char> finished(indices.size(), 0);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex mutex;
  std::uint64_t done = 0;

  const auto worker = [&] {
    while (!failed.load() && !(options.cancel && options.cancel->load())) {
      const std::size_t k = next.fetch_add(1);
      if (k >= indices.size()) return;
      try {
        runs[k] = flyStudyRun(scenario, spec, nominal, indices[k]);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        failed = true;
        return;
      }
      const std::lock_guard<std::mutex> lock(mutex);
      finished[k] = 1;
      ++done;
      if (options.progress) {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        options.progress({done, indices.size(), elapsed});
      }
    }
  };

  unsigned jobs = options.jobs > 0 ? options.jobs : std::thread::hardware_concurrency();
  jobs = std::max(1u, std::min<unsigned>(
                          jobs, static_cast<unsigned>(std::max<std::size_t>(1, indices.size()))));
  std::vector<std::thread> threads;
  for (unsigned j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& thread : threads) thread.join();
  if (error) std::rethrow_exception(error);

  StudyResult result;
  result.spec = spec;
  result.jobs = jobs;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    if (finished[k]) result.runs.push_back(std::move(runs[k]));
  }
  result.complete = result.runs.size() == indices.size();
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace cmpcc::run
