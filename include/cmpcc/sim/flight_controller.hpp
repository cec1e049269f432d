#pragma once
/// @file
/// The trajectory controller a closed-loop flight (sim::runFlight) drives, behind one interface
/// so that the loop does not ask which one flies: CMPCC (CmpccFlightController) or the
/// tracking-only baseline (TrackingFlightController).
///
/// Per simulator step the loop calls, in this order: at the planner rate, when hasPlanner(),
/// plan() unless plannerBusy(); then releasePlan(); at the command rate command() and (through
/// the recorder) annotateTick(). Swaps and delivered range scans come as they happen.

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/mpc/controller.hpp"
#include "cmpcc/sim/flight_run.hpp"
#include "cmpcc/sim/odometry.hpp"
#include "cmpcc/sim/position_command.hpp"
#include "cmpcc/sim/range_sensor.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::sim {

/// The command of one command tick and where on the reference it is (FlightTick's fields).
struct FlightCommand {
  PositionCommand setpoint;
  /// The controller's re-timing t (unwrapped; the baseline: flight time + reference start).
  double reference_time = 0.0;
  double progress_rate = 1.0;
};

class FlightController {
 public:
  virtual ~FlightController() = default;

  /// Whether the controller plans at the planner rate on the odometry (the baseline only follows
  /// its clock: it neither plans nor reads the odometry, so no odometry fault reaches it).
  virtual bool hasPlanner() const = 0;
  /// A plan is still pending (its solve latency has not passed): a planner step that falls due
  /// now does not start (FlightLog::skipped_planner_steps), as on a single planner thread.
  virtual bool plannerBusy() const = 0;
  /// The planner step at flight time `time` (s) on the sample the planner received. The new plan
  /// becomes usable `injected_latency` s after `time` (FlightFaults::solve_latency), plus the
  /// measured step time with FlightSettings::apply_solve_latency. Returns the step's timing.
  virtual PlannerTiming plan(double time, const OdometrySample& odometry,
                             double injected_latency) = 0;
  /// Every simulator step, after the planner's: a pending plan usable at `time` becomes the flown
  /// one (the first plan at once: before it there is nothing to fly).
  virtual void releasePlan(double time) = 0;
  /// Whether observe() wants every odometry sample between planner steps (the CMPCC observer at
  /// odometry rate); the loop faults and hands over samples only then.
  virtual bool takesOdometrySamples() const = 0;
  /// One odometry sample between planner steps (only when takesOdometrySamples()).
  virtual void observe(double time, const OdometrySample& odometry) = 0;
  /// The command at a command tick; `held` is what the vehicle's position loop holds now (the
  /// simulator's command), kept while there is no plan to fly.
  virtual FlightCommand command(double time, const PositionCommand& held) const = 0;
  /// Writes the controller's own fields of a tick: the latest planner step's polyhedron, solve
  /// status, plan source, failure, iterations, tube slack, binding stages, disturbance
  /// estimate and local corridor status. A controller without a planner leaves their defaults (and
  /// the polyhedron of the clearance).
  virtual void annotateTick(FlightTick& tick) const = 0;
  /// Appends the latest plan's (the last plan()'s) positions and tube slices, for the report.
  virtual void snapshotPlan(PlanSnapshot& snapshot) const = 0;
  /// Reference time the flight's progress is counted from: where the controller started (a
  /// closed lap's seam is both 0 and T).
  virtual double progressOrigin() const = 0;
  /// A swap (FlightFaults): from now on the controller flies in `corridor`, or along `reference`.
  /// Both must outlive the controller.
  virtual void replaceCorridor(const Corridor& corridor) = 0;
  virtual void replaceReference(const Trajectory& reference) = 0;
  /// Whether the controller cuts its corridor from the range sensor's scans (the flight then
  /// turns the sensor on whatever FlightSettings::range_sensor_enabled says).
  virtual bool needsScans() const = 0;
  /// A scan the sensor delivered; a controller that needs scans may take its points.
  virtual void receiveScan(RangeScan& scan) = 0;
  virtual ControllerStatistics statistics() const = 0;
};

}  // namespace cmpcc::sim
