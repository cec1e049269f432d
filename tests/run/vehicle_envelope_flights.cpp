// The vehicle envelope in closed-loop flights: the command never asks for more tilt than the
// vehicle has and the vehicle does not flip, after a 10 N s hit in 8 m/s of wind and in the
// replay of run 126 of the room study (which flipped the vehicle past 90 degrees without it);
// with the envelope switched off the same flights command beyond it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cmpcc/run/monte_carlo.hpp"
#include "cmpcc/run/monte_carlo_draw.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/scenario/scenario_flight.hpp"
#include "cmpcc/sim/flight_metrics.hpp"
#include "cmpcc/sim/flight_run.hpp"
#include "cmpcc/sim/vehicle_envelope.hpp"

namespace cmpcc::run {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

struct Tilts {
  double command = 0.0;  ///< largest angle of the commanded specific force from world z
  double vehicle = 0.0;  ///< largest angle of the body z axis from world z
};

Tilts tiltsOf(const sim::FlightLog& log, double gravity) {
  Tilts tilts;
  for (const sim::FlightTick& tick : log.ticks) {
    const Eigen::Vector3d& a = tick.command_acceleration;
    tilts.command = std::max(tilts.command, std::atan2(a.head<2>().norm(), a.z() + gravity));
    const Eigen::Vector3d body_z = tick.attitude.toRotationMatrix().col(2);
    tilts.vehicle = std::max(tilts.vehicle, std::acos(std::clamp(body_z.z(), -1.0, 1.0)));
  }
  return tilts;
}

TEST(VehicleEnvelopeFlights, TheSimulatedVehiclesEnvelopeComesFromItsParameters) {
  const sim::SimulatorSettings simulator;
  const VehicleEnvelope envelope = sim::vehicleEnvelope(simulator);
  EXPECT_TRUE(envelope.enabled);
  EXPECT_EQ(envelope.max_tilt, simulator.controller.max_tilt);
  EXPECT_EQ(envelope.gravity, simulator.vehicle.gravity);
  EXPECT_NEAR(envelope.max_thrust_acceleration,
              4.0 * simulator.vehicle.thrust_coefficient * 35000.0 * 35000.0 / 0.98, 1e-9);
  EXPECT_NEAR(envelope.max_thrust_acceleration / 9.81, 4.58, 0.01);
  EXPECT_EQ(envelope.min_thrust_acceleration, 0.5 * simulator.vehicle.gravity);
  EXPECT_NO_THROW(envelope.validate());
  // The scenarios carry it, switched off until asked for (`--set envelope.enabled=true`).
  const sim::FlightSettings settings =
      scenario::flightSettings(scenario::builtinScenario("figure-eight-calm"));
  EXPECT_FALSE(settings.cmpcc.envelope.enabled);
  EXPECT_EQ(settings.cmpcc.envelope.max_thrust_acceleration, envelope.max_thrust_acceleration);
}

// 10 N s (100 N for 0.1 s: 10 m/s of velocity change) in three directions at 11 s of the calm
// lap, in 8 m/s of wind along x: far beyond what any controller keeps inside (both leave), but
// the command stays within the 60 degrees and the vehicle upright. Without the envelope the same
// flights command up to 96 degrees.
TEST(VehicleEnvelopeFlights, ATenNewtonSecondHitInEightMetresPerSecondOfWindCommandsNoMoreTilt) {
  const Eigen::Vector3d forces[] = {{100.0, 0.0, 0.0}, {0.0, 100.0, 0.0}, {-70.7, 70.7, 0.0}};
  double worst_without = 0.0;
  for (const Eigen::Vector3d& force : forces) {
    SCOPED_TRACE(::testing::Message() << "hit " << force.transpose() << " N for 0.1 s");
    scenario::Scenario calm = scenario::builtinScenario("figure-eight-calm");
    sim::ImpulseDisturbance hit;
    hit.start_time = 11.0;
    hit.duration = 0.1;
    hit.force = force;
    calm.disturbances.impulses.push_back(hit);
    calm.disturbances.constant_wind = Eigen::Vector3d(8.0, 0.0, 0.0);
    sim::FlightSettings settings = scenario::flightSettings(calm);
    settings.cmpcc.envelope.enabled = true;
    const double max_tilt = settings.cmpcc.envelope.max_tilt;
    const Tilts with = tiltsOf(sim::runFlight(calm.reference, calm.corridor, settings), 9.81);
    settings.cmpcc.envelope.enabled = false;
    const Tilts without = tiltsOf(sim::runFlight(calm.reference, calm.corridor, settings), 9.81);
    std::printf(
        "hit %5.1f %5.1f N: command tilt %.1f deg, vehicle %.1f deg; without the "
        "envelope %.1f, %.1f deg\n",
        force.x(), force.y(), with.command / kDegree, with.vehicle / kDegree,
        without.command / kDegree, without.vehicle / kDegree);
    EXPECT_LE(with.command, max_tilt + 1e-9);
    EXPECT_LT(with.vehicle, 75.0 * kDegree);
    worst_without = std::max(worst_without, without.command);
  }
  EXPECT_GT(worst_without, 80.0 * kDegree);
}

// Run 126 of `cmpcc montecarlo --scenario room --runs 200 --seed 1`: a 2.7 N s hit towards the
// walls where the track is tightest, in 3.5 m/s of wind. Without the envelope the command asks
// for 17 m/s^2 horizontally (86 degrees), the vehicle tilts to 118 degrees, falls through the
// floor height and ends 1.6 m outside (3.9 m off the path). With it: no flip, back on the path.
TEST(VehicleEnvelopeFlights, RoomRun126NoLongerFlipsTheVehicle) {
  const scenario::Scenario room = scenario::builtinScenario("room");
  StudySpec spec;
  spec.scenario_argument = "room";
  spec.scenario_name = room.name;
  spec.seed = 1;
  spec.runs = 200;
  spec.ranges = room.montecarlo;
  sim::FlightSettings settings = studyFlightSettings(room, spec);
  const MonteCarloDraw draw = studyDraw(spec, 126, nominalFlightDuration(room.reference, settings));
  applyDraw(draw, spec.ranges, settings);
  settings.controller = sim::ControllerKind::cmpcc;
  settings.cmpcc.envelope.enabled = true;
  const double max_tilt = settings.cmpcc.envelope.max_tilt;
  const sim::FlightLog log = sim::runFlight(room.reference, room.corridor, settings);
  const sim::FlightMetrics metrics = sim::computeMetrics(log);
  const Tilts with = tiltsOf(log, 9.81);
  settings.cmpcc.envelope.enabled = false;
  const sim::FlightLog log_without = sim::runFlight(room.reference, room.corridor, settings);
  const sim::FlightMetrics without = sim::computeMetrics(log_without);
  const Tilts tilts_without = tiltsOf(log_without, 9.81);
  std::printf(
      "run 126: command tilt %.1f deg, vehicle %.1f deg, max error %.3f m, min clearance "
      "%.3f m, %d exits; without the envelope %.1f, %.1f deg, %.3f m, %.3f m, %d exits\n",
      with.command / kDegree, with.vehicle / kDegree, metrics.max_tracking_error_m,
      metrics.min_clearance_m, metrics.corridor_exits, tilts_without.command / kDegree,
      tilts_without.vehicle / kDegree, without.max_tracking_error_m, without.min_clearance_m,
      without.corridor_exits);
  EXPECT_LE(with.command, max_tilt + 1e-9);
  EXPECT_LT(with.vehicle, 75.0 * kDegree);
  EXPECT_LT(metrics.max_tracking_error_m, 0.5);
  EXPECT_GT(metrics.min_clearance_m, -0.05);
  EXPECT_TRUE(metrics.reached_end);
  // The mechanism: without the envelope this run flips.
  EXPECT_GT(tilts_without.vehicle, 90.0 * kDegree);
  EXPECT_GT(without.max_tracking_error_m, 1.0);
}

}  // namespace
}  // namespace cmpcc::run
