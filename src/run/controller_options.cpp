#include "cmpcc/run/controller_options.hpp"

#include "cmpcc/core/number_text.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

namespace cmpcc::run {

namespace {

/// One table of the numeric options: their JSON key, their `cmpcc fly` option and their field,
/// so that the arguments, the JSON and its inverse cannot disagree.
struct NumericOption {
  const char* key;
  const char* flag;
  std::optional<double> ControllerOptions::*field;
};

constexpr NumericOption kNumericOptions[] = {
    {"rho", "--rho", &ControllerOptions::rho},
    {"progress_rate_max", "--vt-max", &ControllerOptions::progress_rate_max},
    {"jerk_limit", "--jerk-limit", &ControllerOptions::jerk_limit},
    {"observer_gain", "--observer-gain", &ControllerOptions::observer_gain},
    {"progress_rate_weight", "--progress-rate-weight", &ControllerOptions::progress_rate_weight},
    {"clock_weight", "--clock-weight", &ControllerOptions::clock_weight},
    {"tube_margin", "--tube-margin", &ControllerOptions::tube_margin},
    {"tube_slack_weight", "--tube-slack-weight", &ControllerOptions::tube_slack_weight},
};

struct SwitchOption {
  const char* key;
  const char* flag;
  bool ControllerOptions::*field;
};

constexpr SwitchOption kSwitchOptions[] = {
    {"no_observer", "--no-observer", &ControllerOptions::no_observer},
    {"no_lag_compensation", "--no-lag-compensation", &ControllerOptions::no_lag_compensation},
    {"hard_tube", "--hard-tube", &ControllerOptions::hard_tube},
    {"no_tube", "--no-tube", &ControllerOptions::no_tube},
};

/// `text` as a finite number (the whole text), else nothing.
std::optional<double> strictNumber(const std::string& text) {
  double value = 0.0;
  if (parseNumber(text, value) != NumberParse::ok) return std::nullopt;
  return value;
}

/// The key's position in controllerSettingsDescription(); std::invalid_argument when unknown.
std::size_t descriptionIndex(const std::string& key) {
  const SettingDescription* setting = findSetting(key);
  if (setting == nullptr) {
    throw std::invalid_argument("setting " + key +
                                ": unknown setting (`cmpcc settings` lists them)");
  }
  return static_cast<std::size_t>(setting - controllerSettingsDescription().data());
}

}  // namespace

SettingAssignment parseSettingAssignment(const std::string& text) {
  const std::size_t equals = text.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw std::invalid_argument("'" + text + "' is not KEY=VALUE");
  }
  SettingAssignment assignment;
  assignment.key = text.substr(0, equals);
  const std::string value = text.substr(equals + 1);
  const SettingDescription* setting = findSetting(assignment.key);
  if (setting == nullptr) {
    throw std::invalid_argument("setting " + assignment.key +
                                ": unknown setting (`cmpcc settings` lists them)");
  }
  const auto fail = [&](const char* expected) {
    throw std::invalid_argument("setting " + assignment.key + ": '" + value + "' is not " +
                                expected);
  };
  if (setting->kind == SettingKind::flag) {
    if (value == "true" || value == "1") {
      assignment.values = {1.0};
    } else if (value == "false" || value == "0") {
      assignment.values = {0.0};
    } else {
      fail("true or false");
    }
  } else if (setting->kind == SettingKind::vector3) {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = value.find(',', start);
      const std::optional<double> number =
          strictNumber(value.substr(start, comma == std::string::npos ? comma : comma - start));
      if (!number) fail("x,y,z (three finite numbers)");
      assignment.values.push_back(*number);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (assignment.values.size() != 3) fail("x,y,z (three finite numbers)");
  } else {
    const std::optional<double> number = strictNumber(value);
    if (!number) fail(setting->kind == SettingKind::integer ? "an integer" : "a finite number");
    assignment.values = {*number};
  }
  ControllerSettings check;
  setSetting(check, *setting, assignment.values);
  return assignment;
}

std::string settingAssignmentText(const SettingAssignment& assignment) {
  const SettingDescription* setting = findSetting(assignment.key);
  std::string text = assignment.key + "=";
  if (setting != nullptr && setting->kind == SettingKind::flag && assignment.values.size() == 1) {
    return text + (assignment.values[0] != 0.0 ? "true" : "false");
  }
  for (std::size_t i = 0; i < assignment.values.size(); ++i) {
    text += (i == 0 ? "" : ",") + shortestNumberText(assignment.values[i]);
  }
  return text;
}

void addSetting(ControllerOptions& options, const SettingAssignment& assignment) {
  const std::size_t index = descriptionIndex(assignment.key);
  ControllerSettings check;
  setSetting(check, assignment.key, assignment.values);
  std::vector<SettingAssignment>& list = options.settings;
  auto at = list.begin();
  while (at != list.end() && descriptionIndex(at->key) < index) ++at;
  if (at != list.end() && at->key == assignment.key) {
    *at = assignment;
  } else {
    list.insert(at, assignment);
  }
}

bool ControllerOptions::empty() const { return controllerArguments(*this).empty(); }

