#include "cmpcc/sim/cmpcc_flight_controller.hpp"

#include <utility>

#include "cmpcc/sim/thread_cpu_clock.hpp"

namespace cmpcc::sim {

CmpccFlightController::CmpccFlightController(const Trajectory& reference, const Corridor& corridor,
                                             const FlightSettings& settings)
    : controller_(
          reference, corridor,
          localFlightControllerSettings(
              settings.cmpcc, settings.local_cloud, settings.range_sensor, settings.vehicle_radius,
              settings.obstacles ? &settings.obstacles->world() : nullptr)),
      apply_solve_latency_(settings.apply_solve_latency),
      local_corridor_(settings.cmpcc.corridorSource() != CorridorSource::global),
      odometry_rate_observer_(settings.cmpcc.disturbance_observer.enabled &&
                              settings.cmpcc.disturbance_observer.odometry_rate),
      active_(settings.cmpcc.mpc.horizon, settings.cmpcc.mpc.dt),
      pending_(active_),
      progress_origin_(reference.startTime()) {
  if (local_corridor_) {
    cloud_ = std::make_unique<LocalCloud>(
        settings.local_cloud, settings.obstacles ? &settings.obstacles->world() : nullptr,
        settings.cmpcc.corridorSource() == CorridorSource::intersected);
  }
}

PlannerTiming CmpccFlightController::plan(double time, const OdometrySample& odometry,
                                          double injected_latency) {
  const StateEstimate estimate{odometry.position, odometry.velocity, odometry.stamp};
  const double cpu_start = threadCpuTimeUs();
  pending_ = controller_.step(time, estimate);
  const double step_cpu_us = threadCpuTimeUs() - cpu_start;
  const StepReport& report = controller_.lastStep();
  pending_ready_ =
      time + injected_latency + (apply_solve_latency_ ? 1e-6 * report.step_time_us : 0.0);
  // A controller that has used no estimate yet has no plan to fly: the vehicle keeps the
  // simulator's initial hold command.
  has_pending_ = controller_.initialized();
  if (!origin_known_) {
    progress_origin_ = report.reference_time;
    origin_known_ = true;
  }
  latest_.polyhedron = report.polyhedron;
  latest_.solve_status = static_cast<int>(report.solver.status);
  latest_.plan_source = static_cast<int>(report.source);
  latest_.failure = static_cast<int>(report.failure);
  latest_.iterations = report.solver.iterations;
  latest_.tube_slack = report.max_tube_slack;
  latest_.binding_tube_stages = report.binding_tube_stages;
  latest_.disturbance_estimate = report.disturbance_estimate;
  const bool cut = report.local.used && !report.local.no_cloud;
  latest_.local_status = cut ? static_cast<int>(report.local.status) : -1;
  latest_.local_cause = cut ? static_cast<int>(report.local.cause) : 0;
  return {time, report.solver.solve_time_us, report.step_time_us, report.solver.iterations,
          step_cpu_us};
}

void CmpccFlightController::releasePlan(double time) {
  // The first plan is flown at once: before it there is no plan to keep flying (the empty one
  // would command the origin), and at its start it is the measured state.
  if (has_pending_ && (time >= pending_ready_ || !has_active_)) {
    std::swap(active_, pending_);
    has_pending_ = false;
    has_active_ = true;
  }
}

void CmpccFlightController::observe(double time, const OdometrySample& odometry) {
  // The new estimate moves the feed-forward of the plans being flown and waiting, at once.
  if (controller_.observe(time, {odometry.position, odometry.velocity, odometry.stamp})) {
    active_.setDisturbanceAcceleration(controller_.plan().disturbanceAcceleration());
    pending_.setDisturbanceAcceleration(controller_.plan().disturbanceAcceleration());
  }
}

FlightCommand CmpccFlightController::command(double time, const PositionCommand& held) const {
  FlightCommand command;
  command.setpoint = held;
  if (has_active_) {
    const PlanSample sample = active_.sample(time);
    command.setpoint.position = sample.position;
    command.setpoint.velocity = sample.velocity;
    command.setpoint.acceleration = sample.feedforward_acceleration;
    command.reference_time = sample.reference_time;
    command.progress_rate = sample.progress_rate;
  }
  return command;
}

void CmpccFlightController::annotateTick(FlightTick& tick) const {
  tick.polyhedron = latest_.polyhedron;
  tick.solve_status = latest_.solve_status;
  tick.plan_source = latest_.plan_source;
  tick.failure = latest_.failure;
  tick.iterations = latest_.iterations;
  tick.tube_slack = latest_.tube_slack;
  tick.binding_tube_stages = latest_.binding_tube_stages;
  tick.disturbance_estimate = latest_.disturbance_estimate;
  tick.local_status = latest_.local_status;
  tick.local_cause = latest_.local_cause;
}

void CmpccFlightController::snapshotPlan(PlanSnapshot& snapshot) const {
  const TrajectoryPlan& plan = controller_.plan();
  for (int k = 0; k <= plan.horizon(); ++k) {
    const MpcState& state = plan.state(k);
    snapshot.positions.emplace_back(state(kAxisX), state(kAxisY), state(kAxisZ));
  }
  for (int k = 1; k <= plan.horizon(); ++k) {
    const PolygonTube& tube = controller_.tube(k);
    std::vector<Eigen::Vector3d> polygon;
    for (int v = 0; v < tube.vertexCount(); ++v) {
      polygon.emplace_back(tube.vertices.row(v).transpose());
    }
    snapshot.tube_polygons.push_back(std::move(polygon));
  }
}

void CmpccFlightController::replaceCorridor(const Corridor& corridor) {
  controller_.replaceCorridor(corridor);
}

void CmpccFlightController::replaceReference(const Trajectory& reference) {
  controller_.replaceReference(reference);
}

void CmpccFlightController::receiveScan(RangeScan& scan) {
  if (!local_corridor_) return;
  cloud_->take(scan);
  controller_.setPointCloud(local::PointSpan(cloud_->points()), scan.time);
  controller_.setMovingObstacles(cloud_->movingObstacles());
}

}  // namespace cmpcc::sim
