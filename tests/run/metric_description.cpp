// The one description of the flight metrics (sim::flightMetricDescription) and every consumer of
// it: summary.json (metricsToJson), the CLI's table (metricsTable), report_data.json's
// `metrics` and the Monte Carlo summary and report. Each consumer lists exactly the described
// metrics: none more, none fewer.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cmpcc/run/metrics_table.hpp"
#include "cmpcc/run/monte_carlo.hpp"
#include "cmpcc/run/monte_carlo_draw.hpp"
#include "cmpcc/run/run_output.hpp"
#include "cmpcc/run/run_record.hpp"
#include "cmpcc/run/study_report.hpp"
#include "cmpcc/run/study_summary.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/sim/metric_description.hpp"

namespace cmpcc::run {
namespace {

using sim::MetricDescription;

const std::vector<MetricDescription>& description() { return sim::flightMetricDescription(); }

// Every scalar of a JSON object under its dotted path.
void flatten(const nlohmann::json& json, const std::string& prefix,
             std::vector<std::pair<std::string, nlohmann::json>>& out) {
  for (const auto& [key, value] : json.items()) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    if (value.is_object()) {
      flatten(value, path, out);
    } else {
      out.emplace_back(path, value);
    }
  }
}

std::set<std::string> describedKeys(bool long_flight) {
  std::set<std::string> keys;
  for (const MetricDescription& metric : description()) {
    if (long_flight || metric.group != sim::MetricGroup::long_flight) keys.insert(metric.key);
  }
  return keys;
}

// Metrics whose every number differs from every other, so that an entry reading the wrong
// member shows as a wrong value.
sim::FlightMetrics distinctMetrics(bool long_flight) {
  sim::FlightMetrics m;
  double next = 1.0;
  const auto real = [&next] { return (next += 1.0) + 0.125; };
  const auto count = [&next] { return static_cast<long>(next += 1.0); };
  const auto percentiles = [&] { return sim::Percentiles{real(), real(), real(), real()}; };
  m.completed = true;
  m.reached_end = false;
  m.flight_time_s = real();
  m.reference_duration_s = real();
  m.rms_tracking_error_m = real();
  m.max_tracking_error_m = real();
  m.final_time_lag_s = real();
  m.max_time_lag_s = real();
  m.min_clearance_m = -real();
  m.corridor_exits = static_cast<int>(count());
  m.time_outside_s = real();
  m.has_obstacles = true;
  m.collisions = static_cast<int>(count());
  m.min_obstacle_distance_m = -real();
  m.time_in_contact_s = real();
  m.max_speed_mps = real();
  m.max_acceleration_mps2 = real();
  m.solve_us = percentiles();
  m.step_us = percentiles();
  m.step_cpu_us = percentiles();
  m.mean_iterations = real();
  m.planner_steps = count();
  m.fallbacks = count();
  m.resets = count();
  m.stops = count();
  m.failed_solves = count();
  m.cold_retries = count();
  m.rejected_estimates = count();
  m.faulted_odometry_steps = count();
  m.skipped_planner_steps = count();
  m.has_minutes = long_flight;
  m.first_minute_solve_us = percentiles();
  m.last_minute_solve_us = percentiles();
  m.first_minute_iterations = percentiles();
  m.last_minute_iterations = percentiles();
  m.first_minute_mean_iterations = real();
  m.last_minute_mean_iterations = real();
  m.max_tube_slack_m = real();
  m.wall_time_s = real();
  m.real_time_factor = real();
  return m;
}

// The figures of FlightMetrics (every member but has_minutes and has_obstacles, a Percentiles
// counting four): 2 flags, 11 outcome, tracking, safety and motion numbers, 3 collision figures,
// 3 Percentiles of the steps, 10
// controller numbers, 4 Percentiles and 2 means of the minutes, tube slack, wall time and
// real-time factor. Counted by hand from flight_metrics.hpp: a new member needs its description
// line and one more here.
constexpr std::size_t kFlightMetricsFigures = 2 + 11 + 3 + 3 * 4 + 10 + 4 * 4 + 2 + 3;

TEST(MetricDescription, KeysUniqueLabelledGroupedAndEveryFigureDescribedOnce) {
  std::set<std::string> keys;
  std::set<std::string> labels;
  for (std::size_t i = 0; i < description().size(); ++i) {
    const MetricDescription& metric = description()[i];
    EXPECT_TRUE(keys.insert(metric.key).second) << metric.key << " described twice";
    EXPECT_TRUE(labels.insert(metric.label).second) << metric.label << " labels two metrics";
    EXPECT_FALSE(metric.label.empty()) << metric.key;
    EXPECT_TRUE(metric.value) << metric.key;
    EXPECT_GE(metric.decimals, 0) << metric.key;
    EXPECT_LE(metric.decimals, 6) << metric.key;
    if (i > 0) {
      EXPECT_GE(metric.group, description()[i - 1].group) << metric.key;
    }
    if (metric.study == sim::StudyStatistic::total) {
      EXPECT_EQ(metric.kind, sim::MetricKind::count) << metric.key;
    }
    EXPECT_EQ(sim::findMetric(metric.key), &metric);
  }
  EXPECT_EQ(sim::findMetric("no_such_metric"), nullptr);
  // Each figure of FlightMetrics is read by exactly one entry: the distinct values all appear.
  const sim::FlightMetrics m = distinctMetrics(true);
  std::multiset<double> values;
  for (const MetricDescription& metric : description()) {
    if (metric.kind != sim::MetricKind::flag) values.insert(metric.value(m));
  }
  EXPECT_EQ(description().size(), kFlightMetricsFigures);
  EXPECT_EQ(std::set<double>(values.begin(), values.end()).size(), values.size())
      << "two entries read the same member";
}

TEST(MetricDescription, SetWritesTheMemberValueReads) {
  // Every figure distinct: an entry whose set wrote another member, or none, would leave a
  // figure of the copy at its default or give two of them the same value.
  for (const bool long_flight : {false, true}) {
    const sim::FlightMetrics m = distinctMetrics(long_flight);
    sim::FlightMetrics copy;
    for (const MetricDescription& metric : description()) metric.set(copy, metric.value(m));
    for (const MetricDescription& metric : description()) {
      EXPECT_EQ(metric.value(copy), metric.value(m)) << metric.key;
    }
  }
  // A flag from 0 and 1.
  sim::FlightMetrics flags;
  sim::findMetric("completed")->set(flags, 1.0);
  EXPECT_TRUE(flags.completed);
  sim::findMetric("completed")->set(flags, 0.0);
  EXPECT_FALSE(flags.completed);
}

TEST(MetricDescription, SummaryJsonHasExactlyTheDescribedKeysWithTheirTypes) {
  for (const bool long_flight : {false, true}) {
    const sim::FlightMetrics m = distinctMetrics(long_flight);
    std::vector<std::pair<std::string, nlohmann::json>> flat;
    flatten(metricsToJson(m), "", flat);
    std::set<std::string> keys;
    for (const auto& [key, value] : flat) {
      keys.insert(key);
      const MetricDescription* metric = sim::findMetric(key);
      ASSERT_NE(metric, nullptr) << "summary.json has " << key << ", which is not described";
      switch (metric->kind) {
        case sim::MetricKind::flag:
          EXPECT_TRUE(value.is_boolean()) << key;
          break;
        case sim::MetricKind::count:
          EXPECT_TRUE(value.is_number_integer()) << key;
          break;
        case sim::MetricKind::real:
          EXPECT_TRUE(value.is_number_float()) << key;
          break;
      }
      EXPECT_EQ(value.is_boolean() ? (value.get<bool>() ? 1.0 : 0.0) : value.get<double>(),
                metric->value(m))
          << key;
    }
    EXPECT_EQ(keys, describedKeys(long_flight)) << "long flight " << long_flight;
  }
  // The keys summary.json has always had (docs/run-output.md), written out rather than taken
  // from the description: a line dropped from the description drops no key unnoticed.
  const std::set<std::string> documented = {"completed",
                                            "reached_end",
                                            "flight_time_s",
                                            "reference_duration_s",
                                            "rms_tracking_error_m",
                                            "max_tracking_error_m",
                                            "final_time_lag_s",
                                            "max_time_lag_s",
                                            "min_clearance_m",
                                            "corridor_exits",
                                            "time_outside_s",
                                            "collisions",
                                            "min_obstacle_distance_m",
                                            "time_in_contact_s",
                                            "max_speed_mps",
                                            "max_acceleration_mps2",
                                            "solve_us",
                                            "step_us",
                                            "step_cpu_us",
                                            "mean_iterations",
                                            "planner_steps",
                                            "fallbacks",
                                            "resets",
                                            "stops",
                                            "failed_solves",
                                            "cold_retries",
                                            "rejected_estimates",
                                            "faulted_odometry_steps",
                                            "skipped_planner_steps",
                                            "max_tube_slack_m",
                                            "wall_time_s",
                                            "real_time_factor",
                                            "first_minute",
                                            "last_minute"};
  std::set<std::string> top_level;
  const nlohmann::json long_flight = metricsToJson(distinctMetrics(true));
  for (const auto& [key, value] : long_flight.items()) top_level.insert(key);
  EXPECT_EQ(top_level, documented);
  // Spot checks against the members themselves (not through the description).
  const sim::FlightMetrics m = distinctMetrics(true);
  const nlohmann::json json = metricsToJson(m);
  EXPECT_EQ(json["solve_us"]["p99"].get<double>(), m.solve_us.p99);
  EXPECT_EQ(json["step_cpu_us"]["max"].get<double>(), m.step_cpu_us.max);
  EXPECT_EQ(json["last_minute"]["iterations"]["p90"].get<double>(), m.last_minute_iterations.p90);
  EXPECT_EQ(json["corridor_exits"].get<long>(), m.corridor_exits);
  EXPECT_EQ(json["min_clearance_m"].get<double>(), m.min_clearance_m);
  EXPECT_EQ(json["reached_end"].get<bool>(), false);
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream stream(text);
  std::string line;
  while (std::getline(stream, line)) out.push_back(line);
  return out;
}

TEST(MetricDescription, CliTableHasOneRowPerDescribedMetricAndADashWhereTheBaselineHasNone) {
  for (const bool long_flight : {false, true}) {
    RunResult result;
    result.flights.resize(2);
    result.flights[0].log.controller = sim::ControllerKind::cmpcc;
    result.flights[0].metrics = distinctMetrics(long_flight);
    result.flights[1].log.controller = sim::ControllerKind::tracking;
    result.flights[1].metrics = distinctMetrics(long_flight);
    const std::vector<std::string> table = lines(metricsTable(result));
    ASSERT_FALSE(table.empty());
    EXPECT_EQ(table[0].rfind("metric", 0), 0u);
    std::vector<std::string> rows;
    for (std::size_t i = 1; i < table.size(); ++i) {
      if (table[i].front() != '[') rows.push_back(table[i]);
    }
    std::vector<const MetricDescription*> expected;
    for (const MetricDescription& metric : description()) {
      if (long_flight || metric.group != sim::MetricGroup::long_flight) expected.push_back(&metric);
    }
    ASSERT_EQ(rows.size(), expected.size()) << "long flight " << long_flight;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const MetricDescription& metric = *expected[i];
      std::istringstream cells(rows[i].substr(34));
      std::string cmpcc_cell, tracking_cell;
      cells >> cmpcc_cell >> tracking_cell;
      EXPECT_EQ(rows[i].substr(0, sim::labelWithUnit(metric).size()), sim::labelWithUnit(metric));
      EXPECT_EQ(cmpcc_cell, sim::formatMetric(metric, metric.value(result.flights[0].metrics)));
      const bool baseline_has = metric.controllers == sim::MetricControllers::both;
      EXPECT_EQ(tracking_cell == "-", !baseline_has) << metric.key;
    }
  }
  // The baseline's solve times are what the issue named: no figure, not 0.0.
  EXPECT_EQ(sim::findMetric("solve_us.median")->controllers, sim::MetricControllers::cmpcc_only);
}

