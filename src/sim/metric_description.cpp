#include "cmpcc/sim/metric_description.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace cmpcc::sim {
namespace {

using Value = std::function<double(const FlightMetrics&)>;
using Set = std::function<void(FlightMetrics&, double)>;

struct Builder {
  std::vector<MetricDescription> metrics;
  MetricGroup group = MetricGroup::outcome;

  MetricDescription& add(std::string key, std::string label, std::string unit, MetricKind kind,
                         int decimals, Value value, Set set) {
    MetricDescription metric;
    metric.key = std::move(key);
    metric.label = std::move(label);
    metric.unit = std::move(unit);
    metric.group = group;
    metric.kind = kind;
    metric.decimals = decimals;
    metric.value = std::move(value);
    metric.set = std::move(set);
    metrics.push_back(std::move(metric));
    return metrics.back();
  }
  MetricDescription& flag(std::string key, std::string label, bool FlightMetrics::*member) {
    return add(
        std::move(key), std::move(label), "", MetricKind::flag, 0,
        [member](const FlightMetrics& m) { return m.*member ? 1.0 : 0.0; },
        [member](FlightMetrics& m, double value) { m.*member = value != 0.0; });
  }
  template <class Integer>
  MetricDescription& count(std::string key, std::string label, Integer FlightMetrics::*member) {
    return add(
        std::move(key), std::move(label), "", MetricKind::count, 0,
        [member](const FlightMetrics& m) { return static_cast<double>(m.*member); },
        [member](FlightMetrics& m, double value) { m.*member = static_cast<Integer>(value); });
  }
  MetricDescription& real(std::string key, std::string label, std::string unit, int decimals,
                          double FlightMetrics::*member) {
    return add(
        std::move(key), std::move(label), std::move(unit), MetricKind::real, decimals,
        [member](const FlightMetrics& m) { return m.*member; },
        [member](FlightMetrics& m, double value) { m.*member = value; });
  }
  /// The four entries of a Percentiles member: KEY.median, KEY.p90, KEY.p99, KEY.max.
  void percentiles(const std::string& key, const std::string& label, const std::string& unit,
                   int decimals, Percentiles FlightMetrics::*member,
                   MetricControllers controllers) {
    const std::pair<const char*, double Percentiles::*> parts[] = {{"median", &Percentiles::median},
                                                                   {"p90", &Percentiles::p90},
                                                                   {"p99", &Percentiles::p99},
                                                                   {"max", &Percentiles::max}};
    for (const auto& [name, part] : parts) {
      add(
          key + "." + name, label + " " + name, unit, MetricKind::real, decimals,
          [member, part = part](const FlightMetrics& m) { return (m.*member).*part; },
          [member, part = part](FlightMetrics& m, double value) { (m.*member).*part = value; })
          .controllers = controllers;
    }
  }
};

std::vector<MetricDescription> describe() {
  constexpr MetricControllers cmpcc = MetricControllers::cmpcc_only;
  Builder b;
  b.group = MetricGroup::outcome;
  b.flag("completed", "completed", &FlightMetrics::completed);
  b.flag("reached_end", "reached the end", &FlightMetrics::reached_end);
  b.real("flight_time_s", "flight time", "s", 2, &FlightMetrics::flight_time_s);
  b.real("reference_duration_s", "reference duration", "s", 2,
         &FlightMetrics::reference_duration_s);

  b.group = MetricGroup::tracking;
  b.real("rms_tracking_error_m", "rms tracking error", "m", 3,
         &FlightMetrics::rms_tracking_error_m);
  b.real("max_tracking_error_m", "max tracking error", "m", 3, &FlightMetrics::max_tracking_error_m)
      .study = StudyStatistic::high_tail;
  b.real("final_time_lag_s", "final time lag", "s", 2, &FlightMetrics::final_time_lag_s);
  b.real("max_time_lag_s", "max time lag", "s", 2, &FlightMetrics::max_time_lag_s).study =
      StudyStatistic::high_tail;

  b.group = MetricGroup::safety;
  b.real("min_clearance_m", "min clearance", "m", 3, &FlightMetrics::min_clearance_m).study =
      StudyStatistic::low_tail;
  b.count("corridor_exits", "corridor exits", &FlightMetrics::corridor_exits).study =
      StudyStatistic::total;
  b.real("time_outside_s", "time outside", "s", 2, &FlightMetrics::time_outside_s);
  b.count("collisions", "collisions", &FlightMetrics::collisions).study = StudyStatistic::total;
  b.real("min_obstacle_distance_m", "min obstacle distance", "m", 3,
         &FlightMetrics::min_obstacle_distance_m)
      .needs_obstacles = true;
  b.real("time_in_contact_s", "time in contact", "s", 2, &FlightMetrics::time_in_contact_s);
  b.real("max_tube_slack_m", "max tube slack", "m", 4, &FlightMetrics::max_tube_slack_m)
      .controllers = cmpcc;

  b.group = MetricGroup::motion;
  b.real("max_speed_mps", "max speed", "m/s", 2, &FlightMetrics::max_speed_mps);
  b.real("max_acceleration_mps2", "max acceleration", "m/s^2", 2,
         &FlightMetrics::max_acceleration_mps2);

  b.group = MetricGroup::controller;
  b.count("planner_steps", "planner steps", &FlightMetrics::planner_steps).controllers = cmpcc;
  b.real("mean_iterations", "mean iterations", "", 2, &FlightMetrics::mean_iterations).controllers =
      cmpcc;
  for (const auto& [key, label, member, study] :
       {std::make_tuple("fallbacks", "fallbacks", &FlightMetrics::fallbacks, StudyStatistic::total),
        std::make_tuple("resets", "resets", &FlightMetrics::resets, StudyStatistic::total),
        std::make_tuple("stops", "stops", &FlightMetrics::stops, StudyStatistic::total),
        std::make_tuple("failed_solves", "failed solves", &FlightMetrics::failed_solves,
                        StudyStatistic::none),
        std::make_tuple("cold_retries", "cold retries", &FlightMetrics::cold_retries,
                        StudyStatistic::none),
        std::make_tuple("rejected_estimates", "rejected estimates",
                        &FlightMetrics::rejected_estimates, StudyStatistic::none),
        std::make_tuple("faulted_odometry_steps", "faulted odometry steps",
                        &FlightMetrics::faulted_odometry_steps, StudyStatistic::none),
        std::make_tuple("skipped_planner_steps", "skipped planner steps",
                        &FlightMetrics::skipped_planner_steps, StudyStatistic::none)}) {
    MetricDescription& metric = b.count(key, label, member);
    metric.controllers = cmpcc;
    metric.study = study;
  }

  b.group = MetricGroup::timing;
  b.percentiles("solve_us", "solve", "us", 1, &FlightMetrics::solve_us, cmpcc);
  b.percentiles("step_us", "step", "us", 1, &FlightMetrics::step_us, cmpcc);
  b.percentiles("step_cpu_us", "step CPU", "us", 1, &FlightMetrics::step_cpu_us, cmpcc);
  b.real("wall_time_s", "wall time", "s", 2, &FlightMetrics::wall_time_s);
  b.real("real_time_factor", "real-time factor", "", 1, &FlightMetrics::real_time_factor);

  b.group = MetricGroup::long_flight;
  b.percentiles("first_minute.solve_us", "1st minute solve", "us", 1,
                &FlightMetrics::first_minute_solve_us, cmpcc);
  b.percentiles("last_minute.solve_us", "last minute solve", "us", 1,
                &FlightMetrics::last_minute_solve_us, cmpcc);
  b.percentiles("first_minute.iterations", "1st minute iterations", "", 0,
                &FlightMetrics::first_minute_iterations, cmpcc);
  b.percentiles("last_minute.iterations", "last minute iterations", "", 0,
                &FlightMetrics::last_minute_iterations, cmpcc);
  b.real("first_minute.mean_iterations", "1st minute mean iterations", "", 2,
         &FlightMetrics::first_minute_mean_iterations)
      .controllers = cmpcc;
  b.real("last_minute.mean_iterations", "last minute mean iterations", "", 2,
         &FlightMetrics::last_minute_mean_iterations)
      .controllers = cmpcc;

  for (std::size_t i = 0; i < b.metrics.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (b.metrics[i].key == b.metrics[j].key)
        throw std::logic_error("flight metric " + b.metrics[i].key + " is described twice");
    }
    if (i > 0 && b.metrics[i].group < b.metrics[i - 1].group)
      throw std::logic_error("flight metric " + b.metrics[i].key + " is out of its group's order");
  }
  return b.metrics;
}

}  // namespace

