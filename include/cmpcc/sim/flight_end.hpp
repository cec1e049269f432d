#pragma once
/// @file
/// When a closed-loop flight has reached its end: the rule of sim::runFlight and of every loop
/// that flies like it (cmpcc_sim_node, cmpcc::node::ControllerNode's completed flag).

#include <Eigen/Core>

#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::sim {

/// An open reference's end is reached when the vehicle is this close to its end point (m) and the
/// re-timing has reached the end.
inline constexpr double kEndReachedDistance = 0.25;

/// Whether a flight along `reference` has reached its end at a command tick: its `progress` (s,
/// the controller's reference time minus where it started) has covered `duration` (laps x lap
/// time, or the open reference's duration; 1 ns of rounding forgiven) and, on an open reference,
/// the vehicle's `position` is within kEndReachedDistance of the end point. Progress is the
/// baseline's clock or CMPCC's re-timing.
bool flightEndReached(const Trajectory& reference, double progress, double duration,
                      const Eigen::Vector3d& position);

}  // namespace cmpcc::sim
