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

namespace cmpcc::run {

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
  bool no_envelope = false;  ///< ControllerSettings::envelope off (`--no-envelope`)
  bool hard_tube = false;
  bool no_tube = false;

  bool empty() const;
};

/// The options written into `settings`.
void applyControllerOptions(const ControllerOptions& options, ControllerSettings& settings);

/// Throws std::invalid_argument naming the option and the settings field when the options,
/// applied to the default ControllerSettings, make them invalid (ControllerSettings::validate).
void validateControllerOptions(const ControllerOptions& options);

/// The `cmpcc fly` arguments that give these options ("--horizon", "40", "--no-tube", ...), in
/// a fixed order, numbers in the shortest text that reads back to the same double.
std::vector<std::string> controllerArguments(const ControllerOptions& options);
/// The same joined by single spaces ("" for none).
std::string controllerArgumentsText(const ControllerOptions& options);

/// {"horizon": 40, "no_tube": true, ...}: only the options that are set.
nlohmann::json controllerOptionsJson(const ControllerOptions& options);
/// The inverse of controllerOptionsJson. Throws nlohmann::json::exception on a wrong type and
/// std::invalid_argument on an unknown key (naming it).
ControllerOptions controllerOptionsFromJson(const nlohmann::json& value);

}  // namespace cmpcc::run
