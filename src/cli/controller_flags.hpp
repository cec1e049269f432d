#pragma once
// The controller options of `cmpcc fly` and `cmpcc montecarlo` (run::ControllerOptions), one
// registration for both commands so that their names, help and checks cannot drift apart.

#include <CLI/CLI.hpp>
#include <map>
#include <string>
#include <vector>

#include "cmpcc/run/controller_options.hpp"

namespace cmpcc::cli {

/// The options as CLI11 reads them.
struct ControllerFlags {
  /// `--set KEY=VALUE`, each checked by run::parseSettingAssignment.
  std::vector<std::string> set;
  /// The value text of each setting's own option (SettingDescription::option) by setting key;
  /// empty: not given.
  std::map<std::string, std::string> named;
  /// Whether each setting's own switch (SettingDescription::option_is_switch) was given.
  std::map<std::string, bool> switches;
};

/// Adds an option for every setting of controllerSettingsDescription() that names one (--rho,
/// --horizon, --no-tube, --max-iterations, ...: its help, unit, default and range from the
/// description), and the generic --set KEY=VALUE (repeatable) for any setting.
void addControllerFlags(CLI::App& command, ControllerFlags& flags);

/// The named options first, then the --set assignments in the order given (the last of a key
/// wins).
run::ControllerOptions controllerOptionsFrom(const ControllerFlags& flags);

}  // namespace cmpcc::cli
