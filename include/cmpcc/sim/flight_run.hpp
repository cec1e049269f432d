#pragma once
/// @file
/// A closed-loop flight: a trajectory controller (CMPCC, or the tracking-only baseline) on the
/// simulated quadrotor under the configured disturbances, with a log of every command tick.
///
/// Timing (defaults as the authors' system): the planner runs every mpc.dt (20 Hz) on the latest
/// odometry; the position command (position, velocity, acceleration feed-forward) goes to the
/// flight controller at command_rate (100 Hz), sampled from the current plan; the SO(3)
/// controller and the dynamics run at the simulator's 1 kHz.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cmpcc/core/setting_fields.hpp"
#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/mpc/controller.hpp"
#include "cmpcc/mpc/controller_settings.hpp"
#include "cmpcc/sim/flight_end.hpp"
#include "cmpcc/sim/flight_faults.hpp"
#include "cmpcc/sim/local_cloud.hpp"
#include "cmpcc/sim/obstacle_field.hpp"
#include "cmpcc/sim/range_sensor.hpp"
#include "cmpcc/sim/simulator.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::sim {

enum class ControllerKind {
  cmpcc,    ///< the CMPCC planner between reference and flight controller
  tracking  ///< baseline: the flight controller tracks p(t) with t = flight time
};
const char* toString(ControllerKind kind);

struct FlightSettings {
  ControllerKind controller = ControllerKind::cmpcc;
  ControllerSettings cmpcc;
  SimulatorSettings simulator;
  /// Rate of the position command to the flight controller (Hz), a divisor of 1/simulator.dt.
  double command_rate = 100.0;
  /// Closed reference: laps to fly, in (0, 100]. Open reference: ignored (the flight ends at the
  /// end).
  double laps = 1.0;
  /// > 0: fly exactly this long (s, at most 3600: an hour) instead of until completion.
  double duration = 0.0;
  /// A flight that has not completed by (this factor) x (reference duration) + 5 s is stopped
  /// and reported not completed.
  double timeout_factor = 2.0;
  /// A new plan becomes usable only after its measured step time (wall clock, so the flight is
  /// then no longer bit-reproducible). Off by default.
  bool apply_solve_latency = false;
  /// Start on the reference at its initial velocity (already flying the track, as in the
  /// paper's experiments) instead of at rest. A reference that starts at speed cannot be flown
  /// on time from rest with vt <= 1.
  bool flying_start = true;
  /// Added to the reference's start position to give the vehicle's initial position (m, world):
  /// a start that is not exactly on the track. The initial velocity is not changed.
  Eigen::Vector3d initial_position_offset = Eigen::Vector3d::Zero();
  /// Keep one plan (states and tubes) every this many planner steps for the report (0: none).
  int plan_snapshot_every = 10;
  /// Injected faults (none by default); a flight with a swap needs `duration` > 0 (its end is
  /// not defined by the first reference), and solve_latency must be shorter than a plan
  /// (horizon x dt).
  FlightFaults faults;
  /// The true solids (the scenario's world, unmapped obstacles included) the collision metric
  /// measures against; null: no world, no collision metric (FlightTick::obstacle_distance is
  /// +infinity). Shared, not copied, by the flights of a study.
  std::shared_ptr<const ObstacleField> obstacles;
  /// Radius of the ball the vehicle occupies for the collision metric (m). scenario::
  /// flightSettings sets the radius the planner inflated the obstacles by (PlannerSettings::
  /// vehicle_radius, default 0.2), so that a flight inside its corridor never counts a collision
  /// with a mapped obstacle; docs/decisions.md, "Collision metric".
  double vehicle_radius = 0.2;
  /// The simulated range sensor on the vehicle, off by default: when on, it scans `obstacles`
  /// (nothing without them) at its rate from the true pose at the simulator's step and hands each
  /// cloud, once its latency has passed, to `range_scans` (if set). A CMPCC controller whose
  /// tubes come from a local corridor (ControllerSettings::corridor_source 1 or 2) gets each
  /// delivered cloud (CmpccController::setPointCloud), and the sensor is on for it whatever this
  /// says; for the global corridor the flight is the same with the sensor on or off.
  bool range_sensor_enabled = false;
  RangeSensorSettings range_sensor;
  std::function<void(const RangeScan& scan)> range_scans;
  /// A local-corridor controller's cloud (known map left out in intersected mode) and the
  /// cutter's clearance from vehicle_radius and the sensor's age (local_cloud.hpp).
  LocalCloudSettings local_cloud;

  /// Throws std::invalid_argument naming the field: the controller's and simulator's settings,
  /// the ranges of flightSettingFields() ("FlightSettings.laps: 0 is not in (0, 100]"), then
  /// the rules between fields.
  void validate() const;
};

/// The numeric fields command_rate, laps, duration, timeout_factor and vehicle_radius with their
/// ranges (what
/// validate() checks; `cmpcc settings --markdown` lists them).
SettingFields<FlightSettings> flightSettingFields();

/// Signed clearance of `point` to the corridor (m, > 0 inside): the largest over the polyhedra of
/// the distance to their boundary; `polyhedron` receives the index of that polyhedron.
double corridorClearance(const Corridor& corridor, const Eigen::Vector3d& point, int& polyhedron);

