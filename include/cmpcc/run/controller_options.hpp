#pragma once
/// @file
/// The controller options of `cmpcc fly` and `cmpcc montecarlo` (and of the Python package's
/// `fly` and `montecarlo`): overrides of the scenario's ControllerSettings, each unset one
/// keeping the scenario's value. A study records them in its summary.json and puts them in every
/// run's replay command, so the replay flies the same controller.

#include <nlohmann/json.hpp>
#include <optional>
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

struct ControllerOptions {
  std::optional<double> rho;  ///< MpcSettings::progress_weight (`--rho`)
  std::optional<int> horizon;
  std::optional<double> progress_rate_max;  ///< `--vt-max`
  std::optional<double> jerk_limit;         ///< the bound of x, y and z
  std::optional<double> observer_gain;
  std::optional<double> progress_rate_weight;
  std::optional<double> clock_weight;
  std::optional<double> tube_margin;
  std::optional<double> tube_slack_weight;
  bool no_observer = false;
  bool no_lag_compensation = false;
  bool hard_tube = false;
  bool no_tube = false;
  /// `--set KEY=VALUE`, applied through setSetting after the options above: one per key, in the
  /// order of controllerSettingsDescription() (addSetting keeps it so), so that the arguments
  /// and the JSON are the same however the assignments were given.
  std::vector<SettingAssignment> settings;

  bool empty() const;
};

/// Parses "KEY=VALUE": VALUE a number, x,y,z for a vector3, true or false (or 1, 0) for a flag.
/// Throws std::invalid_argument naming the text, the key and the value when the key is unknown,
/// the value does not parse or setSetting rejects it (its range).
SettingAssignment parseSettingAssignment(const std::string& text);
/// "KEY=VALUE" as parseSettingAssignment reads it (numbers in the shortest round-trip form, a
/// flag as true or false).
std::string settingAssignmentText(const SettingAssignment& assignment);
/// Adds the assignment to options.settings, replacing an earlier one of the same key and
/// keeping the description's order. Throws std::invalid_argument (setSetting's message) when
/// the key is unknown or the values are not in its range.
void addSetting(ControllerOptions& options, const SettingAssignment& assignment);

/// The options written into `settings` (the `--set` assignments last).
void applyControllerOptions(const ControllerOptions& options, ControllerSettings& settings);

/// Throws std::invalid_argument naming the option and the settings field when the options,
/// applied to the default ControllerSettings, make them invalid (ControllerSettings::validate).
void validateControllerOptions(const ControllerOptions& options);

/// The `cmpcc fly` arguments that give these options ("--horizon", "40", "--no-tube", ...), in
/// a fixed order, numbers in the shortest text that reads back to the same double.
std::vector<std::string> controllerArguments(const ControllerOptions& options);
/// The same joined by single spaces ("" for none).
std::string controllerArgumentsText(const ControllerOptions& options);

/// {"horizon": 40, "no_tube": true, "set": {"solver.max_iterations": 30}, ...}: only the options
/// that are set ("set": a number, an array of 3 for a vector3, a boolean for a flag).
nlohmann::json controllerOptionsJson(const ControllerOptions& options);
/// The inverse of controllerOptionsJson. Throws nlohmann::json::exception on a wrong type and
/// std::invalid_argument on an unknown key (naming it).
ControllerOptions controllerOptionsFromJson(const nlohmann::json& value);

}  // namespace cmpcc::run
