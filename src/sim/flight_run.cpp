#include "cmpcc/sim/flight_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "cmpcc/trajectory/closest_point.hpp"

namespace cmpcc::sim {
namespace {

constexpr double kMaxLaps = 100.0;
constexpr double kMaxDuration = 3600.0;  // s

double corridorClearance(const Corridor& corridor, const Eigen::Vector3d& point, int& polyhedron) {
  double best = -std::numeric_limits<double>::infinity();
  polyhedron = -1;
  for (std::size_t i = 0; i < corridor.size(); ++i) {
    const double clearance = -corridor.polyhedron(i).signedDistance(point);
    if (clearance > best) {
      best = clearance;
      polyhedron = static_cast<int>(i);
    }
  }
  return best;
}

// Keeps a projected (wrapped) time continuous with the previous unwrapped one on a closed lap.
double unwrapNear(const Trajectory& reference, double wrapped, double previous_unwrapped) {
  if (!reference.isClosed()) return wrapped;
  const double lap = reference.duration();
  double difference = wrapped - reference.normalizeTime(previous_unwrapped);
  difference -= lap * std::round(difference / lap);
  return previous_unwrapped + difference;
}

int stepsPer(double period, double dt, const char* field) {
  const double ratio = period / dt;
  const long rounded = std::lround(ratio);
  if (rounded < 1 || std::abs(ratio - static_cast<double>(rounded)) > 1e-6 * ratio) {
    throw std::invalid_argument(std::string("FlightSettings.") + field + ": period " +
                                std::to_string(period) +
                                " s is not a multiple of the simulator step " + std::to_string(dt));
  }
  return static_cast<int>(rounded);
}

}  // namespace

const char* toString(ControllerKind kind) {
  return kind == ControllerKind::cmpcc ? "cmpcc" : "tracking";
}

void FlightSettings::validate() const {
  cmpcc.validate();
  simulator.validate();
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) {
      throw std::invalid_argument(std::string("FlightSettings.") + field + " = " +
                                  std::to_string(value) + ": must be " + rule);
    }
  };
  require(std::isfinite(command_rate) && command_rate > 0.0, "command_rate", command_rate, "> 0");
  // The upper bounds keep the log (one tick per command) within memory: an hour at 100 Hz is
  // 360000 ticks, far beyond a battery's flight time.
  require(std::isfinite(laps) && laps > 0.0 && laps <= kMaxLaps, "laps", laps, "in (0, 100]");
  require(std::isfinite(duration) && duration >= 0.0 && duration <= kMaxDuration, "duration",
          duration, "in [0, 3600] s");
  require(std::isfinite(timeout_factor) && timeout_factor >= 1.0, "timeout_factor", timeout_factor,
          ">= 1");
  require(plan_snapshot_every >= 0, "plan_snapshot_every", plan_snapshot_every, ">= 0");
  stepsPer(1.0 / command_rate, simulator.dt, "command_rate");
  stepsPer(cmpcc.mpc.dt, simulator.dt, "cmpcc.mpc.dt");
}

