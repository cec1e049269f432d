#include "cmpcc/run/controller_options.hpp"

#include "cmpcc/io/number_text.hpp"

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
    {"no_envelope", "--no-envelope", &ControllerOptions::no_envelope},
    {"hard_tube", "--hard-tube", &ControllerOptions::hard_tube},
    {"no_tube", "--no-tube", &ControllerOptions::no_tube},
};

}  // namespace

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
  if (options.no_envelope) settings.envelope.enabled = false;
  if (options.progress_rate_weight) mpc.progress_rate_weight = *options.progress_rate_weight;
  if (options.tube_margin) mpc.tube_margin = *options.tube_margin;
  if (options.clock_weight) mpc.clock_weight = *options.clock_weight;
  if (options.tube_slack_weight) mpc.tube_slack_weight = *options.tube_slack_weight;
  if (options.hard_tube) mpc.soft_tube = false;
  if (options.no_tube) mpc.tube_constraints = false;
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
      arguments.push_back(io::shortestNumberText(*value));
    }
  }
  for (const SwitchOption& option : kSwitchOptions) {
    if (options.*option.field) arguments.push_back(option.flag);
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
  return out;
}

ControllerOptions controllerOptionsFromJson(const nlohmann::json& value) {
  ControllerOptions options;
  for (const auto& [key, entry] : value.items()) {
    if (key == "horizon") {
      options.horizon = entry.get<int>();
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
