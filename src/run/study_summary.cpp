#include "cmpcc/run/study_summary.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cmpcc/run/failure_cause.hpp"
#include "cmpcc/run/study_statistics.hpp"
#include "cmpcc/sim/metric_description.hpp"

namespace cmpcc::run {
namespace {

nlohmann::json percentilesJson(std::vector<double> values) {
  const sim::Percentiles p = sim::percentiles(std::move(values));
  return {{"p50", p.median}, {"p90", p.p90}, {"p99", p.p99}, {"max", p.max}};
}

// The low tail of a quantity where small is bad (clearance): the nearest-rank 50th, 10th and
// 1st percentiles from below (the ceil(f n)-th smallest value) and the minimum.
nlohmann::json lowTailJson(std::vector<double> values) {
  if (values.empty()) return {{"p50", 0.0}, {"p10", 0.0}, {"p1", 0.0}, {"min", 0.0}};
  std::sort(values.begin(), values.end());
  const auto rank = [&values](double fraction) {
    const auto index =
        static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(values.size())));
    return values[std::min(std::max<std::size_t>(index, 1), values.size()) - 1];
  };
  return {{"p50", rank(0.5)}, {"p10", rank(0.1)}, {"p1", rank(0.01)}, {"min", values.front()}};
}

nlohmann::json rateJson(std::uint64_t successes, std::uint64_t runs) {
  const Interval interval = wilsonInterval(successes, runs);
  nlohmann::json out;
  out["runs"] = runs;
  out["successes"] = successes;
  out["success_rate"] =
      runs > 0 ? nlohmann::json(static_cast<double>(successes) / static_cast<double>(runs))
               : nlohmann::json(nullptr);
  out["wilson_95"] = {interval.low, interval.high};
  return out;
}

nlohmann::json::json_pointer metricPointer(const std::string& key) {
  std::string pointer = "/" + key;
  std::replace(pointer.begin(), pointer.end(), '.', '/');
  return nlohmann::json::json_pointer(pointer);
}

// Whether the run's files hold a value of `metric` for the controller: a flight has it
// (sim::hasMetric) and the study it was read from knew it.
bool recorded(const sim::MetricDescription& metric, const ControllerRecord& record) {
  return sim::hasMetric(metric, record.metrics) && !record.isAbsent(metric.key);
}

nlohmann::json countJson(const std::vector<RunRecord>& runs, sim::ControllerKind controller,
                         const sim::MetricDescription& metric) {
  long total = 0;
  std::uint64_t with = 0;
  for (const RunRecord& run : runs) {
    const long count = static_cast<long>(metric.value(run.controller(controller).metrics));
    total += count;
    if (count > 0) ++with;
  }
  return {{"total", total}, {"runs", with}};
}

// A study of a world (the collision metric measured in every run) also rates the runs without
// a collision, whatever their corridor exits: the rate an obstacle study compares.
bool allHaveObstacles(const std::vector<RunRecord>& runs) {
  return !runs.empty() && std::all_of(runs.begin(), runs.end(), [](const RunRecord& run) {
    return std::all_of(run.controllers.begin(), run.controllers.end(),
                       [](const ControllerRecord& record) { return record.metrics.has_obstacles; });
  });
}

std::uint64_t collisionFreeRuns(const std::vector<RunRecord>& runs,
                                sim::ControllerKind controller) {
  return static_cast<std::uint64_t>(
      std::count_if(runs.begin(), runs.end(), [controller](const RunRecord& run) {
        return run.controller(controller).metrics.collisions == 0;
      }));
}

nlohmann::json collisionFreeJson(const std::vector<RunRecord>& runs,
                                 sim::ControllerKind controller) {
  return rateJson(collisionFreeRuns(runs, controller), runs.size());
}

nlohmann::json controllerSummary(const std::vector<RunRecord>& runs,
                                 sim::ControllerKind controller) {
  std::uint64_t successes = 0;
  std::uint64_t timeouts = 0;
  for (const RunRecord& run : runs) {
    const sim::FlightMetrics& metrics = run.controller(controller).metrics;
    if (metrics.completed) ++successes;
    if (!metrics.reached_end) ++timeouts;
  }
  nlohmann::json out = rateJson(successes, runs.size());
  out["not_reached_end"] = timeouts;
  if (allHaveObstacles(runs)) out["collision_free"] = collisionFreeJson(runs, controller);
  // The metrics the description says a study summarises; one missing from a run (a study
  // written before the metric existed) is left out rather than summarised over some runs.
  for (const sim::MetricDescription& metric : sim::flightMetricDescription()) {
    if (metric.study == sim::StudyStatistic::none) continue;
    const bool everywhere = std::all_of(runs.begin(), runs.end(), [&](const RunRecord& run) {
      return recorded(metric, run.controller(controller));
    });
    if (!everywhere) continue;
    const nlohmann::json::json_pointer key = metricPointer(metric.key);
    if (metric.study == sim::StudyStatistic::total) {
      out[key] = countJson(runs, controller, metric);
      continue;
    }
    std::vector<double> values;
    for (const RunRecord& run : runs)
      values.push_back(metric.value(run.controller(controller).metrics));
    out[key] = metric.study == sim::StudyStatistic::high_tail ? percentilesJson(values)
                                                              : lowTailJson(values);
  }
  // Failed runs by cause (a study written before failure causes has none).
  nlohmann::json causes = nlohmann::json::object();
  for (const FailureCause cause : kFailureCauses) causes[toString(cause)] = 0;
  for (const RunRecord& run : runs) {
    const std::optional<FailureCause>& cause = run.controller(controller).failure_cause;
    if (cause && *cause != FailureCause::none) {
      causes[toString(*cause)] = causes.value(toString(*cause), 0) + 1;
    }
  }
  out["failure_causes"] = causes;
  return out;
}

