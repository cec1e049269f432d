#include "cmpcc/sim/flight_recorder.hpp"

#include <utility>

namespace cmpcc::sim {
namespace {

// Keeps a projected (wrapped) time continuous with the previous unwrapped one on a closed lap.
double unwrapNear(const Trajectory& reference, double wrapped, double previous_unwrapped) {
  if (!reference.isClosed()) return wrapped;
  return previous_unwrapped + reference.lapOffset(wrapped, previous_unwrapped);
}

}  // namespace

FlightRecorder::FlightRecorder(const Trajectory& reference, const Corridor& corridor,
                               const FlightSettings& settings, double reference_duration,
                               std::size_t ticks, std::size_t planner_steps)
    : reference_(&reference),
      corridor_(&corridor),
      obstacles_(settings.obstacles.get()),
      vehicle_radius_(settings.vehicle_radius),
      plan_snapshot_every_(settings.plan_snapshot_every),
      path_(reference, settings.cmpcc.projection),
      closest_time_(reference.startTime()) {
  log_.controller = settings.controller;
  log_.reference_duration = reference_duration;
  log_.vehicle_mass = settings.simulator.vehicle.mass;
  log_.has_obstacles = obstacles_ != nullptr;
  log_.ticks.reserve(ticks);
  log_.timings.reserve(planner_steps);
}

void FlightRecorder::replaceCorridor(const Corridor& corridor) { corridor_ = &corridor; }

void FlightRecorder::replaceReference(const Trajectory& reference,
                                      const Eigen::Vector3d& position) {
  reference_ = &reference;
  path_ = ClosestPointProjector(reference, path_.settings());
  closest_time_ = path_.projectGlobal(position).t;
}

void FlightRecorder::plannerStep(const PlannerTiming& timing, const FlightController& controller) {
  log_.timings.push_back(timing);
  if (plan_snapshot_every_ > 0 && planner_count_ % plan_snapshot_every_ == 0) {
    PlanSnapshot snapshot;
    snapshot.time = timing.time;
    controller.snapshotPlan(snapshot);
    log_.plans.push_back(std::move(snapshot));
  }
  ++planner_count_;
}

const FlightTick& FlightRecorder::recordTick(double time, const Simulator& simulator,
                                             const FlightCommand& command,
                                             const FlightController& controller) {
  const QuadrotorState& state = simulator.state();
  const Projection projection = path_.project(state.position, closest_time_);
  closest_time_ = unwrapNear(*reference_, projection.t, closest_time_);
  FlightTick tick;
  tick.time = time;
  tick.position = state.position;
  tick.velocity = state.velocity;
  tick.attitude = state.attitude;
  tick.command_position = command.setpoint.position;
  tick.command_velocity = command.setpoint.velocity;
  tick.command_acceleration = command.setpoint.acceleration;
  tick.reference_time = command.reference_time;
  tick.progress_rate = command.progress_rate;
  tick.closest_time = closest_time_;
  tick.tracking_error = projection.distance;
  tick.clearance = corridorClearance(*corridor_, state.position, tick.polyhedron);
  controller.annotateTick(tick);
  if (obstacles_ != nullptr) {
    tick.obstacle_distance = obstacles_->distance(state.position, time) - vehicle_radius_;
  }
  tick.disturbance_force = simulator.lastStep().disturbance_force;
  tick.wind = simulator.lastStep().wind;
  log_.ticks.push_back(tick);
  return log_.ticks.back();
}

void FlightRecorder::scanDelivered(const RangeScan& scan) {
  ++log_.range_scans;
  log_.range_points += static_cast<long>(scan.points.size());
}

void FlightRecorder::markEnd(double time) {
  log_.reached_end = true;
  log_.flight_time = time;
}

FlightLog FlightRecorder::finish(const FlightController& controller, long faulted_odometry_steps) {
  if (!log_.reached_end) log_.flight_time = log_.ticks.empty() ? 0.0 : log_.ticks.back().time;
  bool exited = false;
  bool collided = false;
  for (const FlightTick& tick : log_.ticks) {
    exited = exited || tick.clearance < 0.0;
    collided = collided || tick.obstacle_distance < 0.0;
  }
  log_.completed = log_.reached_end && !exited && !collided;
  // Only a local-corridor controller cuts its corridor from the scans.
  log_.local_corridor = controller.needsScans();
  log_.statistics = controller.statistics();
  log_.faulted_odometry_steps = faulted_odometry_steps;
  return std::move(log_);
}

}  // namespace cmpcc::sim
