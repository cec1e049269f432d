#pragma once
/// @file
/// How the node chooses the commanded heading. CMPCC plans position only; the heading is free.

#include <Eigen/Core>
#include <string>

namespace cmpcc::node {

enum class YawMode {
  /// Hold the heading of the first odometry sample (default: a camera or LiDAR keeps pointing
  /// where it pointed at take-off; no yaw motion couples into the position loop).
  hold,
  /// Face the planned horizontal velocity; below `yaw_min_speed` keep the last heading (the
  /// direction of a near-zero velocity is noise). yaw_rate from the planned acceleration.
  velocity,
};
const char* toString(YawMode mode);
/// "hold" or "velocity"; throws std::invalid_argument naming the value otherwise.
YawMode parseYawMode(const std::string& text);

/// The heading of body x about world z from a unit quaternion (w, x, y, z), rad in (-pi, pi].
double yawOf(double w, double x, double y, double z);

/// Heading along the horizontal velocity and its rate (d/dt atan2(vy, vx) from the planned
/// acceleration). Returns false, leaving the outputs untouched, when the horizontal speed is
/// below `min_speed`.
bool velocityYaw(const Eigen::Vector3d& velocity, const Eigen::Vector3d& acceleration,
                 double min_speed, double& yaw, double& yaw_rate);

}  // namespace cmpcc::node