TEST(MetricDescription, FormatRoundsToTheDecimalsWithoutNegativeZero) {
  const MetricDescription& clearance = *sim::findMetric("min_clearance_m");
  EXPECT_EQ(sim::formatMetric(clearance, -0.0004), "0.000");
  EXPECT_EQ(sim::formatMetric(clearance, -0.0006), "-0.001");
  EXPECT_EQ(sim::formatMetric(clearance, 1e300).size(), 305u);
  EXPECT_EQ(sim::formatMetric(*sim::findMetric("completed"), 1.0), "yes");
  EXPECT_EQ(sim::formatMetric(*sim::findMetric("corridor_exits"), 3.0), "3");
  EXPECT_EQ(sim::labelWithUnit(*sim::findMetric("solve_us.p99")), "solve p99 (us)");
  EXPECT_EQ(sim::labelWithUnit(*sim::findMetric("completed")), "completed");
}

TEST(MetricDescription, ReportDataCarriesTheDescription) {
  const nlohmann::json json = metricDescriptionJson();
  ASSERT_EQ(json.size(), description().size());
  for (std::size_t i = 0; i < json.size(); ++i) {
    const MetricDescription& metric = description()[i];
    EXPECT_EQ(json[i]["key"], metric.key);
    EXPECT_EQ(json[i]["label"], metric.label);
    EXPECT_EQ(json[i]["unit"], metric.unit);
    EXPECT_EQ(json[i]["group"], sim::toString(metric.group));
    EXPECT_EQ(json[i]["kind"], sim::toString(metric.kind));
    EXPECT_EQ(json[i]["decimals"], metric.decimals);
    const nlohmann::json both = {"cmpcc", "tracking"};
    const nlohmann::json cmpcc = {"cmpcc"};
    EXPECT_EQ(json[i]["controllers"],
              metric.controllers == sim::MetricControllers::both ? both : cmpcc);
  }
}

