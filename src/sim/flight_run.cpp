#include "cmpcc/sim/flight_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/sim/cmpcc_flight_controller.hpp"
#include "cmpcc/sim/fault_injector.hpp"
#include "cmpcc/sim/flight_controller.hpp"
#include "cmpcc/sim/flight_end.hpp"
#include "cmpcc/sim/flight_recorder.hpp"
#include "cmpcc/sim/tracking_flight_controller.hpp"

namespace cmpcc::sim {
namespace {

constexpr double kMaxLaps = 100.0;
constexpr double kMaxDuration = 3600.0;  // s

int stepsPer(double period, double dt, const char* field) {
  const double ratio = period / dt;
  const long rounded = std::lround(ratio);
  if (rounded < 1 || std::abs(ratio - static_cast<double>(rounded)) > 1e-6 * ratio) {
    throw std::invalid_argument(
        std::string("FlightSettings.") + field + ": period " + shortestNumberText(period) +
        " s is not a multiple of the simulator step " + shortestNumberText(dt));
  }
  return static_cast<int>(rounded);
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
                                  shortestNumberText(value) + ": must be " + rule);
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
  if (range_sensor_enabled || cmpcc.corridorSource() != CorridorSource::global) {
    range_sensor.validate();
    local_cloud.validate();
  }
  const double plan_length = cmpcc.mpc.horizon * cmpcc.mpc.dt;
  if (faults.solve_latency >= plan_length) {
    throw std::invalid_argument(
        "FlightSettings.faults.solve_latency = " + shortestNumberText(faults.solve_latency) +
        ": must be shorter than a plan (horizon x dt = " + shortestNumberText(plan_length) + " s)");
  }
  if ((!faults.corridor_swaps.empty() || !faults.reference_swaps.empty()) && duration <= 0.0) {
    throw std::invalid_argument(
        "FlightSettings.faults: a corridor or reference swap needs duration > 0 (the end of the "
        "flight is not defined by the first reference)");
  }
}

namespace {

// The flight's rates as simulator steps, and its length.
struct FlightClock {
  double dt = 0.0;
  int command_steps = 1;
  int planner_steps = 1;
  long progress_steps = 1;
  double reference_duration = 0.0;  // laps x lap time, or the open reference's duration
  double end_time = 0.0;            // s: the duration asked for, or the timeout
  long total_steps = 0;
};

FlightClock flightClock(const Trajectory& reference, const FlightSettings& settings) {
  FlightClock clock;
  clock.dt = settings.simulator.dt;
  clock.command_steps = stepsPer(1.0 / settings.command_rate, clock.dt, "command_rate");
  clock.planner_steps = stepsPer(settings.cmpcc.mpc.dt, clock.dt, "cmpcc.mpc.dt");
  clock.progress_steps = std::lround(1.0 / clock.dt);
  const double laps = reference.isClosed() ? settings.laps : 1.0;
  clock.reference_duration = laps * reference.duration();
  clock.end_time = settings.duration > 0.0
                       ? settings.duration
                       : settings.timeout_factor * clock.reference_duration + 5.0;
  clock.total_steps = std::lround(clock.end_time / clock.dt);
  return clock;
}

std::unique_ptr<FlightController> makeFlightController(const Trajectory& reference,
                                                       const Corridor& corridor,
                                                       const FlightSettings& settings) {
  if (settings.controller == ControllerKind::tracking) {
    return std::make_unique<TrackingFlightController>(reference);
  }
  return std::make_unique<CmpccFlightController>(reference, corridor, settings);
}

// The swaps whose time has come, to the controller and to what the recorder measures against.
void applySwaps(double time, FaultInjector& faults, const Simulator& simulator,
                FlightController& controller, FlightRecorder& recorder) {
  while (const CorridorSwap* swap = faults.corridorSwapDue(time)) {
    controller.replaceCorridor(swap->corridor);
    recorder.replaceCorridor(swap->corridor);
  }
  while (const ReferenceSwap* swap = faults.referenceSwapDue(time)) {
    controller.replaceReference(swap->reference);
    recorder.replaceReference(swap->reference, simulator.state().position);
  }
}

// The simulated range sensor, on when asked for or when the controller cuts its corridor from
// scans: it scans the true solids from the true pose, and each scan it delivers is counted,
// handed to the settings' callback and then to the controller.
class ScanFeed {
 public:
  ScanFeed(const FlightSettings& settings, bool controller_needs_scans)
      : seen_(settings.obstacles ? *settings.obstacles : nothing_),
        callback_(settings.range_scans) {
    if (settings.range_sensor_enabled || controller_needs_scans) {
      sensor_ = std::make_unique<RangeSensor>(settings.range_sensor);
    }
  }

