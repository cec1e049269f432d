#include "cmpcc/sim/fault_injector.hpp"

#include <limits>

namespace cmpcc::sim {

bool odometryFaultActive(const OdometryFault& fault, double time, double planner_period) {
  const double length = fault.duration > 0.0 ? fault.duration : planner_period;
  return time >= fault.start_time && time < fault.start_time + length;
}

FaultInjector::FaultInjector(const FlightFaults& faults, double planner_period,
                             const OdometrySample& initial)
    : faults_(faults),
      planner_period_(planner_period),
      received_(initial),
      observed_(initial),
      corridor_swapped_(faults.corridor_swaps.size(), false),
      reference_swapped_(faults.reference_swaps.size(), false) {}

bool FaultInjector::applyFaults(double time, const OdometrySample& previous,
                                OdometrySample& sample) const {
  bool faulted = false;
  for (const OdometryFault& fault : faults_.odometry) {
    if (!odometryFaultActive(fault, time, planner_period_)) continue;
    faulted = true;
    switch (fault.kind) {
      case OdometryFaultKind::nan:
      case OdometryFaultKind::inf: {
        const double value = fault.kind == OdometryFaultKind::nan
                                 ? std::numeric_limits<double>::quiet_NaN()
                                 : std::numeric_limits<double>::infinity();
        sample.position.setConstant(value);
        sample.velocity.setConstant(value);
        sample.attitude.coeffs().setConstant(value);
        sample.angular_velocity.setConstant(value);
        break;
      }
      case OdometryFaultKind::dropout:
        sample = previous;
        break;
      case OdometryFaultKind::frozen: {
        const double stamp = sample.stamp;
        sample = previous;
        sample.stamp = stamp;
        break;
      }
    }
  }
  return faulted;
}

OdometrySample FaultInjector::plannerOdometry(double time, const OdometrySample& newest) {
  OdometrySample sample = newest;
  if (applyFaults(time, received_, sample)) ++faulted_steps_;
  received_ = sample;
  return sample;
}

OdometrySample FaultInjector::observedOdometry(double time, const OdometrySample& newest) {
  OdometrySample sample = newest;
  applyFaults(time, observed_, sample);
  observed_ = sample;
  return sample;
}

const CorridorSwap* FaultInjector::corridorSwapDue(double time) {
  for (std::size_t i = 0; i < corridor_swapped_.size(); ++i) {
    if (corridor_swapped_[i] || time < faults_.corridor_swaps[i].time) continue;
    corridor_swapped_[i] = true;
    return &faults_.corridor_swaps[i];
  }
  return nullptr;
}

const ReferenceSwap* FaultInjector::referenceSwapDue(double time) {
  for (std::size_t i = 0; i < reference_swapped_.size(); ++i) {
    if (reference_swapped_[i] || time < faults_.reference_swaps[i].time) continue;
    reference_swapped_[i] = true;
    return &faults_.reference_swaps[i];
  }
  return nullptr;
}

}  // namespace cmpcc::sim
