#pragma once
/// @file
/// The injected faults of a flight (FlightFaults) as the loop meets them: the odometry sample the
/// planner receives, changed by the odometry faults active at its step; the corridor and
/// reference swaps once their time has come; the injected solve latency.

#include <cstddef>
#include <vector>

#include "cmpcc/sim/flight_faults.hpp"
#include "cmpcc/sim/odometry.hpp"

namespace cmpcc::sim {

/// Whether `fault` acts on a planner step at `time` (s): start_time <= time < start_time +
/// duration, a duration of 0 meaning one planner period.
bool odometryFaultActive(const OdometryFault& fault, double time, double planner_period);

class FaultInjector {
 public:
  /// `faults` must outlive the injector. `planner_period` (s) is the window of a fault of
  /// duration 0; `initial` counts as the sample the planner received before its first step (what
  /// a dropout or a frozen estimator at the first step repeats).
  FaultInjector(const FlightFaults& faults, double planner_period, const OdometrySample& initial);

  /// The sample the planner receives at its step at `time` from the odometry's `newest`: NaN or
  /// Inf values (stamp kept), the previous received sample (dropout), the previous values with
  /// the new stamp (frozen), in the order of the faults. Counts the steps a fault changed.
  OdometrySample plannerOdometry(double time, const OdometrySample& newest);
  long faultedOdometrySteps() const { return faulted_steps_; }
  /// The same faults on the odometry the controller's observer takes between planner steps
  /// (disturbance_observer.odometry_rate): its own previous sample for a dropout or a frozen
  /// estimator, not counted.
  OdometrySample observedOdometry(double time, const OdometrySample& newest);

  /// The first swap (in the order of FlightFaults) whose time has come by `time` and that has not
  /// been returned yet, or null; each swap is returned once.
  const CorridorSwap* corridorSwapDue(double time);
  const ReferenceSwap* referenceSwapDue(double time);

  /// s: how long after its planner step every plan becomes usable.
  double solveLatency() const { return faults_.solve_latency; }

 private:
  const FlightFaults& faults_;
  double planner_period_;
  // The faults at `time` applied to `newest`, `previous` the last sample received; true when one
  // acted.
  bool applyFaults(double time, const OdometrySample& previous, OdometrySample& sample) const;

  OdometrySample received_;
  OdometrySample observed_;
  long faulted_steps_ = 0;
  std::vector<bool> corridor_swapped_;
  std::vector<bool> reference_swapped_;
};

}  // namespace cmpcc::sim
