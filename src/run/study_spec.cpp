#include "cmpcc/run/study_spec.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "cmpcc/core/number_text.hpp"

namespace cmpcc::run {
namespace {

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

nlohmann::json studySpecJson(const StudySpec& spec) {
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

StudySpec studySpecFromJson(const nlohmann::json& study) {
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

}  // namespace cmpcc::run
