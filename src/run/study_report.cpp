#include "cmpcc/run/study_report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "cmpcc/report/html_escape.hpp"
#include "cmpcc/run/controller_options.hpp"
#include "cmpcc/run/monte_carlo_draw.hpp"
#include "cmpcc/run/run_record.hpp"
#include "cmpcc/run/study_statistics.hpp"
#include "cmpcc/sim/metric_description.hpp"

namespace cmpcc::run {
namespace {

const char* const kControllers[] = {"cmpcc", "tracking"};
const char* const kColours[] = {"#1f6fb4", "#e0751c"};
constexpr int kBins = 5;
constexpr std::size_t kWorstRuns = 10;

std::string fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

std::string number(const nlohmann::json& value, int digits) {
  return value.is_number() ? fixed(value.get<double>(), digits) : std::string("&ndash;");
}

std::string number(double value, int digits) {
  return std::isfinite(value) ? fixed(value, digits) : std::string("&ndash;");
}

std::string percent(double rate) { return fixed(100.0 * rate, 1) + " %"; }

struct Tally {
  std::uint64_t runs = 0;
  std::uint64_t successes = 0;
};

// Grouped bars of the success rate of both controllers per category, with Wilson 95 % whiskers
// and a dashed line at 95 %.
std::string rateChart(const std::string& title, const std::string& axis,
                      const std::vector<std::string>& categories,
                      const std::vector<std::array<Tally, 2>>& tallies) {
  const double width = 640.0;
  const double height = 260.0;
  const double left = 48.0;
  const double right = 12.0;
  const double top = 28.0;
  const double bottom = 58.0;
  const double plot_w = width - left - right;
  const double plot_h = height - top - bottom;
  const auto y = [&](double rate) { return top + plot_h * (1.0 - rate); };
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " + fixed(width, 0) +
                    " " + fixed(height, 0) + "\" width=\"" + fixed(width, 0) + "\" height=\"" +
                    fixed(height, 0) + "\" role=\"img\" aria-label=\"" + report::escapeHtml(title) +
                    "\">";
  svg += "<text x=\"" + fixed(left, 0) + "\" y=\"16\" class=\"title\">" +
         report::escapeHtml(title) + "</text>";
  for (int g = 0; g <= 4; ++g) {
    const double rate = g / 4.0;
    svg += "<line x1=\"" + fixed(left, 1) + "\" x2=\"" + fixed(width - right, 1) + "\" y1=\"" +
           fixed(y(rate), 1) + "\" y2=\"" + fixed(y(rate), 1) + "\" class=\"grid\"/>";
    svg += "<text x=\"" + fixed(left - 6, 1) + "\" y=\"" + fixed(y(rate) + 4, 1) +
           "\" class=\"tick\" text-anchor=\"end\">" + fixed(100 * rate, 0) + "%</text>";
  }
  svg += "<line x1=\"" + fixed(left, 1) + "\" x2=\"" + fixed(width - right, 1) + "\" y1=\"" +
         fixed(y(0.95), 1) + "\" y2=\"" + fixed(y(0.95), 1) + "\" class=\"target\"/>";
  const double group = plot_w / static_cast<double>(std::max<std::size_t>(1, categories.size()));
  const double bar = std::min(40.0, group * 0.35);
  for (std::size_t c = 0; c < categories.size(); ++c) {
    const double centre = left + group * (static_cast<double>(c) + 0.5);
    for (int k = 0; k < 2; ++k) {
      const Tally& tally = tallies[c][k];
      const double x = centre + (k == 0 ? -bar : 0.0);
      if (tally.runs == 0) continue;
      const double rate = static_cast<double>(tally.successes) / static_cast<double>(tally.runs);
      const Interval interval = wilsonInterval(tally.successes, tally.runs);
      svg += "<rect x=\"" + fixed(x, 1) + "\" y=\"" + fixed(y(rate), 1) + "\" width=\"" +
             fixed(bar - 2, 1) + "\" height=\"" + fixed(plot_h * rate, 1) + "\" fill=\"" +
             kColours[k] + "\"><title>" + kControllers[k] + ": " + std::to_string(tally.successes) +
             "/" + std::to_string(tally.runs) + " (" + percent(rate) + ", 95 % " +
             percent(interval.low) + " .. " + percent(interval.high) + ")</title></rect>";
      const double mid = x + (bar - 2) / 2.0;
      svg += "<path d=\"M" + fixed(mid, 1) + " " + fixed(y(interval.low), 1) + "V" +
             fixed(y(interval.high), 1) + "M" + fixed(mid - 4, 1) + " " +
             fixed(y(interval.low), 1) + "h8M" + fixed(mid - 4, 1) + " " +
             fixed(y(interval.high), 1) + "h8\" class=\"whisker\"/>";
    }
    svg += "<text x=\"" + fixed(centre, 1) + "\" y=\"" + fixed(top + plot_h + 16, 1) +
           "\" class=\"tick\" text-anchor=\"middle\">" + report::escapeHtml(categories[c]) +
           "</text>";
    svg += "<text x=\"" + fixed(centre, 1) + "\" y=\"" + fixed(top + plot_h + 30, 1) +
           "\" class=\"count\" text-anchor=\"middle\">n=" + std::to_string(tallies[c][0].runs) +
           "</text>";
  }
  svg += "<text x=\"" + fixed(left + plot_w / 2, 1) + "\" y=\"" + fixed(height - 8, 1) +
         "\" class=\"tick\" text-anchor=\"middle\">" + report::escapeHtml(axis) + "</text>";
  svg += "</svg>";
  return svg;
}

std::string axisLabel(DrawQuantity quantity) {
  const std::string u = unit(quantity);
  return std::string(jsonKey(quantity)) + (u.empty() ? "" : " (" + u + ")");
}

std::string binnedCharts(const nlohmann::json& study, const std::vector<RunRecord>& runs) {
  std::string html;
  const nlohmann::json& ranges = study.at("montecarlo");
  const std::string swept =
      study.at("sweep").is_null() ? "" : study["sweep"].at("quantity").get<std::string>();
  for (const DrawQuantity quantity : drawQuantities()) {
    if (swept == sweepName(quantity)) continue;
    const nlohmann::json& range = ranges.at(rangeName(quantity));
    if (!range.is_array()) continue;
    const double low = range.at(0).get<double>();
    const double high = range.at(1).get<double>();
    if (!(high > low)) continue;
    std::vector<std::array<Tally, 2>> tallies(kBins);
    for (const RunRecord& run : runs) {
      const double value = run.draw.value(quantity);
      const int bin = std::clamp(static_cast<int>(std::floor((value - low) / (high - low) * kBins)),
                                 0, kBins - 1);
      for (int k = 0; k < 2; ++k) {
        ++tallies[bin][k].runs;
        if (run.controllers[k].metrics.completed) ++tallies[bin][k].successes;
      }
    }
    std::vector<std::string> labels;
    const int digits = high - low < 0.1 ? 3 : 2;
    for (int b = 0; b < kBins; ++b) {
      labels.push_back(fixed(low + (high - low) * b / kBins, digits) + "\xe2\x80\x93" +
                       fixed(low + (high - low) * (b + 1) / kBins, digits));
    }
    html +=
        "<figure>" +
        rateChart("success rate by " + axisLabel(quantity), axisLabel(quantity), labels, tallies) +
        "</figure>\n";
  }
  return html;
}

std::string summaryTable(const nlohmann::json& summary, const nlohmann::json& timing) {
  const nlohmann::json& c = summary.at("controllers");
  std::string html = "<table><tr><th></th><th>CMPCC</th><th>tracking baseline</th></tr>\n";
  const auto row = [&](const std::string& label, const auto& cell) {
    html += "<tr><th>" + label + "</th><td>" + cell(c.at("cmpcc"), "cmpcc") + "</td><td>" +
            cell(c.at("tracking"), "tracking") + "</td></tr>\n";
  };
  // "k / n = r %" of a rate, and its Wilson interval.
  const auto rateText = [](const nlohmann::json& rate) {
    return std::to_string(rate.at("successes").get<std::uint64_t>()) + " / " +
           std::to_string(rate.at("runs").get<std::uint64_t>()) + " = " +
           (rate.at("success_rate").is_number() ? percent(rate["success_rate"].get<double>())
                                                : std::string("&ndash;"));
  };
  const auto intervalText = [](const nlohmann::json& rate) {
    return percent(rate.at("wilson_95").at(0).get<double>()) + " .. " +
           percent(rate.at("wilson_95").at(1).get<double>());
  };
  row("success rate", [&](const nlohmann::json& s, const char*) { return rateText(s); });
  row("95 % Wilson interval",
      [&](const nlohmann::json& s, const char*) { return intervalText(s); });
  if (c.at("cmpcc").contains("collision_free")) {
    row("collision-free rate (95 % Wilson)", [&](const nlohmann::json& s, const char*) {
      const nlohmann::json& free = s.at("collision_free");
      return rateText(free) + " (" + intervalText(free) + ")";
    });
  }
  // The per-run metrics a study summarises, as the description labels and rounds them; "-" for
  // a controller without the figure (the baseline's fallbacks).
  for (const sim::MetricDescription& metric : sim::flightMetricDescription()) {
    if (metric.study == sim::StudyStatistic::none || !c.at("cmpcc").contains(metric.key)) continue;
    row(report::escapeHtml(sim::labelWithUnit(metric)), [&metric](const nlohmann::json& s,
                                                                  const char* name) {
      const sim::ControllerKind kind =
          std::string(name) == "cmpcc" ? sim::ControllerKind::cmpcc : sim::ControllerKind::tracking;
      if (!sim::controllerHasMetric(metric, kind)) return std::string("&ndash;");
      const nlohmann::json& d = s.at(metric.key);
      if (metric.study == sim::StudyStatistic::total) {
        return std::to_string(d.at("total").get<long>()) + " in " +
               std::to_string(d.at("runs").get<std::uint64_t>()) + " runs";
      }
      const char* const high_keys[] = {"p50", "p90", "p99", "max"};
      const char* const low_keys[] = {"p50", "p10", "p1", "min"};
      std::string cell;
      for (const char* part :
           metric.study == sim::StudyStatistic::low_tail ? low_keys : high_keys) {
        cell += (cell.empty() ? "" : ", ") + std::string(part) + " " +
                number(d.at(part), metric.decimals);
      }
      return cell;
    });
  }
  row("end not reached (timeout)", [](const nlohmann::json& s, const char*) {
    return std::to_string(s.at("not_reached_end").get<std::uint64_t>());
  });
  row("failed runs by cause (docs/decisions.md, \"Failure causes\")", [](const nlohmann::json& s,
                                                                         const char*) {
    const auto found = s.find("failure_causes");
    if (found == s.end()) return std::string("&ndash;");
    std::string cell;
    for (const auto& [cause, count] : found->items()) {
      cell += (cell.empty() ? "" : ", ") + cause + " " + std::to_string(count.get<std::uint64_t>());
    }
    return cell;
  });
  row("solve time p50 / p99 / max (us, wall clock)",
      [&timing](const nlohmann::json&, const char* name) {
        const nlohmann::json& t = timing.at("controllers").at(name).at("solve_us");
        return std::string(name) == "tracking"
                   ? std::string("&ndash;")
                   : number(t.at("p50"), 1) + " / " + number(t.at("p99"), 1) + " / " +
                         number(t.at("max"), 1);
      });
  html += "</table>\n";
  return html;
}

std::string sweepSection(const nlohmann::json& sweep) {
  const std::string quantity = sweep.at("quantity").get<std::string>();
  const std::string unit_text = sweep.at("unit").get<std::string>();
  const std::string axis = quantity + (unit_text.empty() ? "" : " (" + unit_text + ")");
  std::vector<std::string> labels;
  std::vector<std::array<Tally, 2>> tallies;
  std::string table =
      "<table><tr><th>" + report::escapeHtml(axis) +
      "</th><th>CMPCC success (95 % interval)</th><th>baseline success (95 % interval)</th></tr>\n";
  for (const nlohmann::json& step : sweep.at("steps")) {
    const double value = step.at("value").get<double>();
    labels.push_back(fixed(value, std::fabs(value) < 0.1 && value != 0.0 ? 3 : 2));
    std::array<Tally, 2> tally;
    table += "<tr><td>" + labels.back() + "</td>";
    for (int k = 0; k < 2; ++k) {
      const nlohmann::json& s = step.at(kControllers[k]);
      tally[k] = {s.at("runs").get<std::uint64_t>(), s.at("successes").get<std::uint64_t>()};
      table += "<td>" + std::to_string(tally[k].successes) + "/" + std::to_string(tally[k].runs) +
               " (" + percent(s.at("wilson_95").at(0).get<double>()) + " .. " +
               percent(s.at("wilson_95").at(1).get<double>()) + ")</td>";
    }
    table += "</tr>\n";
    tallies.push_back(tally);
  }
  table += "</table>\n";
  std::string points = "<ul>";
  for (int k = 0; k < 2; ++k) {
    const nlohmann::json& largest = sweep.at("largest_95").at(kControllers[k]);
    const auto text = [&](const char* key) {
      return largest.at(key).is_null() ? std::string("none (the first step already fails)")
                                       : fixed(largest[key].get<double>(), 3) + " " + unit_text;
    };
    points += std::string("<li><b>") + (k == 0 ? "CMPCC" : "tracking baseline") +
              "</b>: success &ge; 95 % up to " + text("point_estimate") +
              " (point estimate); Wilson lower bound &ge; 95 % up to " + text("lower_bound") +
              "</li>";
  }
  points += "</ul>\n";
  return "<h2>Sweep of " + report::escapeHtml(axis) + "</h2>\n" + points + "<figure>" +
         rateChart("success rate by " + axis, axis, labels, tallies) + "</figure>\n" + table;
}

std::string worstRuns(const std::vector<RunRecord>& runs, sim::ControllerKind controller) {
  std::vector<const RunRecord*> order;
  for (const RunRecord& run : runs) order.push_back(&run);
  std::stable_sort(order.begin(), order.end(), [controller](const auto* a, const auto* b) {
    return a->controller(controller).metrics.min_clearance_m <
           b->controller(controller).metrics.min_clearance_m;
  });
  if (order.size() > kWorstRuns) order.resize(kWorstRuns);
  const auto header = [](const char* key) {
    return "<th>" + report::escapeHtml(sim::labelWithUnit(*sim::findMetric(key))) + "</th>";
  };
  std::string html = "<table class=\"runs\"><tr><th>run</th>" + header("completed") +
                     header("min_clearance_m") + header("max_tracking_error_m") +
                     header("max_time_lag_s") + "<th>draw</th><th>replay</th></tr>\n";
  for (const RunRecord* run : order) {
    const sim::FlightMetrics& m = run->controller(controller).metrics;
    std::string draw;
    for (const DrawQuantity quantity : drawQuantities()) {
      if (!run->draw.isApplied(quantity)) continue;
      draw += (draw.empty() ? "" : ", ") + std::string(sweepName(quantity)) + " " +
              number(run->draw.value(quantity), 3);
    }
    html += "<tr><td>" + std::to_string(run->index) + "</td><td>" +
            (m.completed ? "yes" : "<b>no</b>") + "</td><td>" +
            number(m.min_clearance_m, sim::findMetric("min_clearance_m")->decimals) + "</td><td>" +
            number(m.max_tracking_error_m, sim::findMetric("max_tracking_error_m")->decimals) +
            "</td><td>" + number(m.max_time_lag_s, sim::findMetric("max_time_lag_s")->decimals) +
            "</td><td class=\"draw\">" + draw + "</td><td><code>" +
            report::escapeHtml(run->replay) + "</code></td></tr>\n";
  }
  return html + "</table>\n";
}

}  // namespace

std::string studyReportHtml(const nlohmann::json& summary, const std::vector<RunRecord>& runs,
                            const nlohmann::json& timing) {
  const nlohmann::json& study = summary.at("study");
  const std::string title = "Monte Carlo study: " + study.at("scenario").get<std::string>();
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" +
      report::escapeHtml(title) +
      "</title>\n<style>body{font:14px/1.4 system-ui,sans-serif;margin:24px auto;max-width:1100px;"
      "color:#222;padding:0 12px}table{border-collapse:collapse;margin:8px 0 16px}th,td{border:1px "
      "solid #ccc;padding:3px 8px;text-align:left;vertical-align:top}th{background:#f4f4f4}"
      "code{font-size:12px;word-break:break-all}td.draw{font-size:12px;max-width:260px}"
      "figure{margin:8px 0}svg .title{font-weight:600;font-size:13px}svg .tick{font-size:11px;"
      "fill:#444}svg .count{font-size:10px;fill:#888}svg .grid{stroke:#e4e4e4}svg .target{stroke:"
      "#c00;stroke-dasharray:4 3}svg .whisker{stroke:#222;fill:none}.legend span{display:inline-"
      "block;width:12px;height:12px;margin:0 4px 0 12px;vertical-align:middle}.partial{color:#b00;"
      "font-weight:600}</style></head><body>\n";
  html += "<h1>" + report::escapeHtml(title) + "</h1>\n<p>";
  const std::uint64_t done = summary.at("runs_done").get<std::uint64_t>();
  const std::uint64_t planned = summary.at("runs_planned").get<std::uint64_t>();
  html += "seed " + std::to_string(study.at("seed").get<std::uint64_t>()) + ", " +
          std::to_string(study.at("runs").get<std::uint64_t>()) + " runs per controller" +
          (study.at("sweep").is_null()
               ? std::string()
               : " and sweep step (" +
                     report::escapeHtml(study["sweep"].at("text").get<std::string>()) + ")") +
          "; " + std::to_string(done) + " of " + std::to_string(planned) + " runs done";
  const nlohmann::json& shard = study.at("shard");
  if (shard.at("count").get<std::uint64_t>() > 1) {
    html += " (shard " + std::to_string(shard.at("index").get<std::uint64_t>()) + "/" +
            std::to_string(shard.at("count").get<std::uint64_t>()) + ")";
  }
  html += ". ";
  if (!summary.at("complete").get<bool>()) {
    html += "<span class=\"partial\">Partial result: the study was interrupted.</span> ";
  }
  html += "Success: " + report::escapeHtml(summary.at("success").get<std::string>()) + ". ";
  // A study written before the controller options had none.
  const std::string options = controllerArgumentsText(
      controllerOptionsFromJson(study.value("controller", nlohmann::json::object())));
  if (!options.empty()) {
    html +=
        "CMPCC flew with the controller options <code>" + report::escapeHtml(options) + "</code>. ";
  }
  html += "Wall time " + number(timing.at("wall_time_s"), 1) + " s" +
          (timing.at("merged_shards").get<unsigned>() > 0
               ? " (summed over shards)"
               : ", " + number(timing.at("runs_per_second"), 2) + " runs/s on " +
                     std::to_string(timing.at("jobs").get<unsigned>()) + " threads") +
          ".</p>\n";
  html += "<p class=\"legend\"><span style=\"background:" + std::string(kColours[0]) +
          "\"></span>CMPCC<span style=\"background:" + kColours[1] +
          "\"></span>tracking baseline; whiskers: 95 % Wilson intervals; dashed: 95 %.</p>\n";
  html += "<h2>Summary</h2>\n" + summaryTable(summary, timing);
  if (!summary.at("sweep").is_null()) html += sweepSection(summary["sweep"]);
  html += "<h2>Success rate by drawn magnitude</h2>\n";
  if (!study.at("sweep").is_null()) {
    html += "<p>In a sweep every step repeats the same " +
            std::to_string(study.at("runs").get<std::uint64_t>()) +
            " draws of these quantities (common random numbers): a bin's n counts each draw once "
            "per step.</p>\n";
  }
  const std::string charts = binnedCharts(study, runs);
  html += charts.empty() ? "<p>No range varies.</p>\n" : charts;
  html += "<h2>Worst runs of CMPCC (smallest clearance)</h2>\n" +
          worstRuns(runs, sim::ControllerKind::cmpcc);
  html += "<h2>Worst runs of the baseline (smallest clearance)</h2>\n" +
          worstRuns(runs, sim::ControllerKind::tracking);
  html += "</body></html>\n";
  return html;
}

}  // namespace cmpcc::run
