#include "cmpcc/run/study_files.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "cmpcc/io/atomic_file.hpp"
#include "cmpcc/run/run_output.hpp"
#include "cmpcc/run/study_report.hpp"
#include "cmpcc/run/study_summary.hpp"

namespace cmpcc::run {
namespace {

// Where a line came from, for the errors.
struct Where {
  const std::string& file;
  std::size_t line;
};

[[noreturn]] void fail(const Where& where, const std::string& field, const std::string& what) {
  throw std::invalid_argument(where.file + ": line " + std::to_string(where.line) + ": " +
                              (field.empty() ? "" : field + ": ") + what);
}

std::string got(const nlohmann::json& value) {
  std::string text = value.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return std::string("got ") + value.type_name() + " " + text;
}

nlohmann::json::json_pointer metricPointer(const std::string& key) {
  std::string pointer = "/" + key;
  std::replace(pointer.begin(), pointer.end(), '.', '/');
  return nlohmann::json::json_pointer(pointer);
}

nlohmann::json parseObject(const std::string& text, const Where& where) {
  nlohmann::json value;
  try {
    value = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& error) {
    fail(where, "", std::string("not valid JSON (") + error.what() + ")");
  }
  if (!value.is_object()) fail(where, "", "expected a JSON object, " + got(value));
  return value;
}

const nlohmann::json& member(const nlohmann::json& object, const std::string& key,
                             const std::string& field, const Where& where) {
  const auto found = object.find(key);
  if (found == object.end()) fail(where, field, "missing");
  return *found;
}

std::uint64_t unsignedAt(const nlohmann::json& object, const std::string& key,
                         const std::string& field, const Where& where) {
  const nlohmann::json& value = member(object, key, field, where);
  if (!value.is_number_unsigned())
    fail(where, field, "expected an unsigned integer, " + got(value));
  return value.get<std::uint64_t>();
}

double numberAt(const nlohmann::json& object, const std::string& key, const std::string& field,
                const Where& where) {
  const nlohmann::json& value = member(object, key, field, where);
  if (!value.is_number()) fail(where, field, "expected a number, " + got(value));
  return value.get<double>();
}

Eigen::Vector3d vectorAt(const nlohmann::json& object, const std::string& key,
                         const std::string& field, const Where& where) {
  const nlohmann::json& value = member(object, key, field, where);
  if (!value.is_array() || value.size() != 3 ||
      !std::all_of(value.begin(), value.end(), [](const auto& x) { return x.is_number(); })) {
    fail(where, field, "expected [x, y, z], " + got(value));
  }
  return {value[0].get<double>(), value[1].get<double>(), value[2].get<double>()};
}

MonteCarloDraw drawFromJson(const nlohmann::json& json, const Where& where) {
  if (!json.is_object()) fail(where, "draw", "expected an object, " + got(json));
  MonteCarloDraw draw;
  for (const DrawQuantity quantity : drawQuantities()) {
    const std::string key = jsonKey(quantity);
    if (!json.contains(key)) continue;
    draw.applied[static_cast<int>(quantity)] = true;
    draw.magnitude[static_cast<int>(quantity)] = numberAt(json, key, "draw." + key, where);
  }
  if (draw.isApplied(DrawQuantity::hit)) {
    draw.hit_time_s = numberAt(json, "hit_time_s", "draw.hit_time_s", where);
    draw.hit_direction = vectorAt(json, "hit_direction", "draw.hit_direction", where);
  }
  if (draw.isApplied(DrawQuantity::wind)) {
    draw.wind_direction = vectorAt(json, "wind_direction", "draw.wind_direction", where);
  }
  if (draw.isApplied(DrawQuantity::offset)) {
    draw.offset_direction =
        vectorAt(json, "start_offset_direction", "draw.start_offset_direction", where);
  }
  if (draw.isApplied(DrawQuantity::obstacle_speed)) {
    draw.obstacle_crossing = numberAt(json, "obstacle_crossing", "draw.obstacle_crossing", where);
    draw.obstacle_radius_m = numberAt(json, "obstacle_radius_m", "draw.obstacle_radius_m", where);
  }
  draw.noise_seed = unsignedAt(json, "noise_seed", "draw.noise_seed", where);
  return draw;
}

// The metrics of `json` that `wall_clock` selects (isWallClockMetric) into `record`; the ones
// missing go into absent_metrics.
void readMetrics(const nlohmann::json& json, const std::string& field, bool wall_clock,
                 const Where& where, ControllerRecord& record) {
  if (!json.is_object()) fail(where, field, "expected an object, " + got(json));
  std::vector<const sim::MetricDescription*> missing;
  for (const sim::MetricDescription& metric : sim::flightMetricDescription()) {
    if (isWallClockMetric(metric) != wall_clock) continue;
    const nlohmann::json::json_pointer pointer = metricPointer(metric.key);
    if (!json.contains(pointer)) {
      missing.push_back(&metric);
      continue;
    }
    const nlohmann::json& value = json.at(pointer);
    const std::string name = field + "." + metric.key;
    if (metric.group == sim::MetricGroup::long_flight) record.metrics.has_minutes = true;
    if (value.is_null() && metric.needs_obstacles) continue;
    if (metric.needs_obstacles) record.metrics.has_obstacles = true;
    switch (metric.kind) {
      case sim::MetricKind::flag:
        if (!value.is_boolean()) fail(where, name, "expected true or false, " + got(value));
        metric.set(record.metrics, value.get<bool>() ? 1.0 : 0.0);
        break;
      case sim::MetricKind::count:
        if (!value.is_number_integer()) fail(where, name, "expected an integer, " + got(value));
        metric.set(record.metrics, static_cast<double>(value.get<long>()));
        break;
      case sim::MetricKind::real:
        // nlohmann::json writes a number that is not finite as null.
        if (value.is_null()) {
          metric.set(record.metrics, std::numeric_limits<double>::quiet_NaN());
        } else if (value.is_number()) {
          metric.set(record.metrics, value.get<double>());
        } else {
          fail(where, name, "expected a number, " + got(value));
        }
        break;
    }
  }
  for (const sim::MetricDescription* metric : missing) {
    if ((sim::hasMetric(*metric, record.metrics) || metric->needs_obstacles) &&
        !record.isAbsent(metric->key)) {
      record.absent_metrics.push_back(metric->key);
    }
  }
}

std::optional<FailureCause> failureCauseFromJson(const nlohmann::json& json,
                                                 const std::string& field, const Where& where) {
  const auto found = json.find("failure_cause");
  if (found == json.end()) return std::nullopt;
  if (found->is_null()) return FailureCause::none;
  const std::string name = field + ".failure_cause";
  if (!found->is_string()) fail(where, name, "expected null or a cause, " + got(*found));
  std::string known;
  for (const FailureCause cause : kFailureCauses) {
    if (found->get<std::string>() == toString(cause)) return cause;
    known += std::string(known.empty() ? "" : ", ") + toString(cause);
  }
  fail(where, name, "unknown cause '" + found->get<std::string>() + "' (known: " + known + ")");
}

// Erases `key` (dotted) from `json`, and the objects it leaves empty.
void erase(nlohmann::json& json, const std::string& key) {
  const auto dot = key.find('.');
  if (dot == std::string::npos) {
    json.erase(key);
    return;
  }
  const auto found = json.find(key.substr(0, dot));
  if (found == json.end() || !found->is_object()) return;
  erase(*found, key.substr(dot + 1));
  if (found->empty()) json.erase(found);
}

nlohmann::json controllerJson(const ControllerRecord& record) {
  nlohmann::json out = metricsToJson(record.metrics);
  for (const sim::MetricDescription& metric : sim::flightMetricDescription()) {
    if (isWallClockMetric(metric) || record.isAbsent(metric.key)) erase(out, metric.key);
  }
  if (record.failure_cause) {
    out["failure_cause"] = *record.failure_cause == FailureCause::none
                               ? nlohmann::json(nullptr)
                               : nlohmann::json(toString(*record.failure_cause));
  }
  return out;
}

nlohmann::json wallClockJson(const ControllerRecord& record) {
  nlohmann::json out = nlohmann::json::object();
  for (const sim::MetricDescription& metric : sim::flightMetricDescription()) {
    if (isWallClockMetric(metric) && !record.isAbsent(metric.key)) {
      out[metricPointer(metric.key)] = metric.value(record.metrics);
    }
  }
  return out;
}

std::string jsonLines(const std::vector<RunRecord>& runs, std::string (*line)(const RunRecord&)) {
  std::string out;
  for (const RunRecord& run : runs) out += line(run) + "\n";
  return out;
}

std::vector<std::string> readLines(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open");
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

nlohmann::json readJson(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& error) {
    throw std::runtime_error(path.string() + ": not valid JSON (" + error.what() + ")");
  }
}

}  // namespace

std::string runLine(const RunRecord& run) {
  nlohmann::json out;
  out["index"] = run.index;
  if (run.sweep_value) out["sweep_value"] = *run.sweep_value;
  out["draw"] = drawJson(run.draw);
  for (const sim::ControllerKind kind : kStudyControllers) {
    out[sim::toString(kind)] = controllerJson(run.controller(kind));
  }
  out["replay"] = run.replay;
  return out.dump();
}

std::string timingLine(const RunRecord& run) {
  nlohmann::json out;
  out["index"] = run.index;
  for (const sim::ControllerKind kind : kStudyControllers) {
    out[sim::toString(kind)] = wallClockJson(run.controller(kind));
  }
  return out.dump();
}

RunRecord parseRunLine(const std::string& text, const std::string& file, std::size_t line) {
  const Where where{file, line};
  const nlohmann::json json = parseObject(text, where);
  RunRecord run;
  run.index = unsignedAt(json, "index", "index", where);
  if (json.contains("sweep_value")) {
    run.sweep_value = numberAt(json, "sweep_value", "sweep_value", where);
  }
  run.draw = drawFromJson(member(json, "draw", "draw", where), where);
  for (const sim::ControllerKind kind : kStudyControllers) {
    const std::string name = sim::toString(kind);
    const nlohmann::json& metrics = member(json, name, name, where);
    ControllerRecord& record = run.controller(kind);
    readMetrics(metrics, name, false, where, record);
    record.failure_cause = failureCauseFromJson(metrics, name, where);
  }
  const nlohmann::json& replay = member(json, "replay", "replay", where);
  if (!replay.is_string()) fail(where, "replay", "expected a command, " + got(replay));
  run.replay = replay.get<std::string>();
  return run;
}

std::uint64_t timingLineIndex(const std::string& text, const std::string& file, std::size_t line) {
  const Where where{file, line};
  return unsignedAt(parseObject(text, where), "index", "index", where);
}

void parseTimingLine(const std::string& text, const std::string& file, std::size_t line,
                     RunRecord& run) {
  const Where where{file, line};
  const nlohmann::json json = parseObject(text, where);
  const std::uint64_t index = unsignedAt(json, "index", "index", where);
  if (index != run.index) {
    fail(where, "index", std::to_string(index) + " is not run " + std::to_string(run.index));
  }
  for (const sim::ControllerKind kind : kStudyControllers) {
    const std::string name = sim::toString(kind);
    readMetrics(member(json, name, name, where), name, true, where, run.controller(kind));
  }
}

std::vector<RunRecord> parseRunsAndTimings(const std::vector<std::string>& run_lines,
                                           const std::vector<std::string>& timing_lines) {
  const std::string runs_file = "runs";
  const std::string timings_file = "timings";
  std::map<std::uint64_t, std::size_t> timing_of;
  for (std::size_t k = 0; k < timing_lines.size(); ++k) {
    timing_of[timingLineIndex(timing_lines[k], timings_file, k + 1)] = k;
  }
  std::vector<RunRecord> runs;
  runs.reserve(run_lines.size());
  for (std::size_t k = 0; k < run_lines.size(); ++k) {
    RunRecord run = parseRunLine(run_lines[k], runs_file, k + 1);
    const auto timing = timing_of.find(run.index);
    if (timing == timing_of.end()) {
      throw std::invalid_argument("the timing of run " + std::to_string(run.index) + " is missing");
    }
    parseTimingLine(timing_lines[timing->second], timings_file, timing->second + 1, run);
    runs.push_back(std::move(run));
  }
  return runs;
}

std::string writeStudyDirectory(const std::string& directory, const StudyResult& result) {
  const std::filesystem::path root(directory);
  const nlohmann::json summary = studySummary(result);
  const nlohmann::json timing = studyTiming(result);
  const std::string runs = jsonLines(result.runs, runLine);
  const std::string timings = jsonLines(result.runs, timingLine);
  const std::string report = studyReportHtml(summary, result.runs, timing);
  std::filesystem::create_directories(root);
  io::writeFileAtomically(root / "runs.jsonl", runs);
  io::writeFileAtomically(root / "timing.jsonl", timings);
  io::writeFileAtomically(root / "summary.json", summary.dump(2) + "\n");
  io::writeFileAtomically(root / "timing.json", timing.dump(2) + "\n");
  io::writeFileAtomically(root / "report.html", report);
  return (root / "report.html").string();
}

StudyResult readStudyDirectory(const std::string& directory) {
  const std::filesystem::path root(directory);
  const std::filesystem::path summary_path = root / "summary.json";
  const nlohmann::json summary = readJson(summary_path);
  if (!summary.is_object() || summary.value("format", "") != "cmpcc-montecarlo-summary") {
    throw std::runtime_error(summary_path.string() +
                             ": format: expected cmpcc-montecarlo-summary (a cmpcc montecarlo "
                             "output folder)");
  }
  StudyResult result;
  std::uint64_t runs_done = 0;
  try {
    result.spec = studySpecFromJson(summary.at("study"));
    runs_done = summary.at("runs_done").get<std::uint64_t>();
    result.complete = summary.at("complete").get<bool>();
    const nlohmann::json timing = readJson(root / "timing.json");
    result.wall_time_s = timing.at("wall_time_s").get<double>();
    result.jobs = timing.value("jobs", 0u);
    result.merged_shards = timing.value("merged_shards", 0u);
  } catch (const nlohmann::json::exception& error) {
    throw std::runtime_error(summary_path.string() + ": " + error.what());
  } catch (const std::invalid_argument& error) {
    throw std::runtime_error(summary_path.string() + ": " + error.what());
  }
  const std::filesystem::path runs_path = root / "runs.jsonl";
  const std::filesystem::path timings_path = root / "timing.jsonl";
  const std::vector<std::string> run_lines = readLines(runs_path);
  const std::vector<std::string> timing_lines = readLines(timings_path);
  // Blank lines (a file edited by hand) are no runs.
  const auto numbered = [](const std::vector<std::string>& lines) {
    std::vector<std::size_t> numbers;
    for (std::size_t k = 0; k < lines.size(); ++k) {
      if (!lines[k].empty()) numbers.push_back(k + 1);
    }
    return numbers;
  };
  const std::vector<std::size_t> run_numbers = numbered(run_lines);
  const std::vector<std::size_t> timing_numbers = numbered(timing_lines);
  if (run_numbers.size() != runs_done || timing_numbers.size() != runs_done) {
    throw std::runtime_error(directory + ": runs.jsonl has " + std::to_string(run_numbers.size()) +
                             " runs and timing.jsonl " + std::to_string(timing_numbers.size()) +
                             ", summary.json says runs_done " + std::to_string(runs_done));
  }
  try {
    for (std::size_t k = 0; k < run_numbers.size(); ++k) {
      RunRecord run =
          parseRunLine(run_lines[run_numbers[k] - 1], runs_path.string(), run_numbers[k]);
      if (timingLineIndex(timing_lines[timing_numbers[k] - 1], timings_path.string(),
                          timing_numbers[k]) != run.index) {
        throw std::runtime_error(directory + ": timing.jsonl line " +
                                 std::to_string(timing_numbers[k]) + " is not run " +
                                 std::to_string(run.index) + " of runs.jsonl");
      }
      parseTimingLine(timing_lines[timing_numbers[k] - 1], timings_path.string(), timing_numbers[k],
                      run);
      result.runs.push_back(std::move(run));
    }
  } catch (const std::invalid_argument& error) {
    throw std::runtime_error(error.what());
  }
  return result;
}

}  // namespace cmpcc::run
