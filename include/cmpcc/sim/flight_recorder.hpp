#pragma once
/// @file
/// The record of a closed-loop flight (FlightLog): a tick per command with the vehicle's state,
/// the command and what the metrics are computed from (the contouring error to the flown
/// reference, the clearance to the flown corridor, the distance to the true obstacles), the
/// planner steps' timings and every plan_snapshot_every-th plan, the counts of skipped steps and
/// delivered scans, and the end.

#include <cstddef>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/sim/flight_controller.hpp"
#include "cmpcc/sim/flight_run.hpp"
#include "cmpcc/sim/range_sensor.hpp"
#include "cmpcc/sim/simulator.hpp"
#include "cmpcc/trajectory/closest_point.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::sim {

class FlightRecorder {
 public:
  /// Measures against `reference` and `corridor` (both must outlive the recorder) until a swap;
  /// `reference_duration` is the flight's (laps x lap time, or the open reference's duration).
  /// Reserves `ticks` ticks and `planner_steps` timings, so that recording them does not
  /// allocate.
  FlightRecorder(const Trajectory& reference, const Corridor& corridor,
                 const FlightSettings& settings, double reference_duration, std::size_t ticks,
                 std::size_t planner_steps);

  /// A swap: from now on the clearance is measured to `corridor`, the contouring error to
  /// `reference` (its closest point searched globally from `position` once).
  void replaceCorridor(const Corridor& corridor);
  void replaceReference(const Trajectory& reference, const Eigen::Vector3d& position);

  /// A planner step that ran: its timing, and `controller`'s plan when the step's count is a
  /// multiple of FlightSettings::plan_snapshot_every (the first step's included).
  void plannerStep(const PlannerTiming& timing, const FlightController& controller);
  /// A planner step that did not start (the planner was busy).
  void skippedPlannerStep() { ++log_.skipped_planner_steps; }

  /// The tick of a command tick at `time`, appended to the log.
  const FlightTick& recordTick(double time, const Simulator& simulator,
                               const FlightCommand& command, const FlightController& controller);

  /// A scan the range sensor delivered (counted with its points).
  void scanDelivered(const RangeScan& scan);

  /// The end (flightEndReached) was reached at `time`.
  void markEnd(double time);
  bool reachedEnd() const { return log_.reached_end; }
  double referenceDuration() const { return log_.reference_duration; }

  /// The finished log: the flight time (the last tick's when the end was not reached), completed
  /// (the end without a corridor exit or a collision), `controller`'s statistics and the
  /// planner's faulted odometry steps. Called once, at the end (it moves the log out).
  FlightLog finish(const FlightController& controller, long faulted_odometry_steps);

 private:
  FlightLog log_;
  const Trajectory* reference_;
  const Corridor* corridor_;
  const ObstacleField* obstacles_;
  double vehicle_radius_;
  int plan_snapshot_every_;
  ClosestPointProjector path_;
  double closest_time_;
  long planner_count_ = 0;
};

}  // namespace cmpcc::sim