nlohmann::json optionalNumber(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json sweepSummary(const StudySpec& spec, const std::vector<RunRecord>& runs) {
  const Sweep& sweep = *spec.sweep;
  nlohmann::json steps = nlohmann::json::array();
  nlohmann::json largest;
  const bool obstacles = allHaveObstacles(runs);
  std::map<sim::ControllerKind, std::vector<SweepPoint>> points;
  std::map<sim::ControllerKind, std::vector<SweepPoint>> free_points;
  for (int k = 0; k < sweep.steps; ++k) {
    nlohmann::json step;
    step["value"] = sweep.value(k);
    for (const sim::ControllerKind controller : kStudyControllers) {
      SweepPoint point{sweep.value(k), 0, 0};
      SweepPoint free{sweep.value(k), 0, 0};
      for (const RunRecord& run : runs) {
        if (run.index / spec.runs != static_cast<std::uint64_t>(k)) continue;
        ++point.runs;
        ++free.runs;
        if (run.controller(controller).metrics.completed) ++point.successes;
        if (run.controller(controller).metrics.collisions == 0) ++free.successes;
      }
      nlohmann::json rates = rateJson(point.successes, point.runs);
      if (obstacles) rates["collision_free"] = rateJson(free.successes, free.runs);
      step[sim::toString(controller)] = rates;
      points[controller].push_back(point);
      free_points[controller].push_back(free);
    }
    steps.push_back(step);
  }
  const auto largestJson = [](const std::vector<SweepPoint>& tally) {
    return nlohmann::json{
        {"point_estimate",
         optionalNumber(largestPassingValue(tally, 0.95, PassCriterion::point_estimate))},
        {"lower_bound",
         optionalNumber(largestPassingValue(tally, 0.95, PassCriterion::lower_bound))}};
  };
  for (const sim::ControllerKind controller : kStudyControllers) {
    nlohmann::json entry = largestJson(points[controller]);
    if (obstacles) entry["collision_free"] = largestJson(free_points[controller]);
    largest[sim::toString(controller)] = entry;
  }
  return {{"quantity", sweepName(sweep.quantity)},
          {"unit", unit(sweep.quantity)},
          {"steps", steps},
          {"largest_95", largest}};
}

}  // namespace

nlohmann::json studySummary(const StudyResult& result) {
  nlohmann::json summary;
  summary["format"] = "cmpcc-montecarlo-summary";
  summary["version"] = 1;
  summary["study"] = studySpecJson(result.spec);
  summary["runs_planned"] = result.spec.shardIndices().size();
  summary["runs_done"] = result.runs.size();
  summary["complete"] = result.complete;
  summary["success"] =
      "completed: reached the end (laps, or the open reference's end) with no corridor exit "
      "and no collision with a true obstacle (scenarios with a world) before the timeout; "
      "collision_free (scenarios with a world): no collision, whatever the exits";
  nlohmann::json controllers;
  for (const sim::ControllerKind controller : kStudyControllers) {
    controllers[sim::toString(controller)] = controllerSummary(result.runs, controller);
  }
  summary["controllers"] = controllers;
  summary["sweep"] =
      result.spec.sweep ? sweepSummary(result.spec, result.runs) : nlohmann::json(nullptr);
  return summary;
}

nlohmann::json studyTiming(const StudyResult& result) {
  nlohmann::json timing;
  timing["format"] = "cmpcc-montecarlo-timing";
  timing["version"] = 1;
  timing["wall_time_s"] = result.wall_time_s;
  timing["runs_done"] = result.runs.size();
  timing["runs_per_second"] =
      result.wall_time_s > 0.0 ? static_cast<double>(result.runs.size()) / result.wall_time_s : 0.0;
  timing["jobs"] = result.jobs;
  timing["merged_shards"] = result.merged_shards;
  nlohmann::json controllers;
  for (const sim::ControllerKind controller : kStudyControllers) {
    std::vector<double> medians;
    std::vector<double> p99s;
    std::vector<double> step_medians;
    double solve_max = 0.0;
    double step_max = 0.0;
    double flight_wall = 0.0;
    for (const RunRecord& run : result.runs) {
      const sim::FlightMetrics& t = run.controller(controller).metrics;
      medians.push_back(t.solve_us.median);
      p99s.push_back(t.solve_us.p99);
      solve_max = std::max(solve_max, t.solve_us.max);
      step_medians.push_back(t.step_us.median);
      step_max = std::max(step_max, t.step_us.max);
      flight_wall += t.wall_time_s;
    }
    controllers[sim::toString(controller)] = {
        {"solve_us",
         {{"p50", sim::percentiles(medians).median},
          {"p99", sim::percentiles(p99s).p99},
          {"max", solve_max}}},
        {"step_us", {{"p50", sim::percentiles(step_medians).median}, {"max", step_max}}},
        {"flight_wall_time_s", flight_wall}};
  }
  timing["controllers"] = controllers;
  return timing;
}

}  // namespace cmpcc::run
