#pragma once
/// @file
/// Why a failed run of a study failed, by rules on its flight log (docs/decisions.md, "Failure
/// causes"): a solver or estimator fault, a disturbance beyond the vehicle's envelope (a hit that
/// cannot be stopped within the clearance, or a push the tilt cannot hold against), a corridor
/// with no room for the vehicle where it left, a collision inside the corridor, or else the
/// controller's own.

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
  /// in contact with a true obstacle without leaving the corridor: one not in the global map
  /// (planning::World::unmapped), which the corridor was not cut around
  collision,
};
/// "none", "fault", "beyond_envelope", "no_room", "controller", "collision".
const char* toString(FailureCause cause);

/// Clearance (m) of the reference below which the corridor leaves no room for the vehicle: the
/// undisturbed tracking error of CMPCC at 4 m/s on the planner's tracks (9 mm, rounded up).
constexpr double kNoRoomClearance = 0.01;

/// The cause of a flight's failure (none when it completed). `settings` are the flight's (its
/// true vehicle is the nominal one with the mismatch), `reference` and `corridor` what it flew.
FailureCause classifyFailure(const sim::FlightLog& log, const sim::FlightMetrics& metrics,
                             const sim::FlightSettings& settings, const Trajectory& reference,
                             const Corridor& corridor);

}  // namespace cmpcc::run
