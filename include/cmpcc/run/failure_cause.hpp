#pragma once
/// @file
/// Why a failed run of a study failed, by rules on its flight log (docs/decisions.md, "Failure
/// causes"): a solver or estimator fault, a disturbance beyond the vehicle's envelope (a hit that
/// cannot be stopped within the clearance, or a push the tilt cannot hold against), a corridor
/// with no room for the vehicle where it left, a collision before any corridor exit, a local
/// corridor's detour out of the global corridor, a local corridor's stop short of an obstacle, or
/// else the controller's own.

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/sim/flight_metrics.hpp"
#include "cmpcc/sim/flight_run.hpp"

namespace cmpcc::run {

enum class FailureCause {
  none,             ///< the run succeeded
  fault,            ///< the controller fell back (failed solves, rejected estimates, resets)
  beyond_envelope,  ///< the disturbance could not be stopped or held within the envelope
  no_room,          ///< the reference itself is within the vehicle's tracking error of the wall
  controller,       ///< everything else: the controller's own
  /// in contact with a true obstacle before leaving the corridor (or without): one not in the
  /// global map (planning::World::unmapped), which the corridor was not cut around
  collision,
  /// a local-corridor flight left the global corridor first on a detour of its local corridor
  /// around an obstacle the map does not know (the global corridor had no room beside it)
  detour,
  /// a local-corridor flight stopped short of an obstacle (no corridor, or a blocked one) and
  /// did not reach the end in time, without collision or exit
  stopped,
};
/// "none", "fault", "beyond_envelope", "no_room", "controller", "collision", "detour",
/// "stopped".
const char* toString(FailureCause cause);

/// Every cause of a failed run (all but none), in the order summaries list them.
inline constexpr FailureCause kFailureCauses[] = {
    FailureCause::beyond_envelope, FailureCause::no_room,   FailureCause::fault,
    FailureCause::controller,      FailureCause::collision, FailureCause::detour,
    FailureCause::stopped};

/// Clearance (m) of the reference below which the corridor leaves no room for the vehicle: the
/// undisturbed tracking error of CMPCC at 4 m/s on the planner's tracks (9 mm, rounded up).
constexpr double kNoRoomClearance = 0.01;

/// The cause of a flight's failure (none when it completed). `settings` are the flight's (its
/// true vehicle is the nominal one with the mismatch), `reference` and `corridor` what it flew.
FailureCause classifyFailure(const sim::FlightLog& log, const sim::FlightMetrics& metrics,
                             const sim::FlightSettings& settings, const Trajectory& reference,
                             const Corridor& corridor);

}  // namespace cmpcc::run
