#include "cmpcc/run/monte_carlo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/io/atomic_file.hpp"
#include "cmpcc/run/failure_cause.hpp"
#include "cmpcc/run/run_output.hpp"
#include "cmpcc/run/study_report.hpp"
#include "cmpcc/run/study_statistics.hpp"
#include "cmpcc/scenario/scenario_flight.hpp"
#include "cmpcc/sim/metric_description.hpp"

namespace cmpcc::run {
namespace {

const char* const kControllers[] = {"cmpcc", "tracking"};
const char* const kWallClockKeys[] = {"solve_us", "step_us", "step_cpu_us", "wall_time_s",
                                      "real_time_factor"};

bool parseDouble(const std::string& text, double& value) {
  return parseNumber(text, value) == NumberParse::ok;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream stream(text);
  while (std::getline(stream, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

std::string shellQuoted(const std::string& text) {
  if (!text.empty() &&
      text.find_first_not_of(
          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_./-+:=,") ==
          std::string::npos) {
    return text;
  }
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

bool isFactor(DrawQuantity quantity) {
  return quantity == DrawQuantity::mass || quantity == DrawQuantity::drag ||
         quantity == DrawQuantity::motor;
}

nlohmann::json specJson(const StudySpec& spec) {
  nlohmann::json out;
  out["scenario"] = spec.scenario_name;
  out["scenario_argument"] = spec.scenario_argument;
  out["seed"] = spec.seed;
  out["runs"] = spec.runs;
  out["total_runs"] = spec.totalRuns();
  if (spec.sweep) {
    out["sweep"] = {{"quantity", sweepName(spec.sweep->quantity)},
                    {"min", spec.sweep->min},
                    {"max", spec.sweep->max},
                    {"steps", spec.sweep->steps},
                    {"text", spec.sweep->text()}};
  } else {
    out["sweep"] = nullptr;
  }
  out["laps"] = spec.laps;
  out["duration"] = spec.duration;
  out["controller"] = controllerOptionsJson(spec.controller);
  out["montecarlo"] = monteCarloSettingsJson(spec.ranges);
  out["shard"] = {{"index", spec.shard.index}, {"count", spec.shard.count}};
  return out;
}

scenario::DrawRange rangeFromJson(const nlohmann::json& value) {
  scenario::DrawRange range;
  if (value.is_string()) {
    range.enabled = false;
    return range;
  }
  range.min = value.at(0).get<double>();
  range.max = value.at(1).get<double>();
  return range;
}

scenario::DirectionDistribution directionFromJson(const nlohmann::json& value) {
  return value.get<std::string>() == "sphere" ? scenario::DirectionDistribution::sphere
                                              : scenario::DirectionDistribution::horizontal;
}

StudySpec specFromJson(const nlohmann::json& study) {
  StudySpec spec;
  spec.scenario_name = study.at("scenario").get<std::string>();
  spec.scenario_argument = study.at("scenario_argument").get<std::string>();
  spec.seed = study.at("seed").get<std::uint64_t>();
  spec.runs = study.at("runs").get<std::uint64_t>();
  if (!study.at("sweep").is_null()) {
    spec.sweep = parseSweep(study.at("sweep").at("text").get<std::string>());
  }
  spec.laps = study.at("laps").get<double>();
  spec.duration = study.at("duration").get<double>();
  // Studies written before the controller options had none.
  if (study.contains("controller"))
    spec.controller = controllerOptionsFromJson(study.at("controller"));
  const nlohmann::json& m = study.at("montecarlo");
  scenario::MonteCarloSettings& r = spec.ranges;
  r.hit_impulse = rangeFromJson(m.at("hit_impulse"));
  r.hit_duration = m.at("hit_duration").get<double>();
  r.hit_time = rangeFromJson(m.at("hit_time"));
  r.hit_direction = directionFromJson(m.at("hit_direction"));
  r.wind_speed = rangeFromJson(m.at("wind_speed"));
  r.wind_direction = directionFromJson(m.at("wind_direction"));
  r.gust_intensity = rangeFromJson(m.at("gust_intensity"));
  r.gust_correlation_time = m.at("gust_correlation_time").get<double>();
  r.position_noise = rangeFromJson(m.at("position_noise"));
  r.velocity_noise = rangeFromJson(m.at("velocity_noise"));
  r.odometry_delay = rangeFromJson(m.at("odometry_delay"));
  r.mass_factor = rangeFromJson(m.at("mass_factor"));
  r.drag_factor = rangeFromJson(m.at("drag_factor"));
  r.motor_factor = rangeFromJson(m.at("motor_factor"));
  r.start_offset = rangeFromJson(m.at("start_offset"));
  r.keep_scenario_disturbances = m.at("scenario_disturbances").get<bool>();
  spec.shard.index = study.at("shard").at("index").get<std::uint64_t>();
  spec.shard.count = study.at("shard").at("count").get<std::uint64_t>();
  spec.validate();
  return spec;
}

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

nlohmann::json countJson(const std::vector<nlohmann::json>& runs, const char* controller,
                         const nlohmann::json::json_pointer& key) {
  long total = 0;
  std::uint64_t with = 0;
  for (const nlohmann::json& run : runs) {
    // A run written before a count existed has none (collisions: runs.jsonl before the metric).
    const long count = run.at(controller).value(key, 0L);
    total += count;
    if (count > 0) ++with;
  }
  return {{"total", total}, {"runs", with}};
}

nlohmann::json controllerSummary(const std::vector<nlohmann::json>& runs, const char* controller) {
  std::uint64_t successes = 0;
  std::uint64_t timeouts = 0;
  for (const nlohmann::json& run : runs) {
    const nlohmann::json& metrics = run.at(controller);
    if (metrics.at("completed").get<bool>()) ++successes;
    if (!metrics.at("reached_end").get<bool>()) ++timeouts;
  }
  nlohmann::json out = rateJson(successes, runs.size());
  out["not_reached_end"] = timeouts;
  // The metrics the description says a study summarises; one missing from a run (a study
  // written before the metric existed) is left out rather than summarised over some runs.
  for (const sim::MetricDescription& metric : sim::flightMetricDescription()) {
    if (metric.study == sim::StudyStatistic::none) continue;
    const nlohmann::json::json_pointer key = metricPointer(metric.key);
    const bool everywhere = std::all_of(runs.begin(), runs.end(), [&](const nlohmann::json& run) {
      return run.at(controller).contains(key);
    });
    if (!everywhere) continue;
    if (metric.study == sim::StudyStatistic::total) {
      out[key] = countJson(runs, controller, key);
      continue;
    }
    std::vector<double> values;
    for (const nlohmann::json& run : runs)
      values.push_back(run.at(controller).at(key).get<double>());
    out[key] = metric.study == sim::StudyStatistic::high_tail ? percentilesJson(values)
                                                              : lowTailJson(values);
  }
  // Failed runs by cause (runs.jsonl's failure_cause; a study written before it has none).
  nlohmann::json causes = nlohmann::json::object();
  for (const FailureCause cause :
       {FailureCause::beyond_envelope, FailureCause::no_room, FailureCause::fault,
        FailureCause::controller, FailureCause::collision}) {
    causes[toString(cause)] = 0;
  }
  for (const nlohmann::json& run : runs) {
    const nlohmann::json& metrics = run.at(controller);
    const auto found = metrics.find("failure_cause");
    if (found != metrics.end() && found->is_string()) {
      causes[found->get<std::string>()] = causes.value(found->get<std::string>(), 0) + 1;
    }
  }
  out["failure_causes"] = causes;
  return out;
}

nlohmann::json optionalNumber(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json sweepSummary(const StudySpec& spec, const std::vector<nlohmann::json>& runs) {
  const Sweep& sweep = *spec.sweep;
  nlohmann::json steps = nlohmann::json::array();
  nlohmann::json largest;
  std::map<std::string, std::vector<SweepPoint>> points;
  for (int k = 0; k < sweep.steps; ++k) {
    nlohmann::json step;
    step["value"] = sweep.value(k);
    for (const char* controller : kControllers) {
      SweepPoint point{sweep.value(k), 0, 0};
      for (const nlohmann::json& run : runs) {
        if (run.at("index").get<std::uint64_t>() / spec.runs != static_cast<std::uint64_t>(k)) {
          continue;
        }
        ++point.runs;
        if (run.at(controller).at("completed").get<bool>()) ++point.successes;
      }
      step[controller] = rateJson(point.successes, point.runs);
      points[controller].push_back(point);
    }
    steps.push_back(step);
  }
  for (const char* controller : kControllers) {
    largest[controller] = {
        {"point_estimate", optionalNumber(largestPassingValue(points[controller], 0.95,
                                                              PassCriterion::point_estimate))},
        {"lower_bound", optionalNumber(largestPassingValue(points[controller], 0.95,
                                                           PassCriterion::lower_bound))}};
  }
  return {{"quantity", sweepName(sweep.quantity)},
          {"unit", unit(sweep.quantity)},
          {"steps", steps},
          {"largest_95", largest}};
}

std::string jsonLines(const std::vector<nlohmann::json>& lines) {
  std::string out;
  for (const nlohmann::json& line : lines) out += line.dump() + "\n";
  return out;
}

std::vector<nlohmann::json> readJsonLines(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open");
  std::vector<nlohmann::json> lines;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    try {
      lines.push_back(nlohmann::json::parse(line));
    } catch (const nlohmann::json::exception& error) {
      throw std::runtime_error(path.string() + ": line " + std::to_string(number) +
                               ": not valid JSON (" + error.what() + ")");
    }
  }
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

double Sweep::value(int k) const {
  if (steps <= 1) return min;
  if (k == steps - 1) return max;
  return min + (max - min) * static_cast<double>(k) / static_cast<double>(steps - 1);
}

std::string Sweep::text() const {
  return std::string(sweepName(quantity)) + ":" + shortestNumberText(min) + ":" +
         shortestNumberText(max) + ":" + std::to_string(steps);
}

void Sweep::validate() const {
  const std::string name = sweepName(quantity);
  if (!std::isfinite(min) || !std::isfinite(max)) {
    throw std::invalid_argument("sweep " + name + ": MIN and MAX must be finite numbers");
  }
  if (min > max) {
    throw std::invalid_argument("sweep " + name + ": MIN " + shortestNumberText(min) + " > MAX " +
                                shortestNumberText(max));
  }
  if (steps < 1) {
    throw std::invalid_argument("sweep " + name + ": STEPS " + std::to_string(steps) +
                                " must be >= 1");
  }
  if (isFactor(quantity) ? !(min > 0.0 || (quantity == DrawQuantity::drag && min == 0.0))
                         : min < 0.0) {
    throw std::invalid_argument("sweep " + name + ": MIN " + shortestNumberText(min) + " must be " +
                                (isFactor(quantity) ? "> 0 (a factor)" : ">= 0 (a magnitude)"));
  }
}

Sweep parseSweep(const std::string& text) {
  const std::vector<std::string> parts = split(text, ':');
  if (parts.size() != 4) {
    throw std::invalid_argument("--sweep '" + text + "': expected NAME:MIN:MAX:STEPS");
  }
  const std::optional<DrawQuantity> quantity = quantityFromSweepName(parts[0]);
  if (!quantity) {
    std::string names;
    for (const DrawQuantity q : drawQuantities())
      names += std::string(names.empty() ? "" : ", ") + sweepName(q);
    throw std::invalid_argument("--sweep '" + text + "': unknown quantity '" + parts[0] +
                                "' (known: " + names + ")");
  }
  Sweep sweep;
  sweep.quantity = *quantity;
  std::uint64_t steps = 0;
  if (!parseDouble(parts[1], sweep.min)) {
    throw std::invalid_argument("--sweep '" + text + "': MIN '" + parts[1] + "' is not a number");
  }
  if (!parseDouble(parts[2], sweep.max)) {
    throw std::invalid_argument("--sweep '" + text + "': MAX '" + parts[2] + "' is not a number");
  }
  if (!parseUnsigned(parts[3], steps) || steps < 1 || steps > 1000) {
    throw std::invalid_argument("--sweep '" + text + "': STEPS '" + parts[3] +
                                "' must be an integer in [1, 1000]");
  }
  sweep.steps = static_cast<int>(steps);
  try {
    sweep.validate();
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument("--sweep '" + text + "': " + error.what());
  }
  return sweep;
}

Shard parseShard(const std::string& text) {
  const std::vector<std::string> parts = split(text, '/');
  Shard shard;
  if (parts.size() != 2 || !parseUnsigned(parts[0], shard.index) ||
      !parseUnsigned(parts[1], shard.count)) {
    throw std::invalid_argument("--shard '" + text + "': expected I/N with integers 0 <= I < N");
  }
  if (shard.count == 0 || shard.index >= shard.count) {
    throw std::invalid_argument("--shard '" + text + "': need 0 <= I < N (I is 0-based)");
  }
  return shard;
}

std::uint64_t StudySpec::totalRuns() const {
  return runs * static_cast<std::uint64_t>(sweep ? sweep->steps : 1);
}

void StudySpec::validate() const {
  if (runs == 0) throw std::invalid_argument("StudySpec.runs = 0: must be >= 1");
  if (sweep) sweep->validate();
  if (shard.count == 0 || shard.index >= shard.count) {
    throw std::invalid_argument("StudySpec.shard = " + std::to_string(shard.index) + "/" +
                                std::to_string(shard.count) + ": need 0 <= index < count");
  }
  if (!std::isfinite(laps) || laps < 0.0) {
    throw std::invalid_argument("StudySpec.laps = " + shortestNumberText(laps) + ": must be >= 0");
  }
  if (!std::isfinite(duration) || duration < 0.0) {
    throw std::invalid_argument("StudySpec.duration = " + shortestNumberText(duration) +
                                ": must be >= 0");
  }
  validateControllerOptions(controller);
  ranges.validate();
}

std::vector<std::uint64_t> StudySpec::shardIndices() const {
  std::vector<std::uint64_t> indices;
  for (std::uint64_t i = shard.index; i < totalRuns(); i += shard.count) indices.push_back(i);
  return indices;
}

std::string StudySpec::replayCommand(std::uint64_t index) const {
  std::string command = "cmpcc fly --scenario " + shellQuoted(scenario_argument) +
                        " --montecarlo-seed " + std::to_string(seed) + " --montecarlo-run " +
                        std::to_string(index);
  if (sweep) {
    command +=
        " --montecarlo-runs " + std::to_string(runs) + " --montecarlo-sweep " + sweep->text();
  }
  if (laps > 0.0) command += " --laps " + shortestNumberText(laps);
  if (duration > 0.0) command += " --duration " + shortestNumberText(duration);
  if (!controller.empty()) command += " " + controllerArgumentsText(controller);
  return command;
}

sim::FlightSettings studyFlightSettings(const scenario::Scenario& scenario, const StudySpec& spec) {
  sim::FlightSettings settings = scenario::flightSettings(scenario);
  if (spec.laps > 0.0) settings.laps = spec.laps;
  settings.duration = spec.duration;
  applyControllerOptions(spec.controller, settings.cmpcc);
  settings.plan_snapshot_every = 0;
  return settings;
}

MonteCarloDraw studyDraw(const StudySpec& spec, std::uint64_t index, double nominal_duration_s) {
  if (index >= spec.totalRuns()) {
    throw std::invalid_argument("run " + std::to_string(index) + " is not in the study (runs 0.." +
                                std::to_string(spec.totalRuns() - 1) + ")");
  }
  std::optional<FixedQuantity> fixed;
  if (spec.sweep) {
    fixed =
        FixedQuantity{spec.sweep->quantity, spec.sweep->value(static_cast<int>(index / spec.runs))};
  }
  const std::uint64_t draw_index = spec.sweep ? index % spec.runs : index;
  return drawRun(spec.seed, draw_index, spec.ranges, fixed, nominal_duration_s);
}

nlohmann::json reproducibleMetricsJson(const sim::FlightMetrics& metrics) {
  nlohmann::json out = metricsToJson(metrics);
  for (const char* key : kWallClockKeys) out.erase(key);
  return out;
}

nlohmann::json wallClockMetricsJson(const sim::FlightMetrics& metrics) {
  const nlohmann::json all = metricsToJson(metrics);
  nlohmann::json out = nlohmann::json::object();
  for (const char* key : kWallClockKeys) out[key] = all.at(key);
  return out;
}

StudyResult runStudy(const scenario::Scenario& scenario, const StudySpec& spec,
                     const StudyOptions& options) {
  spec.validate();
  const auto start = std::chrono::steady_clock::now();
  const sim::FlightSettings base = studyFlightSettings(scenario, spec);
  base.validate();
  const double nominal = nominalFlightDuration(scenario.reference, base);
  const std::vector<std::uint64_t> indices = spec.shardIndices();

  std::vector<nlohmann::json> runs(indices.size());
  std::vector<nlohmann::json> timings(indices.size());
  std::vector<char> finished(indices.size(), 0);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex mutex;
  std::uint64_t done = 0;

  const auto flyOne = [&](std::size_t k) {
    const std::uint64_t index = indices[k];
    const MonteCarloDraw draw = studyDraw(spec, index, nominal);
    sim::FlightSettings settings = base;
    applyDraw(draw, spec.ranges, settings);
    nlohmann::json run;
    nlohmann::json timing;
    run["index"] = index;
    timing["index"] = index;
    if (spec.sweep) run["sweep_value"] = spec.sweep->value(static_cast<int>(index / spec.runs));
    run["draw"] = drawJson(draw);
    for (const sim::ControllerKind kind :
         {sim::ControllerKind::cmpcc, sim::ControllerKind::tracking}) {
      settings.controller = kind;
      const sim::FlightLog log = sim::runFlight(scenario.reference, scenario.corridor, settings);
      const sim::FlightMetrics metrics = sim::computeMetrics(log);
      run[sim::toString(kind)] = reproducibleMetricsJson(metrics);
      const FailureCause cause =
          classifyFailure(log, metrics, settings, scenario.reference, scenario.corridor);
      run[sim::toString(kind)]["failure_cause"] =
          cause == FailureCause::none ? nlohmann::json(nullptr) : nlohmann::json(toString(cause));
      timing[sim::toString(kind)] = wallClockMetricsJson(metrics);
    }
    run["replay"] = spec.replayCommand(index);
    runs[k] = std::move(run);
    timings[k] = std::move(timing);
  };
  const auto worker = [&] {
    while (!failed.load() && !(options.cancel && options.cancel->load())) {
      const std::size_t k = next.fetch_add(1);
      if (k >= indices.size()) return;
      try {
        flyOne(k);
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
    if (!finished[k]) continue;
    result.runs.push_back(std::move(runs[k]));
    result.timings.push_back(std::move(timings[k]));
  }
  result.complete = result.runs.size() == indices.size();
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

StudyResult assembleStudy(const StudySpec& spec, std::vector<nlohmann::json> runs,
                          std::vector<nlohmann::json> timings, double wall_time_s, unsigned jobs) {
  StudyResult result;
  result.spec = spec;
  result.spec.shard = Shard{};
  result.spec.validate();
  const std::uint64_t total = result.spec.totalRuns();
  const auto index = [](const nlohmann::json& line) {
    return line.at("index").get<std::uint64_t>();
  };
  std::map<std::uint64_t, nlohmann::json> timing_of;
  for (nlohmann::json& timing : timings) {
    const std::uint64_t i = index(timing);
    timing_of[i] = std::move(timing);
  }
  std::map<std::uint64_t, nlohmann::json> run_of;
  for (nlohmann::json& run : runs) {
    const std::uint64_t i = index(run);
    if (i >= total) {
      throw std::invalid_argument("run " + std::to_string(i) + " is not in the study (" +
                                  std::to_string(total) + " runs)");
    }
    if (!run_of.emplace(i, std::move(run)).second) {
      throw std::invalid_argument("run " + std::to_string(i) + " is given twice");
    }
  }
  for (std::uint64_t i = 0; i < total; ++i) {
    if (run_of.count(i) == 0) {
      throw std::invalid_argument("run " + std::to_string(i) + " of " + std::to_string(total) +
                                  " is missing");
    }
    const auto timing = timing_of.find(i);
    if (timing == timing_of.end()) {
      throw std::invalid_argument("the timing of run " + std::to_string(i) + " is missing");
    }
    result.runs.push_back(std::move(run_of[i]));
    result.timings.push_back(std::move(timing->second));
  }
  result.complete = true;
  result.wall_time_s = wall_time_s;
  result.jobs = jobs;
  return result;
}

nlohmann::json studySummary(const StudyResult& result) {
  nlohmann::json summary;
  summary["format"] = "cmpcc-montecarlo-summary";
  summary["version"] = 1;
  summary["study"] = specJson(result.spec);
  summary["runs_planned"] = result.spec.shardIndices().size();
  summary["runs_done"] = result.runs.size();
  summary["complete"] = result.complete;
  summary["success"] =
      "completed: reached the end (laps, or the open reference's end) with no corridor exit "
      "and no collision with a true obstacle (scenarios with a world) before the timeout";
  nlohmann::json controllers;
  for (const char* controller : kControllers) {
    controllers[controller] = controllerSummary(result.runs, controller);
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
  for (const char* controller : kControllers) {
    std::vector<double> medians;
    std::vector<double> p99s;
    std::vector<double> step_medians;
    double solve_max = 0.0;
    double step_max = 0.0;
    double flight_wall = 0.0;
    for (const nlohmann::json& line : result.timings) {
      const nlohmann::json& t = line.at(controller);
      medians.push_back(t.at("solve_us").at("median").get<double>());
      p99s.push_back(t.at("solve_us").at("p99").get<double>());
      solve_max = std::max(solve_max, t.at("solve_us").at("max").get<double>());
      step_medians.push_back(t.at("step_us").at("median").get<double>());
      step_max = std::max(step_max, t.at("step_us").at("max").get<double>());
      flight_wall += t.at("wall_time_s").get<double>();
    }
    controllers[controller] = {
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

std::string writeStudyDirectory(const std::string& directory, const StudyResult& result) {
  const std::filesystem::path root(directory);
  const nlohmann::json summary = studySummary(result);
  const nlohmann::json timing = studyTiming(result);
  const std::string runs = jsonLines(result.runs);
  const std::string timings = jsonLines(result.timings);
  const std::string report = studyReportHtml(summary, result.runs, timing);
  std::filesystem::create_directories(root);
  io::writeFileAtomically(root / "runs.jsonl", runs);
  io::writeFileAtomically(root / "timing.jsonl", timings);
  io::writeFileAtomically(root / "summary.json", summary.dump(2) + "\n");
  io::writeFileAtomically(root / "timing.json", timing.dump(2) + "\n");
  io::writeFileAtomically(root / "report.html", report);
  return (root / "report.html").string();
}

StudyResult mergeStudies(const std::vector<std::string>& directories) {
  if (directories.empty()) throw std::runtime_error("merge: no study folders given");
  StudyResult merged;
  std::map<std::uint64_t, std::pair<nlohmann::json, nlohmann::json>> by_index;
  std::map<std::uint64_t, std::string> owner;
  for (const std::string& directory : directories) {
    const std::filesystem::path root(directory);
    const std::filesystem::path summary_path = root / "summary.json";
    const nlohmann::json summary = readJson(summary_path);
    if (!summary.is_object() || summary.value("format", "") != "cmpcc-montecarlo-summary") {
      throw std::runtime_error(summary_path.string() +
                               ": format: expected cmpcc-montecarlo-summary (a cmpcc montecarlo "
                               "output folder)");
    }
    nlohmann::json study;
    StudySpec spec;
    std::uint64_t runs_done = 0;
    double wall_time = 0.0;
    try {
      study = summary.at("study");
      spec = specFromJson(study);
      runs_done = summary.at("runs_done").get<std::uint64_t>();
      wall_time = readJson(root / "timing.json").at("wall_time_s").get<double>();
    } catch (const nlohmann::json::exception& error) {
      throw std::runtime_error(summary_path.string() + ": " + error.what());
    } catch (const std::invalid_argument& error) {
      throw std::runtime_error(summary_path.string() + ": " + error.what());
    }
    if (&directory == &directories.front()) {
      merged.spec = spec;
    } else {
      // Compared as read (specFromJson), so that a study written before a field existed compares
      // with its default.
      const nlohmann::json mine = specJson(spec), theirs = specJson(merged.spec);
      for (const char* key : {"scenario", "scenario_argument", "seed", "runs", "sweep", "laps",
                              "duration", "controller", "montecarlo"}) {
        if (mine.at(key) != theirs.at(key)) {
          throw std::runtime_error(summary_path.string() + ": study." + key + " is " +
                                   mine.at(key).dump() + " but " + theirs.at(key).dump() + " in " +
                                   directories.front() + ": not shards of one study");
        }
      }
    }
    const std::vector<nlohmann::json> runs = readJsonLines(root / "runs.jsonl");
    const std::vector<nlohmann::json> timings = readJsonLines(root / "timing.jsonl");
    if (runs.size() != runs_done || timings.size() != runs_done) {
      throw std::runtime_error(directory + ": runs.jsonl has " + std::to_string(runs.size()) +
                               " runs and timing.jsonl " + std::to_string(timings.size()) +
                               ", summary.json says runs_done " + std::to_string(runs_done));
    }
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const std::uint64_t index = runs[k].at("index").get<std::uint64_t>();
      if (timings[k].at("index").get<std::uint64_t>() != index) {
        throw std::runtime_error(directory + ": timing.jsonl line " + std::to_string(k + 1) +
                                 " is not run " + std::to_string(index) + " of runs.jsonl");
      }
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
      by_index[index] = {runs[k], timings[k]};
    }
    merged.wall_time_s += wall_time;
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
  for (auto& [index, lines] : by_index) {
    merged.runs.push_back(std::move(lines.first));
    merged.timings.push_back(std::move(lines.second));
  }
  merged.complete = true;
  merged.jobs = 0;
  return merged;
}

}  // namespace cmpcc::run
