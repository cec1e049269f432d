#pragma once
/// @file
/// Faults injected into a closed-loop flight, deterministically (same spec, same flight bit for
/// bit): what the planner receives from the odometry (NaN, Inf, a dropout, a frozen estimator),
/// a corridor or a reference swapped mid-flight, and a fixed solve latency. The odometry faults
/// act on the link from the odometry to the planner only: the flight controller's position loop
/// keeps its own feed (on a real vehicle it fuses the IMU), so what is tested is the planner.

#include <string>
#include <vector>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::sim {

enum class OdometryFaultKind {
  nan,      ///< every value of the sample is NaN (stamp kept)
  inf,      ///< every value of the sample is +Inf (stamp kept)
  dropout,  ///< no sample arrives: the planner's newest stays the one before the fault
  frozen,   ///< a stuck estimator: the values at the fault's start, stamped as new samples
};
const char* toString(OdometryFaultKind kind);
/// "nan", "inf", "dropout", "frozen"; throws std::invalid_argument naming the text otherwise.
OdometryFaultKind odometryFaultKindFrom(const std::string& text);

/// Acts on every planner step at flight time t with start_time <= t < start_time + duration;
/// duration 0 on the one planner step in [start_time, start_time + planner period).
struct OdometryFault {
  OdometryFaultKind kind = OdometryFaultKind::nan;
  double start_time = 0.0;  ///< s, >= 0
  double duration = 0.0;    ///< s, >= 0
};

/// From `time` (s) on, the controller plans in `corridor` (CmpccController::replaceCorridor) and
/// the log's clearance is measured to it.
struct CorridorSwap {
  double time = 0.0;
  Corridor corridor;
};

/// From `time` (s) on, the controller (CmpccController::replaceReference) or the baseline flies
/// `reference`, and the log's tracking error is measured to it.
struct ReferenceSwap {
  double time = 0.0;
  Trajectory reference;
};

struct FlightFaults {
  std::vector<OdometryFault> odometry;
  std::vector<CorridorSwap> corridor_swaps;
  std::vector<ReferenceSwap> reference_swaps;
  /// s, >= 0: every plan becomes usable this long after its planner step started (a fixed,
  /// simulated solve time). While a plan is pending the planner is busy: a planner step that
  /// falls due then is skipped (FlightLog::skipped_planner_steps), as on a single planner thread.
  double solve_latency = 0.0;

  /// Throws std::invalid_argument naming the entry (e.g. "faults.odometry[1].duration") and the
  /// value: negative or non-finite times, an empty corridor.
  void validate() const;
  bool empty() const {
    return odometry.empty() && corridor_swaps.empty() && reference_swaps.empty() &&
           solve_latency == 0.0;
  }
};

}  // namespace cmpcc::sim