void applyControllerOptions(const ControllerOptions& options, ControllerSettings& settings) {
  MpcSettings& mpc = settings.mpc;
  if (options.rho) mpc.progress_weight = *options.rho;
  if (options.horizon) mpc.horizon = *options.horizon;
  if (options.progress_rate_max) mpc.progress_rate_max = *options.progress_rate_max;
  if (options.jerk_limit) mpc.jerk_limit.setConstant(*options.jerk_limit);
  if (options.observer_gain) settings.disturbance_observer.gain = *options.observer_gain;
  if (options.no_observer) settings.disturbance_observer.enabled = false;
  if (options.no_lag_compensation) settings.acceleration_lag.setZero();
  if (options.progress_rate_weight) mpc.progress_rate_weight = *options.progress_rate_weight;
  if (options.tube_margin) mpc.tube_margin = *options.tube_margin;
  if (options.clock_weight) mpc.clock_weight = *options.clock_weight;
  if (options.tube_slack_weight) mpc.tube_slack_weight = *options.tube_slack_weight;
  if (options.hard_tube) mpc.soft_tube = false;
  if (options.no_tube) mpc.tube_constraints = false;
  for (const SettingAssignment& assignment : options.settings) {
    setSetting(settings, assignment.key, assignment.values);
  }
}

void validateControllerOptions(const ControllerOptions& options) {
  ControllerSettings settings;
  applyControllerOptions(options, settings);
  try {
    settings.validate();
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument("controller options " + controllerOptionsJson(options).dump() +
                                ": " + error.what());
  }
}

std::vector<std::string> controllerArguments(const ControllerOptions& options) {
  std::vector<std::string> arguments;
  if (options.horizon) {
    arguments.push_back("--horizon");
    arguments.push_back(std::to_string(*options.horizon));
  }
  for (const NumericOption& option : kNumericOptions) {
    if (const std::optional<double>& value = options.*option.field) {
      arguments.push_back(option.flag);
      arguments.push_back(shortestNumberText(*value));
    }
  }
  for (const SwitchOption& option : kSwitchOptions) {
    if (options.*option.field) arguments.push_back(option.flag);
  }
  for (const SettingAssignment& assignment : options.settings) {
    arguments.push_back("--set");
    arguments.push_back(settingAssignmentText(assignment));
  }
  return arguments;
}

std::string controllerArgumentsText(const ControllerOptions& options) {
  std::string text;
  for (const std::string& argument : controllerArguments(options)) {
    text += (text.empty() ? "" : " ") + argument;
  }
  return text;
}

nlohmann::json controllerOptionsJson(const ControllerOptions& options) {
  nlohmann::json out = nlohmann::json::object();
  if (options.horizon) out["horizon"] = *options.horizon;
  for (const NumericOption& option : kNumericOptions) {
    if (const std::optional<double>& value = options.*option.field) out[option.key] = *value;
  }
  for (const SwitchOption& option : kSwitchOptions) {
    if (options.*option.field) out[option.key] = true;
  }
  if (!options.settings.empty()) {
    nlohmann::json& set = out["set"];
    set = nlohmann::json::object();
    for (const SettingAssignment& assignment : options.settings) {
      const SettingDescription* setting = findSetting(assignment.key);
      const SettingKind kind = setting != nullptr ? setting->kind : SettingKind::real;
      nlohmann::json& entry = set[assignment.key];
      if (assignment.values.size() != 1) {
        entry = assignment.values;
      } else if (kind == SettingKind::flag) {
        entry = assignment.values[0] != 0.0;
      } else if (kind == SettingKind::integer) {
        entry = static_cast<long long>(assignment.values[0]);
      } else {
        entry = assignment.values[0];
      }
    }
  }
  return out;
}

ControllerOptions controllerOptionsFromJson(const nlohmann::json& value) {
  ControllerOptions options;
  for (const auto& [key, entry] : value.items()) {
    if (key == "horizon") {
      options.horizon = entry.get<int>();
      continue;
    }
    if (key == "set") {
      if (!entry.is_object()) {
        throw std::invalid_argument("controller: 'set' must be an object {KEY: VALUE}");
      }
      for (const auto& [setting_key, setting_value] : entry.items()) {
        SettingAssignment assignment{setting_key, {}};
        if (setting_value.is_boolean()) {
          assignment.values = {setting_value.get<bool>() ? 1.0 : 0.0};
        } else if (setting_value.is_array()) {
          assignment.values = setting_value.get<std::vector<double>>();
        } else {
          assignment.values = {setting_value.get<double>()};
        }
        addSetting(options, assignment);
      }
      continue;
    }
    bool known = false;
    for (const NumericOption& option : kNumericOptions) {
      if (key == option.key) {
        options.*option.field = entry.get<double>();
        known = true;
      }
    }
    for (const SwitchOption& option : kSwitchOptions) {
      if (key == option.key) {
        options.*option.field = entry.get<bool>();
        known = true;
      }
    }
    if (!known) throw std::invalid_argument("controller: unknown option '" + key + "'");
  }
  return options;
}

}  // namespace cmpcc::run
