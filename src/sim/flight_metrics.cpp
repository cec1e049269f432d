#include "cmpcc/sim/flight_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace cmpcc::sim {

Percentiles percentiles(std::vector<double> samples) {
  Percentiles result;
  if (samples.empty()) return result;
  std::sort(samples.begin(), samples.end());
  auto rank = [&](double fraction) {
    const auto count = static_cast<double>(samples.size());
    const auto index = static_cast<std::size_t>(std::ceil(fraction * count)) - 1;
    return samples[std::min(index, samples.size() - 1)];
  };
  result.median = rank(0.5);
  result.p90 = rank(0.9);
  result.p99 = rank(0.99);
  result.max = samples.back();
  return result;
}

FlightMetrics computeMetrics(const FlightLog& log) {
  FlightMetrics metrics;
  metrics.completed = log.completed;
  metrics.reached_end = log.reached_end;
  metrics.flight_time_s = log.flight_time;
  metrics.reference_duration_s = log.reference_duration;
  metrics.wall_time_s = log.wall_time_s;

  double squared_error_sum = 0.0;
  metrics.min_clearance_m = log.ticks.empty() ? 0.0 : log.ticks.front().clearance;
  metrics.max_time_lag_s = -1e300;
  bool outside = false;
  bool in_contact = false;
  metrics.has_obstacles = log.has_obstacles;
  const double origin = log.ticks.empty() ? 0.0 : log.ticks.front().closest_time;
  for (std::size_t i = 0; i < log.ticks.size(); ++i) {
    const FlightTick& tick = log.ticks[i];
    squared_error_sum += tick.tracking_error * tick.tracking_error;
    metrics.max_tracking_error_m = std::max(metrics.max_tracking_error_m, tick.tracking_error);
    metrics.min_clearance_m = std::min(metrics.min_clearance_m, tick.clearance);
    const double lag = (origin + tick.time) - tick.closest_time;
    metrics.max_time_lag_s = std::max(metrics.max_time_lag_s, lag);
    metrics.final_time_lag_s = lag;
    metrics.max_speed_mps = std::max(metrics.max_speed_mps, tick.velocity.norm());
    if (i > 0) {
      const double dt = tick.time - log.ticks[i - 1].time;
      if (dt > 0.0) {
        const double acceleration = (tick.velocity - log.ticks[i - 1].velocity).norm() / dt;
        metrics.max_acceleration_mps2 = std::max(metrics.max_acceleration_mps2, acceleration);
      }
      if (tick.clearance < 0.0) metrics.time_outside_s += dt;
    }
    if (tick.clearance < 0.0 && !outside) ++metrics.corridor_exits;
    outside = tick.clearance < 0.0;
    const bool contact = tick.obstacle_distance < 0.0;
    if (contact && !in_contact) ++metrics.collisions;
    if (contact && i > 0) metrics.time_in_contact_s += tick.time - log.ticks[i - 1].time;
    in_contact = contact;
    metrics.min_obstacle_distance_m =
        std::min(metrics.min_obstacle_distance_m, tick.obstacle_distance);
    metrics.max_tube_slack_m = std::max(metrics.max_tube_slack_m, tick.tube_slack);
  }
  if (!log.ticks.empty()) {
    metrics.rms_tracking_error_m = std::sqrt(squared_error_sum / log.ticks.size());
  } else {
    metrics.max_time_lag_s = 0.0;
  }

  std::vector<double> solve;
  std::vector<double> step;
  std::vector<double> step_cpu;
  double iterations = 0.0;
  for (const PlannerTiming& timing : log.timings) {
    solve.push_back(timing.solve_us);
    step.push_back(timing.step_us);
    step_cpu.push_back(timing.step_cpu_us);
    iterations += timing.iterations;
  }
  metrics.planner_steps = static_cast<long>(log.timings.size());
  metrics.mean_iterations = log.timings.empty() ? 0.0 : iterations / log.timings.size();
  metrics.solve_us = percentiles(std::move(solve));
  metrics.step_us = percentiles(std::move(step));
  metrics.step_cpu_us = percentiles(std::move(step_cpu));
  metrics.fallbacks = static_cast<long>(log.statistics.fallbacks);
  metrics.resets = static_cast<long>(log.statistics.resets);
  metrics.stops = static_cast<long>(log.statistics.stops);
  metrics.failed_solves = static_cast<long>(log.statistics.failed_solves);
  metrics.cold_retries = static_cast<long>(log.statistics.cold_retries);
  metrics.rejected_estimates = static_cast<long>(log.statistics.rejected_estimates);
  metrics.faulted_odometry_steps = log.faulted_odometry_steps;
  metrics.skipped_planner_steps = log.skipped_planner_steps;
  const double minute = 60.0;
  if (!log.timings.empty() && log.timings.back().time - log.timings.front().time >= 2.0 * minute) {
    metrics.has_minutes = true;
    const double first_end = log.timings.front().time + minute;
    const double last_start = log.timings.back().time - minute;
    std::vector<double> first_solve, last_solve, first_iterations, last_iterations;
    for (const PlannerTiming& timing : log.timings) {
      if (timing.time < first_end) {
        first_solve.push_back(timing.solve_us);
        first_iterations.push_back(timing.iterations);
      } else if (timing.time > last_start) {
        last_solve.push_back(timing.solve_us);
        last_iterations.push_back(timing.iterations);
      }
    }
    const auto mean = [](const std::vector<double>& values) {
      double sum = 0.0;
      for (const double value : values) sum += value;
      return values.empty() ? 0.0 : sum / static_cast<double>(values.size());
    };
    metrics.first_minute_mean_iterations = mean(first_iterations);
    metrics.last_minute_mean_iterations = mean(last_iterations);
    metrics.first_minute_solve_us = percentiles(std::move(first_solve));
    metrics.last_minute_solve_us = percentiles(std::move(last_solve));
    metrics.first_minute_iterations = percentiles(std::move(first_iterations));
    metrics.last_minute_iterations = percentiles(std::move(last_iterations));
  }
  const double simulated = log.ticks.empty() ? 0.0 : log.ticks.back().time;
  metrics.real_time_factor = log.wall_time_s > 0.0 ? simulated / log.wall_time_s : 0.0;
  return metrics;
}

}  // namespace cmpcc::sim
