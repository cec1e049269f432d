#pragma once
/// @file
/// The numbers that judge a flight: completion, timing, tracking, safety, effort, solver.

#include <limits>

#include "cmpcc/sim/flight_run.hpp"

namespace cmpcc::sim {

struct Percentiles {
  double median = 0.0;
  double p90 = 0.0;
  double p99 = 0.0;
  double max = 0.0;
};

/// Median, 90th, 99th percentile (nearest rank) and maximum; zeros for no samples.
Percentiles percentiles(std::vector<double> samples);

struct FlightMetrics {
  bool completed = false;    ///< reached the end with no corridor exit and no collision
  bool reached_end = false;  ///< reached the end (laps / the open end), exits or not
  double flight_time_s = 0.0;
  double reference_duration_s = 0.0;
  /// Contouring error: distance from the vehicle to the closest point of the reference path.
  double rms_tracking_error_m = 0.0;
  double max_tracking_error_m = 0.0;
  /// Temporal lag behind the reference's timing: (start + flight time) - t of the closest point,
  /// at the end of the flight and its maximum (s; > 0 behind).
  double final_time_lag_s = 0.0;
  double max_time_lag_s = 0.0;
  /// Signed clearance to the corridor boundary (> 0 inside).
  double min_clearance_m = 0.0;
  int corridor_exits = 0;  ///< inside -> outside transitions (an exit is a collision)
  double time_outside_s = 0.0;
  /// Collision metric (FlightLog::has_obstacles): contact episodes (ticks with
  /// obstacle_distance < 0 entered from >= 0, the first tick counting when already in contact)
  /// and the least obstacle_distance (m; +infinity without obstacles).
  bool has_obstacles = false;
  int collisions = 0;
  double min_obstacle_distance_m = std::numeric_limits<double>::infinity();
  double time_in_contact_s = 0.0;
  double max_speed_mps = 0.0;
  double max_acceleration_mps2 = 0.0;  ///< from the velocity at command ticks
  Percentiles solve_us;                ///< QP solve time per planner step (wall clock)
  Percentiles step_us;      ///< whole planner step: projection, tubes, QP build and solve
  Percentiles step_cpu_us;  ///< the same steps' thread CPU time (preemption excluded)
  double mean_iterations = 0.0;
  long planner_steps = 0;
  long fallbacks = 0;
  long resets = 0;
  long stops = 0;
  long failed_solves = 0;           ///< solves not used (ControllerStatistics::failed_solves)
  long cold_retries = 0;            ///< warm solves repeated from cold in the same step
  long rejected_estimates = 0;      ///< estimates not used: NaN/Inf, stale, frozen
  long faulted_odometry_steps = 0;  ///< planner steps given a faulted sample (FlightFaults)
  long skipped_planner_steps = 0;   ///< planner steps skipped while a plan was pending
  /// Flights of at least 2 minutes: the planner steps of the first and of the last minute, to
  /// show that solving does not degrade over a long flight. Empty (has_minutes false) otherwise.
  bool has_minutes = false;
  Percentiles first_minute_solve_us;
  Percentiles last_minute_solve_us;
  Percentiles first_minute_iterations;
  Percentiles last_minute_iterations;
  double first_minute_mean_iterations = 0.0;
  double last_minute_mean_iterations = 0.0;
  double max_tube_slack_m = 0.0;
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;  ///< simulated time / wall time
};

FlightMetrics computeMetrics(const FlightLog& log);

}  // namespace cmpcc::sim