  void update(double time, const QuadrotorState& state, FlightController& controller,
              FlightRecorder& recorder) {
    if (!sensor_) return;
    sensor_->update(seen_, time, state.position, state.attitude);
    for (RangeScan& scan : sensor_->takeDelivered(time)) {
      recorder.scanDelivered(scan);
      if (callback_) callback_(scan);
      controller.receiveScan(scan);
    }
  }

 private:
  const ObstacleField nothing_;
  const ObstacleField& seen_;
  const std::function<void(const RangeScan&)>& callback_;
  std::unique_ptr<RangeSensor> sensor_;
};

}  // namespace

FlightLog runFlight(const Trajectory& reference, const Corridor& corridor,
                    const FlightSettings& settings, const FlightProgress& progress) {
  settings.validate();
  if (corridor.empty()) throw std::invalid_argument("runFlight: the corridor has no polyhedra");
  const auto wall_start = std::chrono::steady_clock::now();
  const FlightClock clock = flightClock(reference, settings);
  Simulator simulator(settings.simulator, initialFlightState(reference, settings));
  const std::unique_ptr<FlightController> controller =
      makeFlightController(reference, corridor, settings);
  FaultInjector faults(settings.faults, settings.cmpcc.mpc.dt, simulator.odometry());
  FlightRecorder recorder(reference, corridor, settings, clock.reference_duration,
                          static_cast<std::size_t>(clock.total_steps / clock.command_steps + 2),
                          static_cast<std::size_t>(clock.total_steps / clock.planner_steps + 2));
  ScanFeed scans(settings, controller->needsScans());

  for (long step = 0; step <= clock.total_steps; ++step) {
    const double time = step * clock.dt;
    if (progress && step % clock.progress_steps == 0) progress(time, clock.end_time);
    applySwaps(time, faults, simulator, *controller, recorder);
    if (simulator.newOdometry() && controller->takesOdometrySamples()) {
      controller->observe(time, faults.observedOdometry(time, simulator.odometry()));
    }
    if (step % clock.planner_steps == 0 && controller->hasPlanner()) {
      if (controller->plannerBusy()) {
        recorder.skippedPlannerStep();
      } else {
        const OdometrySample odometry = faults.plannerOdometry(time, simulator.odometry());
        recorder.plannerStep(controller->plan(time, odometry, faults.solveLatency()), *controller);
      }
    }
    controller->releasePlan(time);
    if (step % clock.command_steps == 0) {
      const FlightCommand command = controller->command(time, simulator.command());
      simulator.setCommand(command.setpoint);
      recorder.recordTick(time, simulator, command, *controller);
      const double covered = command.reference_time - controller->progressOrigin();
      if (!recorder.reachedEnd() && flightEndReached(reference, covered, clock.reference_duration,
                                                     simulator.state().position)) {
        recorder.markEnd(time);
        if (settings.duration <= 0.0) break;
      }
    }
    scans.update(time, simulator.state(), *controller, recorder);
    simulator.step();
  }
  FlightLog log = recorder.finish(*controller, faults.faultedOdometrySteps());
  log.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return log;
}

}  // namespace cmpcc::sim
