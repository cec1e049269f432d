#pragma once
/// @file
/// CMPCC as the controller of a closed-loop flight: CmpccController planning every mpc.dt on the
/// odometry the planner receives, a plan usable only after its (injected, optionally measured)
/// solve latency, the command sampled from the flown plan, and in the local corridor modes the
/// range sensor's latest scan as the controller's point cloud.

#include <memory>

#include "cmpcc/mpc/controller.hpp"
#include "cmpcc/mpc/trajectory_plan.hpp"
#include "cmpcc/sim/flight_controller.hpp"
#include "cmpcc/sim/local_cloud.hpp"

namespace cmpcc::sim {

class CmpccFlightController final : public FlightController {
 public:
  /// Plans with settings.cmpcc (in the local modes as localFlightControllerSettings adapts them
  /// to the vehicle, the sensor and the known world); settings.apply_solve_latency adds each
  /// step's measured time to its plan's latency. `reference` and `corridor` must outlive the
  /// controller.
  CmpccFlightController(const Trajectory& reference, const Corridor& corridor,
                        const FlightSettings& settings);

  bool hasPlanner() const override { return true; }
  bool plannerBusy() const override { return has_pending_; }
  PlannerTiming plan(double time, const OdometrySample& odometry, double injected_latency) override;
  void releasePlan(double time) override;
  bool takesOdometrySamples() const override { return odometry_rate_observer_; }
  void observe(double time, const OdometrySample& odometry) override;
  FlightCommand command(double time, const PositionCommand& held) const override;
  void annotateTick(FlightTick& tick) const override;
  void snapshotPlan(PlanSnapshot& snapshot) const override;
  double progressOrigin() const override { return progress_origin_; }
  void replaceCorridor(const Corridor& corridor) override;
  void replaceReference(const Trajectory& reference) override;
  bool needsScans() const override { return local_corridor_; }
  void receiveScan(RangeScan& scan) override;
  ControllerStatistics statistics() const override { return controller_.statistics(); }

  const CmpccController& controller() const { return controller_; }

 private:
  CmpccController controller_;
  bool apply_solve_latency_ = false;
  bool local_corridor_ = false;
  bool odometry_rate_observer_ = false;
  TrajectoryPlan active_;
  TrajectoryPlan pending_;
  double pending_ready_ = 0.0;
  bool has_pending_ = false;
  bool has_active_ = false;
  double progress_origin_ = 0.0;
  bool origin_known_ = false;
  /// The latest planner step's fields of a tick (annotateTick).
  FlightTick latest_;
  /// Local modes: the cloud made from the delivered scans, kept for as long as the controller
  /// holds a view of its points.
  std::unique_ptr<LocalCloud> cloud_;
};

}  // namespace cmpcc::sim
