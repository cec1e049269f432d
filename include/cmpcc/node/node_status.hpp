#pragma once
/// @file
/// What a flight-stack node reports about itself: inputs received, the latest step, counts, and
/// why it is not flying its own plan when it is not. Plain data; text fields are static strings.

#include <cstdint>

#include "cmpcc/mpc/controller.hpp"
#include "cmpcc/node/flight_command.hpp"

namespace cmpcc::node {

enum class NodeState {
  waiting,    ///< a reference, a corridor or odometry is missing (`waiting_for` says which)
  hovering,   ///< odometry but no reference or corridor yet: holding the first measured position
  flying,     ///< the latest step used its own solve
  fallback,   ///< the latest step did not: the previous plan or a stop (`reason` says why)
  completed,  ///< an open reference's end was reached
};
const char* toString(NodeState state);

struct NodeStatus {
  NodeState state = NodeState::waiting;
  /// "reference", "corridor", "odometry" (the first missing, in that order), or "" when none is.
  const char* waiting_for = "odometry";
  /// Why the latest step fell back (FailureReason's text), or why odometry was last rejected
  /// before the controller saw it; "" when nothing went wrong.
  const char* reason = "";
  TrajectoryFlag flag = TrajectoryFlag::empty;
  /// The latest step's report (valid once `steps` > 0).
  StepReport last_step;
  ControllerStatistics controller;
  std::int64_t steps = 0;
  std::int64_t odometry_received = 0;
  /// Odometry the node dropped before the controller (a wrong frame): the controller's own
  /// rejections (NaN, stale, frozen) are in `controller.rejected_estimates`.
  std::int64_t odometry_rejected = 0;
  std::int64_t references_received = 0;
  std::int64_t corridors_received = 0;
  /// Inputs refused as invalid (a malformed path or corridor): the previous one stays in use.
  std::int64_t inputs_refused = 0;
};

}  // namespace cmpcc::node
