#pragma once
/// @file
/// The perfect-tracking loop: the controller's next state is its own plan one step later. It
/// isolates the planner from the vehicle, for benchmarks, QP export and tests.

#include <functional>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/mpc/controller.hpp"
#include "cmpcc/mpc/step_profile.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::run {

/// Called after every step with its index, the controller (plan, report, last QP) and the
/// step's thread CPU time in us (CLOCK_THREAD_CPUTIME_ID around CmpccController::step).
using StepObserver =
    std::function<void(int step, const CmpccController& controller, double step_cpu_us)>;

/// Flies `steps` planner steps from rest at the reference's start. Returns the controller's
/// statistics. With `profile`, the controller fills it at every step (read it in the observer).
/// Throws std::invalid_argument on invalid settings.
ControllerStatistics perfectTrackingLoop(const Trajectory& reference, const Corridor& corridor,
                                         const ControllerSettings& settings, int steps,
                                         const StepObserver& observer = {},
                                         StepProfile* profile = nullptr);

}  // namespace cmpcc::run
