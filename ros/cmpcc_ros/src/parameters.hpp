#pragma once
// cmpcc_node's parameters. Every controller setting is a private parameter named by its key in the
// settings description (cmpcc/mpc/settings_description.hpp), dots as slashes: `~mpc/horizon`,
// `~solver/max_iterations`, `~acceleration_lag` (a list of 3). The keys of the authors'
// mpcParameters.yaml are accepted too (docs/ros.md). The node's own parameters are listed in
// nodeParameterTable(), the single place they are spelt.

#include <ros/ros.h>

#include <string>
#include <vector>

#include "cmpcc/mpc/controller_settings.hpp"
#include "cmpcc/node/controller_node.hpp"

namespace cmpcc_ros {

enum class TickSource {
  timer,     ///< a ROS timer at command_rate (real flight, or any simulator)
  odometry,  ///< each odometry stamp advances the clock (lock-step with cmpcc_sim_node)
};

struct NodeParameters {
  cmpcc::node::NodeSettings node;
  std::string frame_id = "world";
  double command_rate = 100.0;
  TickSource tick_source = TickSource::timer;
  std::string scenario;
  std::string reference_file;
  std::string corridor_file;
  bool publish_markers = true;
};

/// One of the node's own parameters, for the docs table (docs/ros.md) and its test.
struct NodeParameterInfo {
  const char* name;
  const char* type;
  const char* default_value;
  const char* help;
};
const std::vector<NodeParameterInfo>& nodeParameterTable();

/// The authors' mpcParameters.yaml key and the setting it sets.
struct AuthorsKey {
  const char* name;
  const char* meaning;
};
const std::vector<AuthorsKey>& authorsKeyTable();

/// Reads every parameter from `private_node` on top of `base` (the scenario's settings or the
/// library's defaults) and validates them. Throws std::invalid_argument naming the parameter and
/// its value.
NodeParameters readNodeParameters(const ros::NodeHandle& private_node,
                                  const cmpcc::ControllerSettings& base);

/// The controller settings part alone (used by readNodeParameters).
void readControllerSettings(const ros::NodeHandle& private_node,
                            cmpcc::ControllerSettings& settings);

/// Writes the settings the node flies with under ~effective/ (one parameter per setting, named as
/// the inputs), so a user sees what the scenario, the file and the defaults made of them.
void writeEffectiveSettings(const ros::NodeHandle& private_node,
                            const cmpcc::ControllerSettings& settings);

/// The ROS parameter name of a settings key: "mpc.horizon" -> "mpc/horizon".
std::string parameterName(const std::string& key);

}  // namespace cmpcc_ros
