#include "controller_flags.hpp"

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/mpc/controller_settings.hpp"
#include "cmpcc/mpc/settings_description.hpp"
#include "cmpcc/scenario/scenario_flight.hpp"

namespace cmpcc::cli {

namespace {

// "8,8,8" for a vector3, "0.005" else.
std::string valuesText(const std::vector<double>& values) {
  std::string text;
  for (const double value : values) text += (text.empty() ? "" : ",") + shortestNumberText(value);
  return text;
}

}  // namespace

void addControllerFlags(CLI::App& command, ControllerFlags& flags) {
  // A flight's default is not always the library's (ControllerSettings{}): the defaults shown are
  // those of a flight whose scenario states nothing (scenario::simulatedFlightDefaults), the
  // library's added where they differ.
  const ControllerSettings library;
  const ControllerSettings flight = scenario::simulatedFlightDefaults().cmpcc;
  for (const SettingDescription& setting : controllerSettingsDescription()) {
    if (setting.option == nullptr) continue;
    const std::string key = setting.key;
    const std::string option = std::string("--") + setting.option;
    const std::string flight_default = valuesText(settingValue(flight, setting));
    const std::string library_default = valuesText(settingValue(library, setting));
    const std::string defaults = flight_default == library_default
                                     ? "default " + flight_default
                                     : "default " + flight_default +
                                           " unless the scenario states its own, " +
                                           library_default + " in ControllerSettings";
    if (setting.option_is_switch) {
      const run::SettingAssignment written = run::optionAssignment(setting, "");
      command.add_flag(
          option, flags.switches[key],
          "sets " + run::settingAssignmentText(written) + " (the setting: " + setting.help + ")");
      continue;
    }
    const std::string unit = *setting.unit == '\0' ? "" : std::string(setting.unit) + ", ";
    const std::string values =
        setting.kind == SettingKind::vector3 ? "; one number for x, y, z or x,y,z" : "";
    command
        .add_option(option, flags.named[key],
                    std::string(setting.help) + " (" + unit + defaults + ", " + setting.rule +
                        values + "; the setting " + key + ")")
        ->check(CLI::Validator(
            [&setting](std::string& text) -> std::string {
              try {
                run::optionAssignment(setting, text);
              } catch (const std::invalid_argument& error) {
                return "value '" + text + "' rejected: " + error.what();
              }
              return {};
            },
            "VALUE"));
  }
  command
      .add_option("--set", flags.set,
                  "KEY=VALUE: any controller setting (`cmpcc settings` lists the keys and "
                  "ranges; VALUE a number, x,y,z for a vector, true/false for a flag), applied "
                  "after the options above; repeatable, the last of a key wins")
      ->type_size(1)
      ->allow_extra_args(false)
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            try {
              run::parseSettingAssignment(text);
            } catch (const std::invalid_argument& error) {
              return "value '" + text + "' rejected: " + error.what();
            }
            return {};
          },
          "KEY=VALUE"));
}

run::ControllerOptions controllerOptionsFrom(const ControllerFlags& flags) {
  run::ControllerOptions options;
  for (const auto& [key, given] : flags.switches) {
    if (given) run::addSetting(options, run::optionAssignment(*findSetting(key), ""));
  }
  for (const auto& [key, text] : flags.named) {
    if (!text.empty()) run::addSetting(options, run::optionAssignment(*findSetting(key), text));
  }
  for (const std::string& text : flags.set) {
    run::addSetting(options, run::parseSettingAssignment(text));
  }
  return options;
}

}  // namespace cmpcc::cli
