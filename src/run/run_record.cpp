#include "cmpcc/run/run_record.hpp"

#include <algorithm>
#include <cstring>

namespace cmpcc::run {

bool ControllerRecord::isAbsent(const std::string& key) const {
  return std::find(absent_metrics.begin(), absent_metrics.end(), key) != absent_metrics.end();
}

const ControllerRecord& RunRecord::controller(sim::ControllerKind kind) const {
  return kind == sim::ControllerKind::cmpcc ? controllers[0] : controllers[1];
}

ControllerRecord& RunRecord::controller(sim::ControllerKind kind) {
  return kind == sim::ControllerKind::cmpcc ? controllers[0] : controllers[1];
}

MonteCarloDraw recordedDraw(const MonteCarloDraw& draw) {
  const MonteCarloDraw defaults;
  MonteCarloDraw recorded = draw;
  for (const DrawQuantity quantity : drawQuantities()) {
    if (!draw.isApplied(quantity)) recorded.magnitude[static_cast<int>(quantity)] = 0.0;
  }
  if (!draw.isApplied(DrawQuantity::hit)) {
    recorded.hit_time_s = defaults.hit_time_s;
    recorded.hit_direction = defaults.hit_direction;
  }
  if (!draw.isApplied(DrawQuantity::wind)) recorded.wind_direction = defaults.wind_direction;
  if (!draw.isApplied(DrawQuantity::offset)) recorded.offset_direction = defaults.offset_direction;
  if (!draw.isApplied(DrawQuantity::obstacle_speed)) {
    recorded.obstacle_crossing = defaults.obstacle_crossing;
    recorded.obstacle_radius_m = defaults.obstacle_radius_m;
  }
  return recorded;
}

bool isWallClockMetric(const sim::MetricDescription& metric) {
  const std::string head = metric.key.substr(0, metric.key.find('.'));
  for (const char* key :
       {"solve_us", "step_us", "step_cpu_us", "wall_time_s", "real_time_factor"}) {
    if (head == key) return true;
  }
  return false;
}

bool operator==(const MonteCarloDraw& a, const MonteCarloDraw& b) {
  return a.applied == b.applied && a.magnitude == b.magnitude && a.hit_time_s == b.hit_time_s &&
         a.hit_direction == b.hit_direction && a.wind_direction == b.wind_direction &&
         a.offset_direction == b.offset_direction && a.obstacle_crossing == b.obstacle_crossing &&
         a.obstacle_radius_m == b.obstacle_radius_m && a.noise_seed == b.noise_seed;
}

bool operator==(const ControllerRecord& a, const ControllerRecord& b) {
  if (a.failure_cause != b.failure_cause || a.absent_metrics != b.absent_metrics ||
      a.metrics.has_minutes != b.metrics.has_minutes ||
      a.metrics.has_obstacles != b.metrics.has_obstacles) {
    return false;
  }
  for (const sim::MetricDescription& metric : sim::flightMetricDescription()) {
    const double x = metric.value(a.metrics);
    const double y = metric.value(b.metrics);
    // Bitwise, so that equal NaNs compare equal and -0 differs from 0 (the files keep both).
    if (std::memcmp(&x, &y, sizeof x) != 0) return false;
  }
  return true;
}

bool operator==(const RunRecord& a, const RunRecord& b) {
  return a.index == b.index && a.sweep_value == b.sweep_value && a.draw == b.draw &&
         a.controllers == b.controllers && a.replay == b.replay;
}

}  // namespace cmpcc::run