/// The vehicle at the start of a flight: at the reference's start (plus the settings' offset), at
/// its initial velocity for a flying start, at rest otherwise, motors at the true hover speed.
QuadrotorState initialFlightState(const Trajectory& reference, const FlightSettings& settings);

/// One command tick (command_rate). Positions m, velocities m/s, times s.
struct FlightTick {
  double time = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();
  Eigen::Vector3d command_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d command_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d command_acceleration = Eigen::Vector3d::Zero();
  /// The controller's re-timing t (unwrapped; the baseline: flight time + reference start).
  double reference_time = 0.0;
  double progress_rate = 1.0;
  /// Reference time of the closest point of the path to the vehicle (unwrapped).
  double closest_time = 0.0;
  /// Distance from the vehicle to the closest point of the reference path (contouring error).
  double tracking_error = 0.0;
  /// Signed clearance to the corridor boundary (m): > 0 inside.
  double clearance = 0.0;
  int polyhedron = -1;
  /// Latest planner step: solver status (as int of IpmStatus; -1 for the baseline), plan source,
  /// iterations, tube slack, stages with a binding tube row (StepReport::binding_tube_stages).
  int solve_status = -1;
  int plan_source = -1;
  /// Why the latest planner step did not use its own solve (FailureReason as int; 0 none, -1 for
  /// the baseline).
  int failure = -1;
  int iterations = 0;
  double tube_slack = 0.0;
  int binding_tube_stages = 0;
  Eigen::Vector3d disturbance_force = Eigen::Vector3d::Zero();
  Eigen::Vector3d wind = Eigen::Vector3d::Zero();
  /// CMPCC: the latest step's estimate of the external acceleration (m/s^2, see
  /// DisturbanceObserver); zero for the baseline.
  Eigen::Vector3d disturbance_estimate = Eigen::Vector3d::Zero();
  /// Distance from the vehicle's ball (FlightSettings::vehicle_radius) to the nearest true
  /// obstacle surface at this time (m, < 0: in contact); +infinity without obstacles.
  double obstacle_distance = std::numeric_limits<double>::infinity();
  /// CMPCC with a local corridor (FlightLog::local_corridor): the latest step's cutter status
  /// (local::LocalCorridorStatus as int; -1 when the step cut none: no cloud yet or a rejected
  /// estimate) and, when blocked, why (local::BlockCause as int; 0 none).
  int local_status = -1;
  int local_cause = 0;
};

/// A plan kept for display: predicted positions and the tube slices of its stages.
struct PlanSnapshot {
  double time = 0.0;
  std::vector<Eigen::Vector3d> positions;
  /// Per stage 1..N the slice polygon's vertices (empty when the stage had no tube).
  std::vector<std::vector<Eigen::Vector3d>> tube_polygons;
};

/// Timing of one planner step (not part of the deterministic log).
struct PlannerTiming {
  double time = 0.0;
  double solve_us = 0.0;  ///< wall clock, the QP solve(s)
  double step_us = 0.0;   ///< wall clock, the whole step (the controller's own StepReport)
  int iterations = 0;
  /// Thread CPU time of the whole step (CLOCK_THREAD_CPUTIME_ID around the call): well below
  /// step_us means the step was preempted.
  double step_cpu_us = 0.0;
};

struct FlightLog {
  ControllerKind controller = ControllerKind::cmpcc;
  std::vector<FlightTick> ticks;
  std::vector<PlannerTiming> timings;
  std::vector<PlanSnapshot> plans;
  /// Reached the end (laps) with no corridor exit and no collision (obstacle_distance < 0).
  bool completed = false;
  bool reached_end = false;         ///< progress reached the end, exits or not
  double flight_time = 0.0;         ///< s until the end was reached (or the flight stopped)
  double reference_duration = 0.0;  ///< laps x lap time, or the open reference's duration
  ControllerStatistics statistics;  ///< CMPCC only
  double wall_time_s = 0.0;
  /// Nominal vehicle mass (kg): converts the disturbance forces of the ticks to accelerations.
  double vehicle_mass = 1.0;
  /// Planner steps that received a faulted odometry sample (FlightFaults::odometry).
  long faulted_odometry_steps = 0;
  /// Planner steps skipped because the previous plan was still pending (FlightFaults).
  long skipped_planner_steps = 0;
  /// Whether the collision metric was measured (FlightSettings::obstacles set).
  bool has_obstacles = false;
  /// The controller cut its tubes from a local corridor (corridor_source 1 or 2): the ticks'
  /// local_status and local_cause are its steps'.
  bool local_corridor = false;
  /// Range sensor (FlightSettings::range_sensor_enabled): scans delivered and their points.
  long range_scans = 0;
  long range_points = 0;
};

/// Called about once per simulated second with the simulated time (s) and the planned end (s).
using FlightProgress = std::function<void(double time, double end_time)>;

/// Flies one controller. Throws std::invalid_argument on invalid settings or inputs.
FlightLog runFlight(const Trajectory& reference, const Corridor& corridor,
                    const FlightSettings& settings, const FlightProgress& progress = {});

}  // namespace cmpcc::sim
