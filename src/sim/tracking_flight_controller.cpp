#include "cmpcc/sim/tracking_flight_controller.hpp"

namespace cmpcc::sim {

TrackingFlightController::TrackingFlightController(const Trajectory& reference)
    : reference_(&reference), progress_origin_(reference.startTime()) {}

PlannerTiming TrackingFlightController::plan(double time, const OdometrySample&, double) {
  PlannerTiming timing;
  timing.time = time;
  return timing;
}

FlightCommand TrackingFlightController::command(double time, const PositionCommand& held) const {
  const Trajectory& flown = *reference_;
  FlightCommand command;
  command.setpoint = held;
  command.reference_time = flown.startTime() + time;
  const TrajectorySample sample = flown.evaluate(flown.normalizeTime(command.reference_time));
  command.setpoint.position = sample.position;
  command.setpoint.velocity = sample.velocity;
  command.setpoint.acceleration = sample.acceleration;
  if (!flown.isClosed() && command.reference_time > flown.endTime()) {
    command.setpoint.velocity.setZero();
    command.setpoint.acceleration.setZero();
  }
  return command;
}

}  // namespace cmpcc::sim
