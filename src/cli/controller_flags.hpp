#pragma once
// The controller options of `cmpcc fly` and `cmpcc montecarlo` (run::ControllerOptions), one
// registration for both commands so that their names, help and checks cannot drift apart.

#include <CLI/CLI.hpp>
#include <map>
#include <string>
#include <vector>

#include "cmpcc/run/controller_options.hpp"

namespace cmpcc::cli {

/// The options as CLI11 reads them: a number below its range (or 0 for --horizon) is "not given".
struct ControllerFlags {
  double rho = -1.0;
  int horizon = 0;
  double progress_rate_max = -1.0;
  double jerk_limit = -1.0;
  double observer_gain = -1.0;
  double progress_rate_weight = -1.0;
  double clock_weight = -1.0;
  double tube_margin = -1.0;
  double tube_slack_weight = -1.0;
  bool no_observer = false;
  bool no_lag_compensation = false;
  bool hard_tube = false;
  bool no_tube = false;
  /// `--set KEY=VALUE`, each checked by run::parseSettingAssignment.
  std::vector<std::string> set;
  /// The value text of each setting's own option (SettingDescription::option) by setting key;
  /// empty: not given.
  std::map<std::string, std::string> named;
};

/// Adds --rho, --horizon, --vt-max, --jerk-limit, --observer-gain, --no-observer,
/// --progress-rate-weight, --clock-weight, --tube-margin, --no-lag-compensation,
/// --tube-slack-weight, --hard-tube and --no-tube, each checked by the settings' validate(), an
/// option for every setting of controllerSettingsDescription() that names one (its help, unit,
/// default and range from the description), and the generic --set KEY=VALUE (repeatable) for any
/// setting.
void addControllerFlags(CLI::App& command, ControllerFlags& flags);

run::ControllerOptions controllerOptionsFrom(const ControllerFlags& flags);

}  // namespace cmpcc::cli