const std::vector<MetricDescription>& flightMetricDescription() {
  static const std::vector<MetricDescription> description = describe();
  return description;
}

const MetricDescription* findMetric(const std::string& key) {
  for (const MetricDescription& metric : flightMetricDescription()) {
    if (metric.key == key) return &metric;
  }
  return nullptr;
}

bool hasMetric(const MetricDescription& metric, const FlightMetrics& metrics) {
  if (metric.needs_obstacles && !metrics.has_obstacles) return false;
  return metric.group != MetricGroup::long_flight || metrics.has_minutes;
}

bool controllerHasMetric(const MetricDescription& metric, ControllerKind controller) {
  return metric.controllers == MetricControllers::both || controller == ControllerKind::cmpcc;
}

const char* toString(MetricGroup group) {
  switch (group) {
    case MetricGroup::outcome:
      return "outcome";
    case MetricGroup::tracking:
      return "tracking";
    case MetricGroup::safety:
      return "safety";
    case MetricGroup::motion:
      return "motion";
    case MetricGroup::controller:
      return "controller";
    case MetricGroup::timing:
      return "timing (wall clock)";
    case MetricGroup::long_flight:
      return "first and last minute (flights of 2 minutes or more)";
  }
  return "?";
}

const char* toString(MetricKind kind) {
  switch (kind) {
    case MetricKind::flag:
      return "flag";
    case MetricKind::count:
      return "count";
    case MetricKind::real:
      return "real";
  }
  return "?";
}

const char* toString(StudyStatistic statistic) {
  switch (statistic) {
    case StudyStatistic::none:
      return "none";
    case StudyStatistic::high_tail:
      return "high_tail";
    case StudyStatistic::low_tail:
      return "low_tail";
    case StudyStatistic::total:
      return "total";
  }
  return "?";
}

std::string labelWithUnit(const MetricDescription& metric) {
  return metric.unit.empty() ? metric.label : metric.label + " (" + metric.unit + ")";
}

std::string formatMetric(const MetricDescription& metric, double value) {
  switch (metric.kind) {
    case MetricKind::flag:
      return value != 0.0 ? "yes" : "no";
    case MetricKind::count: {
      char text[32];
      std::snprintf(text, sizeof text, "%.0f", value);
      return text;
    }
    case MetricKind::real:
      break;
  }
  if (!std::isfinite(value)) return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
  const int length = std::snprintf(nullptr, 0, "%.*f", metric.decimals, value);
  std::string out(static_cast<std::size_t>(length) + 1, '\0');
  std::snprintf(out.data(), out.size(), "%.*f", metric.decimals, value);
  out.pop_back();
  // A negative value that rounds to zero shows as zero, not "-0.00".
  if (out.front() == '-' && out.find_first_not_of("-0.") == std::string::npos) out.erase(0, 1);
  return out;
}

}  // namespace cmpcc::sim
