#include "cmpcc/sim/flight_run.hpp"
#include "cmpcc/sim/thread_cpu_clock.hpp"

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

// Keeps a projected (wrapped) time continuous with the previous unwrapped one on a closed lap.
double unwrapNear(const Trajectory& reference, double wrapped, double previous_unwrapped) {
  if (!reference.isClosed()) return wrapped;
  return previous_unwrapped + reference.lapOffset(wrapped, previous_unwrapped);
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

bool faultActive(const OdometryFault& fault, double time, double planner_period) {
  const double length = fault.duration > 0.0 ? fault.duration : planner_period;
  return time >= fault.start_time && time < fault.start_time + length;
}

// The sample the planner receives at `time`: the odometry's newest, changed by the faults active
// then. `previous` is what the planner received at its previous step (a dropout keeps it, a
// frozen estimator repeats its values). Returns true when a fault changed the sample.
bool faultedSample(const std::vector<OdometryFault>& faults, double time, double planner_period,
                   const OdometrySample& previous, OdometrySample& sample) {
  bool faulted = false;
  for (const OdometryFault& fault : faults) {
    if (!faultActive(fault, time, planner_period)) continue;
    faulted = true;
    switch (fault.kind) {
      case OdometryFaultKind::nan:
      case OdometryFaultKind::inf: {
        const double value = fault.kind == OdometryFaultKind::nan
                                 ? std::numeric_limits<double>::quiet_NaN()
                                 : std::numeric_limits<double>::infinity();
        sample.position.setConstant(value);
        sample.velocity.setConstant(value);
        sample.attitude.coeffs().setConstant(value);
        sample.angular_velocity.setConstant(value);
        break;
      }
      case OdometryFaultKind::dropout:
        sample = previous;
        break;
      case OdometryFaultKind::frozen: {
        const double stamp = sample.stamp;
        sample = previous;
        sample.stamp = stamp;
        break;
      }
    }
  }
  return faulted;
}

}  // namespace

QuadrotorState initialFlightState(const Trajectory& reference, const FlightSettings& settings) {
  const TrajectorySample start = reference.evaluate(reference.startTime());
  QuadrotorState initial;
  initial.position = start.position + settings.initial_position_offset;
  initial.velocity = settings.flying_start ? start.velocity : Eigen::Vector3d::Zero();
  initial.motor_rpm.setConstant(
      applyMismatch(settings.simulator.vehicle, settings.simulator.disturbances.mismatch)
          .hoverRpm());
  return initial;
}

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

const char* toString(ControllerKind kind) {
  return kind == ControllerKind::cmpcc ? "cmpcc" : "tracking";
}

namespace {

using S = FlightSettings;

// The log holds one tick per command, so its length is the flight's (at most duration, or laps
// reference durations, or timeout_factor reference durations + 5 s) times command_rate: the
// upper bounds keep it within memory (an hour at 100 Hz is 360000 ticks, far beyond a
// battery's flight time).
constexpr SettingField<S> kFlightFields[] = {
    realSetting<S>(
        "command_rate", &S::command_rate, "Hz", closedRange(1.0, 1000.0),
        "Rate of the position command to the flight controller; its period must be a multiple of "
        "the simulator step (1 ms by default, hence <= 1000 Hz); below 1 Hz the vehicle flies "
        "open loop for seconds."),
    realSetting<S>("laps", &S::laps, "", openBelowRange(0.0, kMaxLaps),
                   "Closed reference: laps to fly (an open one ends at its end); at "
                   "most 100 keeps the log within memory."),
    realSetting<S>("duration", &S::duration, "s", closedRange(0.0, kMaxDuration),
                   "> 0: fly exactly this long instead of until completion; at most an "
                   "hour (360000 ticks at 100 Hz)."),
    realSetting<S>(
        "timeout_factor", &S::timeout_factor, "", closedRange(1.0, 10.0),
        "A flight not completed by this factor times the reference's duration (+ 5 s) is stopped "
        "and reported not completed; above 10 a stuck flight only fills the log."),
    realSetting<S>("vehicle_radius", &S::vehicle_radius, "m", closedRange(0.0, 5.0),
                   "Radius of the ball the vehicle occupies for the collision metric (the "
                   "distance to the true obstacles, unmapped ones included); the planner's "
                   "default inflation radius."),
};

}  // namespace

