#pragma once
/// @file
/// The command a trajectory controller (e.g. CMPCC) sends to the vehicle's position loop.

#include <Eigen/Core>

namespace cmpcc::sim {

/// Desired position, velocity, acceleration feed-forward (all world frame, z up) and heading.
struct PositionCommand {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      ///< m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      ///< m/s
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  ///< m/s^2, without gravity
  double yaw = 0.0;  ///< rad, heading of body x about world z (counter-clockwise from world x)
};

}  // namespace cmpcc::sim
