#include "cmpcc/run/failure_cause.hpp"

#include <algorithm>
#include <cmath>

#include "cmpcc/local/local_corridor_cutter.hpp"
#include "cmpcc/sim/disturbance.hpp"
#include "cmpcc/sim/vehicle_envelope.hpp"

namespace cmpcc::run {
namespace {

// Farthest (m) and step (m) of the walk along a hit's direction to the corridor's boundary.
constexpr double kRayLength = 10.0;
constexpr double kRayStep = 0.005;
// A hit counts for an exit that begins within this long (s) after it.
constexpr double kHitWindow = 1.0;

// Largest margin by which `point` is inside some polyhedron (> 0 inside, m).
double clearanceOf(const Corridor& corridor, const Eigen::Vector3d& point) {
  double best = -1e300;
  for (const Polyhedron& polyhedron : corridor.polyhedra()) {
    best = std::max(best, -polyhedron.signedDistance(point));
  }
  return best;
}

// Distance (m) from `start` along `direction` (unit) to where the corridor's union ends.
double clearanceAlong(const Corridor& corridor, const Eigen::Vector3d& start,
                      const Eigen::Vector3d& direction) {
  for (double s = 0.0; s <= kRayLength; s += kRayStep) {
    if (clearanceOf(corridor, start + s * direction) < 0.0) return s;
  }
  return kRayLength;
}

// The air's force on the vehicle per unit of true mass (m/s^2): drag on the air-relative
// velocity, as the simulator applies it.
Eigen::Vector3d windPush(const sim::FlightTick& tick, const sim::QuadrotorParams& vehicle) {
  const Eigen::Vector3d relative = tick.wind - tick.velocity;
  const Eigen::Vector3d still = -tick.velocity;
  // Only the wind's part: the drag the vehicle would feel in still air is its own motion's.
  return vehicle.drag_coefficient * (relative.norm() * relative - still.norm() * still) /
         vehicle.mass;
}

}  // namespace

const char* toString(FailureCause cause) {
  switch (cause) {
    case FailureCause::none:
      return "none";
    case FailureCause::fault:
      return "fault";
    case FailureCause::beyond_envelope:
      return "beyond_envelope";
    case FailureCause::no_room:
      return "no_room";
    case FailureCause::controller:
      return "controller";
    case FailureCause::collision:
      return "collision";
    case FailureCause::detour:
      return "detour";
    case FailureCause::stopped:
      return "stopped";
  }
  return "unknown";
}

FailureCause classifyFailure(const sim::FlightLog& log, const sim::FlightMetrics& metrics,
                             const sim::FlightSettings& settings, const Trajectory& reference,
                             const Corridor& corridor) {
  if (metrics.completed) return FailureCause::none;
  // A local corridor's no-corridor stops are the controller's answer to the points, not faults.
  const long local_stops = static_cast<long>(log.statistics.local_corridor_failures);
  if (metrics.fallbacks > local_stops || metrics.rejected_estimates > 0 || metrics.resets > 0) {
    return FailureCause::fault;
  }
  const sim::FlightTick* exit = nullptr;
  const sim::FlightTick* contact = nullptr;
  for (const sim::FlightTick& tick : log.ticks) {
    if (exit == nullptr && tick.clearance < 0.0) exit = &tick;
    if (contact == nullptr && tick.obstacle_distance < 0.0) contact = &tick;
  }
  // In contact before leaving the corridor: an obstacle the corridor was not cut around.
  if (contact != nullptr && (exit == nullptr || contact->time <= exit->time)) {
    return FailureCause::collision;
  }
  if (exit == nullptr) {
    // Late without leaving (a timeout): a local corridor that stopped for the points, else
    // nothing pushed it out.
    const bool stopped_for_points =
        log.local_corridor && (local_stops > 0 || log.statistics.local_blocked_steps > 0);
    return stopped_for_points ? FailureCause::stopped : FailureCause::controller;
  }
  if (log.local_corridor &&
      exit->local_status == static_cast<int>(local::LocalCorridorStatus::detoured)) {
    return FailureCause::detour;
  }

  const sim::QuadrotorParams vehicle =
      sim::applyMismatch(settings.simulator.vehicle, settings.simulator.disturbances.mismatch);
  const VehicleEnvelope envelope = sim::vehicleEnvelope(settings.simulator);
  // Horizontal authority at the thrust that holds altitude.
  const double authority = envelope.gravity * std::tan(envelope.max_tilt);
  // The attitude loop's lag: how long the vehicle keeps drifting before it brakes.
  const double reaction = settings.simulator.controller.angular_rate_gain.x() /
                          settings.simulator.controller.rotation_gain.x();

  // A push the tilt cannot hold against while following the reference where the vehicle left:
  // the command the reference's acceleration and the push together need is beyond the cone.
  const double t = reference.normalizeTime(exit->closest_time);
  const TrajectorySample at_exit = reference.evaluate(t);
  const Eigen::Vector3d needed = at_exit.acceleration - windPush(*exit, vehicle);
  if (needed.head<2>().norm() >= authority) return FailureCause::beyond_envelope;

  // A hit that cannot be stopped within the clearance along its direction.
  for (const sim::ImpulseDisturbance& hit : settings.simulator.disturbances.impulses) {
    const double impulse = hit.force.norm() * hit.duration;
    if (!(impulse > 0.0) || exit->time < hit.start_time ||
        exit->time > hit.start_time + hit.duration + kHitWindow) {
      continue;
    }
    const sim::FlightTick* at_hit = &log.ticks.front();
    for (const sim::FlightTick& tick : log.ticks) {
      if (tick.time > hit.start_time) break;
      at_hit = &tick;
    }
    const Eigen::Vector3d direction = hit.force.normalized();
    const double speed = impulse / vehicle.mass;
    const double braking =
        std::max(authority - std::max(0.0, windPush(*at_hit, vehicle).dot(direction)), 1e-6);
    const double stopping =
        speed * (0.5 * hit.duration + reaction) + speed * speed / (2.0 * braking);
    if (stopping > clearanceAlong(corridor, at_hit->position, direction)) {
      return FailureCause::beyond_envelope;
    }
  }

  // No room: where the vehicle left, the reference itself is within the tracking error of the
  // wall.
  if (clearanceOf(corridor, at_exit.position) < kNoRoomClearance) {
    return FailureCause::no_room;
  }
  return FailureCause::controller;
}

}  // namespace cmpcc::run