SettingFields<FlightSettings> flightSettingFields() {
  return {kFlightFields, sizeof(kFlightFields) / sizeof(kFlightFields[0])};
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
  checkSettingFields(flightSettingFields(), *this, "FlightSettings.");
  for (int axis = 0; axis < 3; ++axis) {
    require(std::isfinite(initial_position_offset[axis]), "initial_position_offset",
            initial_position_offset[axis], "finite");
  }
  require(plan_snapshot_every >= 0, "plan_snapshot_every", plan_snapshot_every, ">= 0");
  stepsPer(1.0 / command_rate, simulator.dt, "command_rate");
  stepsPer(cmpcc.mpc.dt, simulator.dt, "cmpcc.mpc.dt");
  faults.validate();
  if (range_sensor_enabled) range_sensor.validate();
  const double plan_length = cmpcc.mpc.horizon * cmpcc.mpc.dt;
  if (faults.solve_latency >= plan_length) {
    throw std::invalid_argument(
        "FlightSettings.faults.solve_latency = " + std::to_string(faults.solve_latency) +
        ": must be shorter than a plan (horizon x dt = " + std::to_string(plan_length) + " s)");
  }
  if ((!faults.corridor_swaps.empty() || !faults.reference_swaps.empty()) && duration <= 0.0) {
    throw std::invalid_argument(
        "FlightSettings.faults: a corridor or reference swap needs duration > 0 (the end of the "
        "flight is not defined by the first reference)");
  }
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

  Simulator simulator(settings.simulator, initialFlightState(reference, settings));
  const Trajectory* flown_reference = &reference;
  const Corridor* flown_corridor = &corridor;
  std::vector<bool> corridor_swapped(settings.faults.corridor_swaps.size(), false);
  std::vector<bool> reference_swapped(settings.faults.reference_swaps.size(), false);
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

  std::unique_ptr<RangeSensor> sensor;
  const ObstacleField nothing;
  const ObstacleField& seen = settings.obstacles ? *settings.obstacles : nothing;
  // A controller cutting its corridor from a point cloud sees the range sensor's scans: the
  // latest delivered one, kept here for as long as the controller holds a view of it.
  const bool local_corridor =
      controller && settings.cmpcc.corridorSource() != CorridorSource::global;
  std::vector<Eigen::Vector3d> controller_cloud;
  if (settings.range_sensor_enabled || local_corridor) {
    sensor = std::make_unique<RangeSensor>(settings.range_sensor);
  }

  double closest_time = reference.startTime();
  FlightTick last_planner_info;
  long planner_count = 0;
  OdometrySample planner_odometry = simulator.odometry();
  OdometrySample observed_odometry = planner_odometry;
  const long progress_steps = std::lround(1.0 / sim_dt);
  for (long step = 0; step <= total_steps; ++step) {
    const double time = step * sim_dt;
    if (progress && step % progress_steps == 0) progress(time, end_time);
    for (std::size_t i = 0; i < corridor_swapped.size(); ++i) {
      const CorridorSwap& swap = settings.faults.corridor_swaps[i];
      if (corridor_swapped[i] || time < swap.time) continue;
      corridor_swapped[i] = true;
      flown_corridor = &swap.corridor;
      if (controller) controller->replaceCorridor(swap.corridor);
    }
    for (std::size_t i = 0; i < reference_swapped.size(); ++i) {
      const ReferenceSwap& swap = settings.faults.reference_swaps[i];
      if (reference_swapped[i] || time < swap.time) continue;
      reference_swapped[i] = true;
      flown_reference = &swap.reference;
      if (controller) controller->replaceReference(swap.reference);
      path = ClosestPointProjector(swap.reference, settings.cmpcc.projection);
      closest_time = path.projectGlobal(simulator.state().position).t;
    }
    if (controller && simulator.newOdometry()) {
      // The disturbance observer at odometry rate (disturbance_observer.odometry_rate; otherwise
      // observe() does nothing): the same faults as the planner's samples.
      OdometrySample odometry = simulator.odometry();
      faultedSample(settings.faults.odometry, time, settings.cmpcc.mpc.dt, observed_odometry,
                    odometry);
      observed_odometry = odometry;
      if (controller->observe(time, {odometry.position, odometry.velocity, odometry.stamp})) {
        active.setDisturbanceAcceleration(controller->plan().disturbanceAcceleration());
        pending.setDisturbanceAcceleration(controller->plan().disturbanceAcceleration());
      }
    }
    if (controller && step % planner_steps == 0 && has_pending) {
      // The planner is still busy with the previous (slow) solve: this step does not start.
      ++log.skipped_planner_steps;
    } else if (controller && step % planner_steps == 0) {
      OdometrySample odometry = simulator.odometry();
      if (faultedSample(settings.faults.odometry, time, settings.cmpcc.mpc.dt, planner_odometry,
                        odometry)) {
        ++log.faulted_odometry_steps;
      }
      planner_odometry = odometry;
      const StateEstimate estimate{odometry.position, odometry.velocity, odometry.stamp};
      const double cpu_start = threadCpuTimeUs();
      pending = controller->step(time, estimate);
      const double step_cpu_us = threadCpuTimeUs() - cpu_start;
      const StepReport& report = controller->lastStep();
      pending_ready = time + settings.faults.solve_latency +
                      (settings.apply_solve_latency ? 1e-6 * report.step_time_us : 0.0);
      // A controller that has used no estimate yet has no plan to fly: the vehicle keeps the
      // simulator's initial hold command.
      has_pending = controller->initialized();
      last_planner_info.reference_time = report.reference_time;
      if (!origin_known) {
        progress_origin = report.reference_time;
        origin_known = true;
      }
      last_planner_info.polyhedron = report.polyhedron;
      last_planner_info.solve_status = static_cast<int>(report.solver.status);
      last_planner_info.plan_source = static_cast<int>(report.source);
      last_planner_info.failure = static_cast<int>(report.failure);
      last_planner_info.iterations = report.solver.iterations;
      last_planner_info.tube_slack = report.max_tube_slack;
      last_planner_info.binding_tube_stages = report.binding_tube_stages;
      last_planner_info.disturbance_estimate = report.disturbance_estimate;
      log.timings.push_back({time, report.solver.solve_time_us, report.step_time_us,
                             report.solver.iterations, step_cpu_us});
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
      PositionCommand command = simulator.command();
      double reference_time = 0.0;
      double progress_rate = 1.0;
      if (controller && has_active) {
        const PlanSample sample = active.sample(time);
        command.position = sample.position;
        command.velocity = sample.velocity;
        command.acceleration = sample.feedforward_acceleration;
        reference_time = sample.reference_time;
        progress_rate = sample.progress_rate;
      } else if (!controller) {
        const Trajectory& flown = *flown_reference;
        reference_time = flown.startTime() + time;
        const TrajectorySample sample = flown.evaluate(flown.normalizeTime(reference_time));
        command.position = sample.position;
        command.velocity = sample.velocity;
        command.acceleration = sample.acceleration;
        if (!flown.isClosed() && reference_time > flown.endTime()) {
          command.velocity.setZero();
          command.acceleration.setZero();
        }
      }
      simulator.setCommand(command);

      const QuadrotorState& state = simulator.state();
      const Projection projection = path.project(state.position, closest_time);
      closest_time = unwrapNear(*flown_reference, projection.t, closest_time);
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
      tick.clearance = corridorClearance(*flown_corridor, state.position, tick.polyhedron);
      if (controller) tick.polyhedron = last_planner_info.polyhedron;
      if (settings.obstacles) {
        tick.obstacle_distance =
            settings.obstacles->distance(state.position, time) - settings.vehicle_radius;
      }
      tick.disturbance_force = simulator.lastStep().disturbance_force;
      tick.wind = simulator.lastStep().wind;
      log.ticks.push_back(tick);

      // Progress: the baseline's clock, CMPCC's re-timing. The open reference is reached when
      // the vehicle itself is at its end.
      const bool progressed = reference_time - progress_origin >= log.reference_duration - 1e-9;
      const bool at_end =
          reference.isClosed() ||
          (state.position - reference.position(reference.endTime())).norm() < kEndReachedDistance;
      if (!log.reached_end && progressed && at_end) {
        log.reached_end = true;
        log.flight_time = time;
        if (settings.duration <= 0.0) break;
      }
    }
    if (sensor) {
      const QuadrotorState& state = simulator.state();
      sensor->update(seen, time, state.position, state.attitude);
      for (RangeScan& scan : sensor->takeDelivered(time)) {
        ++log.range_scans;
        log.range_points += static_cast<long>(scan.points.size());
        if (settings.range_scans) settings.range_scans(scan);
        if (local_corridor) {
          controller_cloud = std::move(scan.points);
          controller->setPointCloud(local::PointSpan(controller_cloud), scan.time);
        }
      }
    }
    simulator.step();
  }
  if (!log.reached_end) log.flight_time = log.ticks.empty() ? 0.0 : log.ticks.back().time;
  bool exited = false;
  bool collided = false;
  for (const FlightTick& tick : log.ticks) {
    exited = exited || tick.clearance < 0.0;
    collided = collided || tick.obstacle_distance < 0.0;
  }
  log.has_obstacles = settings.obstacles != nullptr;
  log.completed = log.reached_end && !exited && !collided;
  if (controller) log.statistics = controller->statistics();
  log.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return log;
}

}  // namespace cmpcc::sim
