#pragma once
/// @file
/// The perfect-tracking loop: the controller's next state is its own plan one step later. It
/// isolates the planner from the vehicle, for benchmarks, QP export and tests.

#include <functional>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/mpc/controller.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::run {

/// Called after every step with its index and the controller (plan, report, last QP).
using StepObserver = std::function<void(int step, const CmpccController& controller)>;

/// Flies `steps` planner steps from rest at the reference's start. Returns the controller's
/// statistics. Throws std::invalid_argument on invalid settings.
ControllerStatistics perfectTrackingLoop(const Trajectory& reference, const Corridor& corridor,
                                         const ControllerSettings& settings, int steps,
                                         const StepObserver& observer = {});

}  // namespace cmpcc::run
