#pragma once
/// @file
/// An obstacle that moves: a ball seen at one instant with the velocity it keeps. The local
/// corridor modes keep each stage of the plan clear of where the ball will be at that stage's
/// time, instead of treating the ball's whole path as a wall (docs/decisions.md, "Moving
/// obstacles: one side, one row per stage").
///
/// Units: metres, seconds; world frame.

#include <Eigen/Core>

namespace cmpcc::local {

/// Most moving obstacles a controller keeps (a fixed capacity: set-up free of the settings).
inline constexpr int kMaxMovingObstacles = 16;
/// A stage gets an obstacle's row when the gap between its linearisation point and the ball is
/// below this (m): a farther ball cannot bind before the next step, as a stage moves a few
/// decimetres between steps at the speeds flown, and the rows stay within the tube's capacity.
inline constexpr double kMovingObstacleRange = 1.5;

struct MovingObstacle {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();    ///< at `stamp` (m).
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< constant (m/s).
  double radius = 0.0;                                 ///< ball holding the obstacle (m).
  double stamp = 0.0;                                  ///< when it was at `center` (s).

  Eigen::Vector3d centerAt(double time) const { return center + velocity * (time - stamp); }
};

}  // namespace cmpcc::local
