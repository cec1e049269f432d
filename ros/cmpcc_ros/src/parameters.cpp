#include "parameters.hpp"

#include <XmlRpcValue.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "cmpcc/mpc/settings_description.hpp"

namespace cmpcc_ros {

namespace {

std::string text(const XmlRpc::XmlRpcValue& value) {
  XmlRpc::XmlRpcValue copy = value;
  return copy.toXml().empty() ? "?" : [&] {
    std::ostringstream out;
    copy.write(out);
    return out.str();
  }();
}

[[noreturn]] void fail(const std::string& name, const XmlRpc::XmlRpcValue& value,
                       const std::string& why) {
  throw std::invalid_argument("parameter ~" + name + " = " + text(value) + ": " + why);
}

double number(const std::string& name, const XmlRpc::XmlRpcValue& value) {
  switch (value.getType()) {
    case XmlRpc::XmlRpcValue::TypeInt:
      return static_cast<double>(static_cast<int>(const_cast<XmlRpc::XmlRpcValue&>(value)));
    case XmlRpc::XmlRpcValue::TypeDouble:
      return static_cast<double>(const_cast<XmlRpc::XmlRpcValue&>(value));
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return static_cast<bool>(const_cast<XmlRpc::XmlRpcValue&>(value)) ? 1.0 : 0.0;
    default:
      fail(name, value, "expected a number");
  }
}

std::vector<double> numbers(const std::string& name, const XmlRpc::XmlRpcValue& value) {
  if (value.getType() != XmlRpc::XmlRpcValue::TypeArray) return {number(name, value)};
  std::vector<double> out;
  for (int i = 0; i < value.size(); ++i) {
    out.push_back(number(name, const_cast<XmlRpc::XmlRpcValue&>(value)[i]));
  }
  return out;
}

// Writes one setting, rewording the description's error with the parameter's name.
void set(cmpcc::ControllerSettings& settings, const cmpcc::SettingDescription& setting,
         const std::string& name, const XmlRpc::XmlRpcValue& value,
         const std::vector<double>& values) {
  try {
    cmpcc::setSetting(settings, setting, values);
  } catch (const std::invalid_argument& error) {
    fail(name, value, error.what());
  }
}

struct AuthorsBound {
  const char* key;  // the settings key it sets
  int index;        // into stateUpper/stateLower (-1: none)
};

}  // namespace

std::string parameterName(const std::string& key) {
  std::string name = key;
  std::replace(name.begin(), name.end(), '.', '/');
  return name;
}

const std::vector<NodeParameterInfo>& nodeParameterTable() {
  static const std::vector<NodeParameterInfo> table = {
      {"frame_id", "string", "world",
       "frame of odometry, reference, corridor and commands; odometry in another frame is "
       "rejected"},
      {"command_rate", "double", "100", "Hz of position_cmd; a multiple of 1 / mpc/dt"},
      {"tick_source", "string", "timer",
       "timer: a ROS timer at command_rate; odometry: each odometry stamp advances the clock "
       "(lock-step with cmpcc_sim_node, deterministic)"},
      {"yaw_mode", "string", "hold",
       "hold: the first odometry's heading; velocity: along the planned horizontal velocity"},
      {"yaw_min_speed", "double", "0.3", "m/s below which the velocity yaw mode keeps its heading"},
      {"scenario", "string", "",
       "a built-in scenario name or a scenario file: its reference, corridor and controller "
       "settings (as `cmpcc fly --scenario`)"},
      {"reference_file", "string", "",
       "a reference file in any format `cmpcc fly --reference` reads (instead of the topic)"},
      {"corridor_file", "string", "",
       "a corridor file in any format `cmpcc fly --corridor` reads (instead of the topic)"},
      {"publish_markers", "bool", "true", "publish the corridor and tube markers"},
  };
  return table;
}

const std::vector<AuthorsKey>& authorsKeyTable() {
  static const std::vector<AuthorsKey> table = {
      {"horizon", "mpc.horizon"},
      {"corridorConstrains", "mpc.tube_constraints (0 or 1)"},
      {"qVTheta", "mpc.progress_weight"},
      {"stateUpper / stateLower",
       "[x, vx, ax, y, vy, ay, z, vz, az, t, vt, at]: mpc.velocity_limit and "
       "mpc.acceleration_limit (symmetric, per axis), mpc.progress_rate_min / max, "
       "mpc.progress_acceleration_limit; position and t bounds are not used"},
      {"inputUpper / inputLower",
       "[jx, jy, jz, jt]: mpc.jerk_limit (symmetric) and mpc.progress_jerk_limit"},
  };
  return table;
}

void readControllerSettings(const ros::NodeHandle& private_node,
                            cmpcc::ControllerSettings& settings) {
  // The authors' keys first, so that a key of ours given as well is a conflict, not an override.
  std::vector<std::string> set_by_authors_keys;
  XmlRpc::XmlRpcValue value;
  const auto authors = [&](const char* name, const char* key, const std::vector<double>& values) {
    set(settings, *cmpcc::findSetting(key), name, value, values);
    set_by_authors_keys.push_back(key);
  };
  if (private_node.getParam("horizon", value)) {
    authors("horizon", "mpc.horizon", numbers("horizon", value));
  }
  if (private_node.getParam("corridorConstrains", value)) {
    authors("corridorConstrains", "mpc.tube_constraints", numbers("corridorConstrains", value));
  }
  if (private_node.getParam("qVTheta", value)) {
    authors("qVTheta", "mpc.progress_weight", numbers("qVTheta", value));
  }
  const auto symmetric = [&](const char* upper_name, const char* lower_name,
                             std::size_t expected) -> std::pair<std::vector<double>, bool> {
    XmlRpc::XmlRpcValue upper_value;
    XmlRpc::XmlRpcValue lower_value;
    const bool has_upper = private_node.getParam(upper_name, upper_value);
    const bool has_lower = private_node.getParam(lower_name, lower_value);
    if (!has_upper && !has_lower) return {{}, false};
    if (!has_upper || !has_lower) {
      fail(has_upper ? upper_name : lower_name, has_upper ? upper_value : lower_value,
           std::string("given without ~") + (has_upper ? lower_name : upper_name));
    }
    std::vector<double> upper = numbers(upper_name, upper_value);
    std::vector<double> lower = numbers(lower_name, lower_value);
    if (upper.size() != expected)
      fail(upper_name, upper_value, "expected " + std::to_string(expected) + " numbers");
    if (lower.size() != expected)
      fail(lower_name, lower_value, "expected " + std::to_string(expected) + " numbers");
    upper.insert(upper.end(), lower.begin(), lower.end());
    value = upper_value;
    return {upper, true};
  };
  const auto [state_bounds, has_state] = symmetric("stateUpper", "stateLower", 12);
  if (has_state) {
    // Per axis a the velocity is state 3a + 1 and the acceleration 3a + 2; our bounds are
    // symmetric, so an asymmetric pair is refused rather than silently widened.
    std::vector<double> velocity(3);
    std::vector<double> acceleration(3);
    for (int axis = 0; axis < 3; ++axis) {
      for (int derivative = 1; derivative <= 2; ++derivative) {
        const int index = 3 * axis + derivative;
        const double upper = state_bounds[static_cast<std::size_t>(index)];
        const double lower = state_bounds[static_cast<std::size_t>(12 + index)];
        if (upper != -lower) {
          fail("stateLower", value,
               "bound " + std::to_string(index) +
                   " is not the negative of stateUpper's (cmpcc's bounds "
                   "are symmetric)");
        }
        (derivative == 1 ? velocity : acceleration)[static_cast<std::size_t>(axis)] = upper;
      }
    }
    authors("stateUpper", "mpc.velocity_limit", velocity);
    authors("stateUpper", "mpc.acceleration_limit", acceleration);
    authors("stateUpper", "mpc.progress_rate_max", {state_bounds[10]});
    authors("stateLower", "mpc.progress_rate_min", {state_bounds[22]});
    if (state_bounds[11] != -state_bounds[23]) {
      fail("stateLower", value, "the bound of at is not the negative of stateUpper's");
    }
    authors("stateUpper", "mpc.progress_acceleration_limit", {state_bounds[11]});
  }
  const auto [input_bounds, has_input] = symmetric("inputUpper", "inputLower", 4);
  if (has_input) {
    for (int i = 0; i < 4; ++i) {
      if (input_bounds[static_cast<std::size_t>(i)] !=
          -input_bounds[static_cast<std::size_t>(4 + i)]) {
        fail("inputLower", value,
             "bound " + std::to_string(i) + " is not the negative of inputUpper's");
      }
    }
    authors("inputUpper", "mpc.jerk_limit", {input_bounds[0], input_bounds[1], input_bounds[2]});
    authors("inputUpper", "mpc.progress_jerk_limit", {input_bounds[3]});
  }

  for (const cmpcc::SettingDescription& setting : cmpcc::controllerSettingsDescription()) {
    const std::string name = parameterName(setting.key);
    if (!private_node.getParam(name, value)) continue;
    if (std::find(set_by_authors_keys.begin(), set_by_authors_keys.end(), setting.key) !=
        set_by_authors_keys.end()) {
      fail(name, value, "also set by an mpcParameters.yaml key; give one of the two");
    }
    set(settings, setting, name, value, numbers(name, value));
  }
  settings.validate();
}

void writeEffectiveSettings(const ros::NodeHandle& private_node,
                            const cmpcc::ControllerSettings& settings) {
  for (const cmpcc::SettingDescription& setting : cmpcc::controllerSettingsDescription()) {
    const std::vector<double> values = cmpcc::settingValue(settings, setting);
    XmlRpc::XmlRpcValue value;
    switch (setting.kind) {
      case cmpcc::SettingKind::integer:
        value = static_cast<int>(values[0]);
        break;
      case cmpcc::SettingKind::flag:
        value = values[0] != 0.0;
        break;
      case cmpcc::SettingKind::real:
        value = values[0];
        break;
      case cmpcc::SettingKind::vector3:
        value.setSize(3);
        for (int i = 0; i < 3; ++i) value[i] = values[static_cast<std::size_t>(i)];
        break;
    }
    private_node.setParam("effective/" + parameterName(setting.key), value);
  }
}

NodeParameters readNodeParameters(const ros::NodeHandle& private_node,
                                  const cmpcc::ControllerSettings& base) {
  NodeParameters parameters;
  parameters.node.controller = base;
  readControllerSettings(private_node, parameters.node.controller);
  private_node.param<std::string>("frame_id", parameters.frame_id, parameters.frame_id);
  private_node.param("command_rate", parameters.command_rate, parameters.command_rate);
  std::string tick_source = "timer";
  private_node.param<std::string>("tick_source", tick_source, tick_source);
  if (tick_source == "timer") {
    parameters.tick_source = TickSource::timer;
  } else if (tick_source == "odometry") {
    parameters.tick_source = TickSource::odometry;
  } else {
    throw std::invalid_argument("parameter ~tick_source = " + tick_source +
                                ": neither 'timer' nor 'odometry'");
  }
  std::string yaw_mode = "hold";
  private_node.param<std::string>("yaw_mode", yaw_mode, yaw_mode);
  try {
    parameters.node.yaw_mode = cmpcc::node::parseYawMode(yaw_mode);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string("parameter ~") + error.what());
  }
  private_node.param("yaw_min_speed", parameters.node.yaw_min_speed, parameters.node.yaw_min_speed);
  private_node.param<std::string>("scenario", parameters.scenario, "");
  private_node.param<std::string>("reference_file", parameters.reference_file, "");
  private_node.param<std::string>("corridor_file", parameters.corridor_file, "");
  private_node.param("publish_markers", parameters.publish_markers, true);
  if (!(std::isfinite(parameters.command_rate) && parameters.command_rate > 0.0 &&
        parameters.command_rate <= 1000.0)) {
    throw std::invalid_argument("parameter ~command_rate = " +
                                std::to_string(parameters.command_rate) + ": not in (0, 1000]");
  }
  const double ticks_per_step = parameters.command_rate * parameters.node.controller.mpc.dt;
  if (std::abs(ticks_per_step - std::round(ticks_per_step)) > 1e-9 || ticks_per_step < 0.5) {
    throw std::invalid_argument(
        "parameter ~command_rate = " + std::to_string(parameters.command_rate) +
        ": not a whole multiple of 1 / mpc/dt");
  }
  try {
    parameters.node.validate();
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string("parameter ~") + error.what());
  }
  return parameters;
}

}  // namespace cmpcc_ros
