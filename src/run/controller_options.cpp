#include "cmpcc/run/controller_options.hpp"

#include "cmpcc/core/number_text.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace cmpcc::run {

namespace {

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

/// The setting of a key of the JSON written before the options were assignments: the name of
/// the setting's option with '_' for '-'; --vt-max's key was the field's name.
const SettingDescription* legacyOptionSetting(const std::string& key) {
  if (key == "progress_rate_max") return findSetting("mpc.progress_rate_max");
  for (const SettingDescription& setting : controllerSettingsDescription()) {
    if (setting.option == nullptr) continue;
    std::string name = setting.option;
    std::replace(name.begin(), name.end(), '-', '_');
    if (name == key) return &setting;
  }
  return nullptr;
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

SettingAssignment optionAssignment(const SettingDescription& setting, const std::string& text) {
  if (setting.option_is_switch) {
    return {setting.key,
            std::vector<double>(static_cast<std::size_t>(settingValueCount(setting.kind)),
                                setting.switch_value)};
  }
  // One number for every axis of a vector3 (`--jerk-limit 30`), else the --set text.
  if (setting.kind == SettingKind::vector3 && text.find(',') == std::string::npos) {
    return parseSettingAssignment(std::string(setting.key) + "=" + text + "," + text + "," + text);
  }
  return parseSettingAssignment(std::string(setting.key) + "=" + text);
}

void applyControllerOptions(const ControllerOptions& options, ControllerSettings& settings) {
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
  for (const SettingAssignment& assignment : options.settings) {
    const SettingDescription* setting = findSetting(assignment.key);
    const bool all_equal =
        std::all_of(assignment.values.begin(), assignment.values.end(),
                    [&](double value) { return value == assignment.values.front(); });
    if (setting != nullptr && setting->option != nullptr && !assignment.values.empty()) {
      const std::string option = std::string("--") + setting->option;
      if (setting->option_is_switch) {
        if (all_equal && assignment.values.front() == setting->switch_value) {
          arguments.push_back(option);
          continue;
        }
      } else {
        arguments.push_back(option);
        const std::string text = settingAssignmentText(assignment);
        arguments.push_back(setting->kind == SettingKind::vector3 && all_equal
                                ? shortestNumberText(assignment.values.front())
                                : text.substr(text.find('=') + 1));
        continue;
      }
    }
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
  if (options.settings.empty()) return out;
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
  return out;
}

ControllerOptions controllerOptionsFromJson(const nlohmann::json& value) {
  ControllerOptions options;
  // The older keys first, so that "set" wins on the same setting as `--set` did.
  for (const auto& [key, entry] : value.items()) {
    if (key == "set") continue;
    const SettingDescription* setting = legacyOptionSetting(key);
    if (setting == nullptr) throw std::invalid_argument("controller: unknown option '" + key + "'");
    if (setting->option_is_switch) {
      if (entry.get<bool>()) addSetting(options, optionAssignment(*setting, ""));
    } else if (setting->kind == SettingKind::integer) {
      addSetting(options, {setting->key, {static_cast<double>(entry.get<int>())}});
    } else {
      addSetting(options,
                 {setting->key,
                  std::vector<double>(static_cast<std::size_t>(settingValueCount(setting->kind)),
                                      entry.get<double>())});
    }
  }
  if (value.contains("set")) {
    const nlohmann::json& entry = value.at("set");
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
  }
  return options;
}

}  // namespace cmpcc::run