TEST(MetricDescription, StudySummaryAndReportListExactlyTheMetricsTheDescriptionAggregates) {
  StudyResult result;
  result.spec.scenario_argument = "figure-eight-calm";
  result.spec.scenario_name = scenario::builtinScenario("figure-eight-calm").name;
  result.spec.seed = 3;
  result.spec.runs = 3;
  result.spec.ranges = scenario::builtinScenario("figure-eight-calm").montecarlo;
  for (std::uint64_t i = 0; i < result.spec.runs; ++i) {
    sim::FlightMetrics m = distinctMetrics(false);
    m.min_clearance_m = 0.1 * static_cast<double>(i) - 0.05;
    m.completed = i > 0;
    RunRecord run;
    run.index = i;
    run.draw = recordedDraw(studyDraw(result.spec, i, 20.0));
    run.replay = result.spec.replayCommand(i);
    run.controllers[0].metrics = m;
    run.controllers[1].metrics = m;
    result.runs.push_back(run);
  }
  result.complete = true;
  const nlohmann::json summary = studySummary(result);
  std::set<std::string> aggregated;
  for (const MetricDescription& metric : description()) {
    if (metric.study != sim::StudyStatistic::none) aggregated.insert(metric.key);
  }
  ASSERT_FALSE(aggregated.empty());
  const std::set<std::string> rates = {"runs",          "successes",       "success_rate",
                                       "wilson_95",     "not_reached_end", "failure_causes",
                                       "collision_free"};
  for (const char* controller : {"cmpcc", "tracking"}) {
    std::set<std::string> keys;
    for (const auto& [key, value] : summary["controllers"][controller].items()) {
      if (!rates.count(key)) keys.insert(key);
    }
    EXPECT_EQ(keys, aggregated) << controller;
  }
  EXPECT_NEAR(summary["controllers"]["cmpcc"]["min_clearance_m"]["min"].get<double>(), -0.05,
              1e-12);
  const std::string html = studyReportHtml(summary, result.runs, studyTiming(result));
  for (const MetricDescription& metric : description()) {
    const std::string row = "<tr><th>" + sim::labelWithUnit(metric) + "</th>";
    EXPECT_EQ(html.find(row) != std::string::npos, aggregated.count(metric.key) == 1) << row;
  }
  // The baseline has no fallbacks: a dash, not "0 in 0 runs".
  const std::size_t fallbacks = html.find("<tr><th>fallbacks</th>");
  ASSERT_NE(fallbacks, std::string::npos);
  EXPECT_NE(html.substr(fallbacks, html.find("</tr>", fallbacks) - fallbacks).find("&ndash;"),
            std::string::npos);
}

}  // namespace
}  // namespace cmpcc::run
