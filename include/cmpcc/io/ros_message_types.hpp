#pragma once
/// @file
/// The ROS 1 message types a flight's bag holds: name, MD5 and full definition, as a bag's
/// connection record needs them.

#include <vector>

namespace cmpcc::io {

/// One message type as ROS 1 describes it on a connection.
struct RosMessageType {
  const char* name;  ///< package/Type, e.g. "nav_msgs/Odometry"
  /// ROS's MD5 of the type (genmsg's compute_md5: the definition without comments, the
  /// constants first, each nested type replaced by its own MD5).
  const char* md5;
  /// The full definition as `gendeps --cat` (genmsg's compute_full_text) gives it: the type's
  /// .msg, then for each type it uses, a line of 80 '=', "MSG: package/Type" and its .msg.
  const char* definition;
};

const RosMessageType& odometryType();         ///< nav_msgs/Odometry
const RosMessageType& positionCommandType();  ///< quadrotor_msgs/PositionCommand (the authors')
const RosMessageType& pathType();             ///< nav_msgs/Path
const RosMessageType& markerArrayType();      ///< visualization_msgs/MarkerArray
const RosMessageType& tfMessageType();        ///< tf2_msgs/TFMessage
/// All of the above, in that order.
std::vector<const RosMessageType*> rosMessageTypes();

}  // namespace cmpcc::io
