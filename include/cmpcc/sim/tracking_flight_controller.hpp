#pragma once
/// @file
/// The tracking-only baseline as the controller of a closed-loop flight: no planner, the command
/// is the reference at t = reference start + flight time (wrapped on a closed reference; past an
/// open reference's end its end point at rest).

#include "cmpcc/sim/flight_controller.hpp"

namespace cmpcc::sim {

class TrackingFlightController final : public FlightController {
 public:
  /// `reference` must outlive the controller.
  explicit TrackingFlightController(const Trajectory& reference);

  bool hasPlanner() const override { return false; }
  bool plannerBusy() const override { return false; }
  /// Not called (no planner): an empty timing.
  PlannerTiming plan(double time, const OdometrySample& odometry, double injected_latency) override;
  void releasePlan(double) override {}
  bool takesOdometrySamples() const override { return false; }
  void observe(double, const OdometrySample&) override {}
  FlightCommand command(double time, const PositionCommand& held) const override;
  void annotateTick(FlightTick&) const override {}
  void snapshotPlan(PlanSnapshot&) const override {}
  /// The first reference's start: the clock runs from there, swaps or not.
  double progressOrigin() const override { return progress_origin_; }
  void replaceCorridor(const Corridor&) override {}
  void replaceReference(const Trajectory& reference) override { reference_ = &reference; }
  bool needsScans() const override { return false; }
  void receiveScan(RangeScan&) override {}
  ControllerStatistics statistics() const override { return {}; }

 private:
  const Trajectory* reference_;
  double progress_origin_;
};

}  // namespace cmpcc::sim
