#include "controller_flags.hpp"

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/mpc/controller_settings.hpp"
#include "cmpcc/mpc/settings_description.hpp"
#include "option_checks.hpp"

namespace cmpcc::cli {

namespace {

template <class Value>
CLI::Validator mpcField(std::function<void(MpcSettings&, Value)> assign) {
  return validatedBy<MpcSettings, Value>(std::move(assign));
}

}  // namespace

void addControllerFlags(CLI::App& command, ControllerFlags& flags) {
  command.add_option("--rho", flags.rho, "progress weight (default 0.005)")
      ->check(mpcField<double>([](MpcSettings& s, double v) { s.progress_weight = v; }));
  command.add_option("--horizon", flags.horizon, "MPC stages N (default 20)")
      ->check(mpcField<int>([](MpcSettings& s, int v) { s.horizon = v; }));
  command
      .add_option("--vt-max", flags.progress_rate_max,
                  "upper bound of the progress rate vt (default 1.1; the authors' 1)")
      ->check(mpcField<double>([](MpcSettings& s, double v) { s.progress_rate_max = v; }));
  command
      .add_option("--jerk-limit", flags.jerk_limit,
                  "jerk bound of x, y, z (m/s^3; default: the scenario's, else 8)")
      ->check(mpcField<double>([](MpcSettings& s, double v) { s.jerk_limit.setConstant(v); }));
  command
      .add_option("--observer-gain", flags.observer_gain,
                  "gain of the disturbance observer per step, in (0, 1] (default 0.5)")
      ->check(validatedBy<DisturbanceObserverSettings, double>(
          [](DisturbanceObserverSettings& s, double v) { s.gain = v; }));
  command.add_flag("--no-observer", flags.no_observer,
                   "no disturbance estimate: feed-forward the planned acceleration (the paper)");
  command
      .add_option("--progress-rate-weight", flags.progress_rate_weight,
                  "weight of (vt - 1)^2 per stage: keep the reference's clock (default 0.1; 0: "
                  "the paper's linear progress term alone)")
      ->check(mpcField<double>([](MpcSettings& s, double v) { s.progress_rate_weight = v; }));
  command
      .add_option("--clock-weight", flags.clock_weight,
                  "weight of (t - reference clock)^2 per stage: make up a lag (default 0.5; 0: "
                  "off)")
      ->check(mpcField<double>([](MpcSettings& s, double v) { s.clock_weight = v; }));
  command
      .add_option("--tube-margin", flags.tube_margin,
                  "safety margin the plan keeps inside the corridor (m, default 0.05)")
      ->check(mpcField<double>([](MpcSettings& s, double v) { s.tube_margin = v; }));
  command.add_flag("--no-lag-compensation", flags.no_lag_compensation,
                   "command the planned acceleration without leading it by the vehicle's "
                   "inner-loop lag (the paper)");
  command
      .add_option("--tube-slack-weight", flags.tube_slack_weight,
                  "penalty per metre of tube violation per stage (default 100)")
      ->check(mpcField<double>([](MpcSettings& s, double v) { s.tube_slack_weight = v; }));
  command.add_flag("--hard-tube", flags.hard_tube, "no slacks on the tube (the paper's QP)");
  command.add_flag("--no-tube", flags.no_tube, "no tube constraints at all");
  for (const SettingDescription& setting : controllerSettingsDescription()) {
    if (setting.option == nullptr) continue;
    const std::string key = setting.key;
    std::string values;
    for (const double value : settingValue(ControllerSettings{}, setting)) {
      values += (values.empty() ? "" : ",") + shortestNumberText(value);
    }
    const std::string unit = *setting.unit == '\0' ? "" : std::string(setting.unit) + ", ";
    command
        .add_option(std::string("--") + setting.option, flags.named[key],
                    std::string(setting.help) + " (" + unit + "default " + values + ", " +
                        setting.rule + "; the setting " + key + ")")
        ->check(CLI::Validator(
            [key](std::string& text) -> std::string {
              try {
                run::parseSettingAssignment(key + "=" + text);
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
  if (flags.rho >= 0.0) options.rho = flags.rho;
  if (flags.horizon > 0) options.horizon = flags.horizon;
  if (flags.progress_rate_max > 0.0) options.progress_rate_max = flags.progress_rate_max;
  if (flags.jerk_limit > 0.0) options.jerk_limit = flags.jerk_limit;
  if (flags.observer_gain > 0.0) options.observer_gain = flags.observer_gain;
  if (flags.progress_rate_weight >= 0.0) options.progress_rate_weight = flags.progress_rate_weight;
  if (flags.clock_weight >= 0.0) options.clock_weight = flags.clock_weight;
  if (flags.tube_margin >= 0.0) options.tube_margin = flags.tube_margin;
  if (flags.tube_slack_weight > 0.0) options.tube_slack_weight = flags.tube_slack_weight;
  options.no_observer = flags.no_observer;
  options.no_lag_compensation = flags.no_lag_compensation;
  options.hard_tube = flags.hard_tube;
  options.no_tube = flags.no_tube;
  for (const auto& [key, text] : flags.named) {
    if (!text.empty()) run::addSetting(options, run::parseSettingAssignment(key + "=" + text));
  }
  for (const std::string& text : flags.set) {
    run::addSetting(options, run::parseSettingAssignment(text));
  }
  return options;
}

}  // namespace cmpcc::cli
