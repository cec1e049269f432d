#pragma once
/// @file
/// The controller options of `cmpcc fly` and `cmpcc montecarlo` (and of the Python package's
/// `fly` and `montecarlo`): overrides of the scenario's ControllerSettings, each unset one
/// keeping the scenario's value. A study records them in its summary.json and puts them in every
/// run's replay command, so the replay flies the same controller.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cmpcc/mpc/controller_settings.hpp"
#include "cmpcc/mpc/settings_description.hpp"

namespace cmpcc::run {

/// One `--set KEY=VALUE`: a setting of controllerSettingsDescription()
/// (cmpcc/mpc/settings_description.hpp) and its values, as settingValue gives them (1 value, 3
/// for a vector3, a flag as 0 or 1).
struct SettingAssignment {
  std::string key;
  std::vector<double> values;
  bool operator==(const SettingAssignment& other) const {
    return key == other.key && values == other.values;
  }
};

/// The controller's settings a flight changes: one assignment per setting, kept in the order of
/// controllerSettingsDescription() (addSetting keeps it so), so that the arguments and the JSON
/// are the same however the assignments were given. A setting's own option (`--rho 0.01`,
/// `--no-tube`: SettingDescription::option) and `--set KEY=VALUE` are two spellings of one
/// assignment; the last given of a key wins.
struct ControllerOptions {
  std::vector<SettingAssignment> settings;

  bool empty() const { return settings.empty(); }
};

/// Parses "KEY=VALUE": VALUE a number, x,y,z for a vector3, true or false (or 1, 0) for a flag.
/// Throws std::invalid_argument naming the text, the key and the value when the key is unknown,
/// the value does not parse or setSetting rejects it (its range).
SettingAssignment parseSettingAssignment(const std::string& text);
/// "KEY=VALUE" as parseSettingAssignment reads it (numbers in the shortest round-trip form, a
/// flag as true or false).
std::string settingAssignmentText(const SettingAssignment& assignment);
/// The assignment `--OPTION TEXT` (or the switch `--OPTION`, whose TEXT is ignored) of a setting
/// with an option: a vector3's TEXT is one number for every axis (`--jerk-limit 30`) or x,y,z.
/// Throws std::invalid_argument as parseSettingAssignment (naming the setting and the value).
SettingAssignment optionAssignment(const SettingDescription& setting, const std::string& text);

/// Adds the assignment to options.settings, replacing an earlier one of the same key and
/// keeping the description's order. Throws std::invalid_argument (setSetting's message) when
/// the key is unknown or the values are not in its range.
void addSetting(ControllerOptions& options, const SettingAssignment& assignment);

/// The assignments written into `settings`.
void applyControllerOptions(const ControllerOptions& options, ControllerSettings& settings);

/// Throws std::invalid_argument naming the option and the settings field when the options,
/// applied to the default ControllerSettings, make them invalid (ControllerSettings::validate).
void validateControllerOptions(const ControllerOptions& options);

/// The `cmpcc fly` arguments that give these options ("--horizon", "40", "--no-tube", ...), one
/// assignment after the other: the setting's own option where it has one and can say the
/// value (a switch only its own value, a vector3 option any), else `--set KEY=VALUE`; numbers
/// in the shortest text that reads back to the same double.
std::vector<std::string> controllerArguments(const ControllerOptions& options);
/// The same joined by single spaces ("" for none).
std::string controllerArgumentsText(const ControllerOptions& options);

/// {"set": {"mpc.horizon": 40, "mpc.tube_constraints": false, ...}} ({} for none): a number, an
/// array of 3 for a vector3, a boolean for a flag.
nlohmann::json controllerOptionsJson(const ControllerOptions& options);
/// The inverse of controllerOptionsJson. Also reads the keys written before the options were
/// assignments (summary.json of older studies): an option's name with '_' for '-' ("rho": 0.01,
/// "jerk_limit": 30, "no_tube": true; false: not given) and "progress_rate_max" for --vt-max.
/// Throws nlohmann::json::exception on a wrong type and std::invalid_argument on an unknown key
/// (naming it) or a value out of the setting's range.
ControllerOptions controllerOptionsFromJson(const nlohmann::json& value);

}  // namespace cmpcc::run
