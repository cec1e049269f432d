// Shrinking the report data to its size budget: what decimation must keep, and the rounding.

#include "cmpcc/report/report_data.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "report/run_fixture.hpp"

namespace cmpcc::report {
namespace {

using nlohmann::json;

// A long series (n samples at 1 ms) with one short corridor exit on samples [4001, 4004), deepest
// at 4002, and single-sample peaks of error and solve time, none of them on a stride of 10.
json longSeries(std::size_t n) {
  json s = testing::seriesOf(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool out = i >= 4001 && i < 4004;
    s["time"][i] = static_cast<double>(i) / 1000.0;
    s["outside"][i] = out ? 1 : 0;
    s["clearance"][i] = out ? -0.01 : 0.3;
    s["tracking_error"][i] = 0.05;
  }
  s["tracking_error"][7777] = 0.9;
  s["clearance"][4002] = -0.2;
  s["solve_us"] = json::array();
  for (std::size_t i = 0; i < n; ++i) s["solve_us"].push_back(i == 5555 ? 4000.0 : 500.0);
  return s;
}

std::vector<double> column(const json& values) { return values.get<std::vector<double>>(); }

TEST(ShrinkReportData, KeepsShortSeriesAsTheyAre) {
  const json data = testing::reportDataOf(20);
  const json out = shrinkReportData(data, ReportLimits{});
  EXPECT_EQ(out["controllers"], data["controllers"]);
  EXPECT_EQ(out["reference"], data["reference"]);
}

TEST(ShrinkReportData, StridesLongSeriesButKeepsExitsAndExtremes) {
  json data = testing::reportDataOf(20);
  const std::size_t n = 10000;
  data["controllers"]["cmpcc"]["series"] = longSeries(n);
  ReportLimits limits;
  limits.max_series_samples = 1000;
  validateReportData(data, "mem");
  const json series = shrinkReportData(data, limits)["controllers"]["cmpcc"]["series"];

  const std::vector<double> time = column(series["time"]);
  // 1000 strided samples, the last one, 2 + 2 around the exit, and the three extremes.
  EXPECT_LE(time.size(), 1000u + 1u + 4u + 3u);
  EXPECT_GE(time.size(), 1000u);
  EXPECT_TRUE(std::is_sorted(time.begin(), time.end()));
  EXPECT_EQ(time.front(), 0.0);
  EXPECT_DOUBLE_EQ(time.back(), 9.999);
  for (const auto& [key, values] : series.items()) EXPECT_EQ(values.size(), time.size()) << key;

  // The exit: its first and last outside sample and the inside samples either side.
  const std::vector<double> outside = column(series["outside"]);
  std::vector<double> exit_times;
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (outside[i] == 1.0) exit_times.push_back(time[i]);
  }
  // 4.002 is there as the minimum clearance.
  ASSERT_EQ(exit_times.size(), 3u);
  EXPECT_DOUBLE_EQ(exit_times[0], 4.001);
  EXPECT_DOUBLE_EQ(exit_times[1], 4.002);
  EXPECT_DOUBLE_EQ(exit_times[2], 4.003);
  const auto at = [&](double t) {
    return std::find_if(time.begin(), time.end(), [&](double v) { return std::abs(v - t) < 1e-9; });
  };
  EXPECT_NE(at(4.000), time.end());
  EXPECT_NE(at(4.004), time.end());