FlightLog runFlight(const Trajectory& reference, const Corridor& corridor,
                    const FlightSettings& settings, const FlightProgress& progress) {
  settings.validate();
  if (corridor.empty()) throw std::invalid_argument("runFlight: the corridor has no polyhedra");
  const auto wall_start = std::chrono::steady_clock::now();
  const double sim_dt = settings.simulator.dt;
  const int command_steps = stepsPer(1.0 / settings.command_rate, sim_dt, "command_rate");
  const int planner_steps = stepsPer(settings.cmpcc.mpc.dt, sim_dt, "cmpcc.mpc.dt");

  FlightLog log;
  log.controller = settings.controller;
  const double laps = reference.isClosed() ? settings.laps : 1.0;
  log.reference_duration = laps * reference.duration();
  log.vehicle_mass = settings.simulator.vehicle.mass;
  // Progress is counted from where the controller starts (a closed lap's seam is both 0 and T).
  double progress_origin = reference.startTime();
  bool origin_known = settings.controller == ControllerKind::tracking;
  const double end_time = settings.duration > 0.0
                              ? settings.duration
                              : settings.timeout_factor * log.reference_duration + 5.0;
  const long total_steps = std::lround(end_time / sim_dt);
  log.ticks.reserve(static_cast<std::size_t>(total_steps / command_steps + 2));
  log.timings.reserve(static_cast<std::size_t>(total_steps / planner_steps + 2));

  const TrajectorySample start = reference.evaluate(reference.startTime());
  QuadrotorState initial;
  initial.position = start.position;
  initial.velocity = settings.flying_start ? start.velocity : Eigen::Vector3d::Zero();
  initial.motor_rpm.setConstant(
      applyMismatch(settings.simulator.vehicle, settings.simulator.disturbances.mismatch)
          .hoverRpm());
  Simulator simulator(settings.simulator, initial);
  ClosestPointProjector path(reference, settings.cmpcc.projection);
  std::unique_ptr<CmpccController> controller;
  TrajectoryPlan active;
  TrajectoryPlan pending;
  double pending_ready = 0.0;
  bool has_pending = false;
  bool has_active = false;
  if (settings.controller == ControllerKind::cmpcc) {
    controller = std::make_unique<CmpccController>(reference, corridor, settings.cmpcc);
    active = TrajectoryPlan(settings.cmpcc.mpc.horizon, settings.cmpcc.mpc.dt);
    pending = active;
  }

  double closest_time = reference.startTime();
  FlightTick last_planner_info;
  long planner_count = 0;
  const long progress_steps = std::lround(1.0 / sim_dt);
  for (long step = 0; step <= total_steps; ++step) {
    const double time = step * sim_dt;
    if (progress && step % progress_steps == 0) progress(time, end_time);
    if (controller && step % planner_steps == 0) {
      const OdometrySample& odometry = simulator.odometry();
      const StateEstimate estimate{odometry.position, odometry.velocity};
      pending = controller->step(time, estimate);
      const StepReport& report = controller->lastStep();
      pending_ready = settings.apply_solve_latency ? time + 1e-6 * report.step_time_us : time;
      has_pending = true;
      last_planner_info.reference_time = report.reference_time;
      if (!origin_known) {
        progress_origin = report.reference_time;
        origin_known = true;
      }
      last_planner_info.polyhedron = report.polyhedron;
      last_planner_info.solve_status = static_cast<int>(report.solver.status);
      last_planner_info.plan_source = static_cast<int>(report.source);
      last_planner_info.iterations = report.solver.iterations;
      last_planner_info.tube_slack = report.max_tube_slack;
      last_planner_info.binding_tube_stages = report.binding_tube_stages;
      last_planner_info.disturbance_estimate = report.disturbance_estimate;
      log.timings.push_back(
          {time, report.solver.solve_time_us, report.step_time_us, report.solver.iterations});
      if (settings.plan_snapshot_every > 0 && planner_count % settings.plan_snapshot_every == 0) {
        PlanSnapshot snapshot;
        snapshot.time = time;
        for (int k = 0; k <= pending.horizon(); ++k) {
          const MpcState& state = pending.state(k);
          snapshot.positions.emplace_back(state(kAxisX), state(kAxisY), state(kAxisZ));
        }
        for (int k = 1; k <= pending.horizon(); ++k) {
          const PolygonTube& tube = controller->tube(k);
          std::vector<Eigen::Vector3d> polygon;
          for (int v = 0; v < tube.vertexCount(); ++v) {
            polygon.emplace_back(tube.vertices.row(v).transpose());
          }
          snapshot.tube_polygons.push_back(std::move(polygon));
        }
        log.plans.push_back(std::move(snapshot));
      }
      ++planner_count;
    }
    // The first plan is flown at once: before it there is no plan to keep flying (the empty
    // one would command the origin), and at its start it is the measured state.
    if (has_pending && (time >= pending_ready || !has_active)) {
      std::swap(active, pending);
      has_pending = false;
      has_active = true;
    }

    if (step % command_steps == 0) {
      PositionCommand command;
      double reference_time = 0.0;
      double progress_rate = 1.0;
      if (controller) {
        const PlanSample sample = active.sample(time);
        command.position = sample.position;
        command.velocity = sample.velocity;
        command.acceleration = sample.feedforward_acceleration;
        reference_time = sample.reference_time;
        progress_rate = sample.progress_rate;
      } else {
        reference_time = reference.startTime() + time;
        const TrajectorySample sample = reference.evaluate(reference.normalizeTime(reference_time));
        command.position = sample.position;
        command.velocity = sample.velocity;
        command.acceleration = sample.acceleration;
        if (!reference.isClosed() && reference_time > reference.endTime()) {
          command.velocity.setZero();
          command.acceleration.setZero();
        }
      }
      simulator.setCommand(command);

      const QuadrotorState& state = simulator.state();
      const Projection projection = path.project(state.position, closest_time);
      closest_time = unwrapNear(reference, projection.t, closest_time);
      FlightTick tick = last_planner_info;
      tick.time = time;
      tick.position = state.position;
      tick.velocity = state.velocity;
      tick.attitude = state.attitude;
      tick.command_position = command.position;
      tick.command_velocity = command.velocity;
      tick.command_acceleration = command.acceleration;
      tick.reference_time = reference_time;
      tick.progress_rate = progress_rate;
      tick.closest_time = closest_time;
      tick.tracking_error = projection.distance;
      tick.clearance = corridorClearance(corridor, state.position, tick.polyhedron);
      if (controller) tick.polyhedron = last_planner_info.polyhedron;
      tick.disturbance_force = simulator.lastStep().disturbance_force;
      tick.wind = simulator.lastStep().wind;
      log.ticks.push_back(tick);

      // Progress: the baseline's clock, CMPCC's re-timing. The open reference is reached when
      // the vehicle itself is at its end.
      const bool progressed = reference_time - progress_origin >= log.reference_duration - 1e-9;
      const bool at_end = reference.isClosed() ||
                          (state.position - reference.position(reference.endTime())).norm() < 0.25;
      if (!log.reached_end && progressed && at_end) {
        log.reached_end = true;
        log.flight_time = time;
        if (settings.duration <= 0.0) break;
      }
    }
    simulator.step();
  }
  if (!log.reached_end) log.flight_time = log.ticks.empty() ? 0.0 : log.ticks.back().time;
  bool exited = false;
  for (const FlightTick& tick : log.ticks) exited = exited || tick.clearance < 0.0;
  log.completed = log.reached_end && !exited;
  if (controller) log.statistics = controller->statistics();
  log.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return log;
}

}  // namespace cmpcc::sim