  // Plots and summary.json agree on the extremes.
  const std::vector<double> error = column(series["tracking_error"]);
  const std::vector<double> clearance = column(series["clearance"]);
  const std::vector<double> solve = column(series["solve_us"]);
  EXPECT_EQ(*std::max_element(error.begin(), error.end()), 0.9);
  EXPECT_EQ(*std::min_element(clearance.begin(), clearance.end()), -0.2);
  EXPECT_EQ(*std::max_element(solve.begin(), solve.end()), 4000.0);
}

TEST(ShrinkReportData, StridesPlansToTheNumberBudget) {
  json data = testing::reportDataOf(20);
  json plans = {{"time", json::array()}, {"horizon", json::array()}, {"tubes", json::array()}};
  const std::size_t count = 500;
  for (std::size_t i = 0; i < count; ++i) {
    plans["time"].push_back(0.1 * static_cast<double>(i));
    plans["horizon"].push_back(json(std::vector<double>(63, 1.0)));  // 21 stages
    plans["tubes"].push_back(
        json(std::vector<json>(20, json(std::vector<double>(18, 2.0)))));  // 20 hexagons
  }
  data["controllers"]["cmpcc"]["plans"] = plans;
  validateReportData(data, "mem");
  ReportLimits limits;
  limits.max_plan_numbers = 40000;  // each plan is 63 + 360 = 423 numbers: 211500 in all
  const json out = shrinkReportData(data, limits)["controllers"]["cmpcc"]["plans"];
  const std::size_t stride = (211500 + 40000 - 1) / 40000;  // 6
  EXPECT_EQ(out["time"].size(), (count + stride - 1) / stride);
  EXPECT_EQ(out["horizon"].size(), out["time"].size());
  EXPECT_EQ(out["tubes"].size(), out["time"].size());
  EXPECT_LE(out["time"].size() * 423, limits.max_plan_numbers);
  EXPECT_EQ(out["time"][0].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(out["time"][1].get<double>(), 0.1 * stride);
}

TEST(ShrinkReportData, StridesReferenceAndKeepsItsEnd) {
  json data = testing::reportDataOf(20);
  json& ref = data["reference"];
  for (const char* key : {"t", "x", "y", "z"}) ref[key] = json::array();
  for (int i = 0; i <= 4999; ++i) {
    ref["t"].push_back(0.01 * i);
    for (const char* key : {"x", "y", "z"}) ref[key].push_back(1.0);
  }
  ReportLimits limits;
  limits.max_reference_samples = 1000;
  const json out = shrinkReportData(data, limits)["reference"];
  EXPECT_EQ(out["t"].size(), 1001u);  // every 5th of 5000, plus the last
  EXPECT_DOUBLE_EQ(out["t"].back().get<double>(), 49.99);
}

TEST(ShrinkReportData, RoundsFloatsToSignificantDigitsAndLeavesIntegers) {
  json data = testing::reportDataOf(20);
  json& x = data["controllers"]["cmpcc"]["series"]["x"];
  x[1] = 0.123456789;
  x[2] = 123456.789;
  x[3] = -2.5e-7 - 1.23456789e-13;
  x[4] = 1.0 / 3.0;
  data["controllers"]["cmpcc"]["series"]["iterations"] = json(std::vector<int>(20, 7));
  const json out = shrinkReportData(data, ReportLimits{})["controllers"]["cmpcc"]["series"];
  EXPECT_EQ(out["x"][1].get<double>(), 0.123457);
  EXPECT_EQ(out["x"][2].get<double>(), 123457.0);
  EXPECT_EQ(out["x"][3].get<double>(), -2.5e-7);
  EXPECT_EQ(out["x"][4].get<double>(), 0.333333);
  EXPECT_EQ(out["x"][1].dump(), "0.123457");  // the short form is what makes the file small
  EXPECT_TRUE(out["iterations"][0].is_number_integer());
}

TEST(ReportLimits, RejectsUnusableLimits) {
  ReportLimits limits;
  limits.significant_digits = 0;
  EXPECT_THROW(limits.validate(), std::invalid_argument);
  limits = ReportLimits{};
  limits.max_series_samples = 1;
  EXPECT_THROW(limits.validate(), std::invalid_argument);
  limits = ReportLimits{};
  limits.max_plan_numbers = 0;
  EXPECT_THROW(shrinkReportData(testing::reportDataOf(5), limits), std::invalid_argument);
  EXPECT_NO_THROW(ReportLimits{}.validate());
}

// The `metrics` description the page builds its table from: accepted as the run layer writes it,
// refused with the entry and the field when one is malformed.
TEST(ValidateReportData, MetricDescriptionIsCheckedEntryByEntry) {
  json data = testing::reportDataOf(20);
  const json metric = {{"key", "solve_us.p99"}, {"label", "solve p99"},     {"unit", "us"},
                       {"group", "timing"},     {"controllers", {"cmpcc"}}, {"kind", "real"},
                       {"decimals", 1}};
  data["metrics"] = {metric, metric};
  EXPECT_NO_THROW(validateReportData(data, "report_data.json"));
  const auto message = [&data]() -> std::string {
    try {
      validateReportData(data, "report_data.json");
    } catch (const std::exception& error) {
      return error.what();
    }
    return "";
  };
  data["metrics"][1]["decimals"] = -1;
  EXPECT_NE(message().find("metrics[1].decimals"), std::string::npos) << message();
  data["metrics"][1]["decimals"] = 1;
  data["metrics"][1]["controllers"] = "cmpcc";
  EXPECT_NE(message().find("metrics[1].controllers"), std::string::npos) << message();
  data["metrics"][1].erase("controllers");
  EXPECT_NE(message().find("missing"), std::string::npos) << message();
  data["metrics"] = json::object();
  EXPECT_NE(message().find("report_data.json"), std::string::npos) << message();
}

}  // namespace
}  // namespace cmpcc::report
