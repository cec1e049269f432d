// The failure classifier of studies: its rules on constructed logs (a fault, no room, the
// controller's own) and on flights (a hit no vehicle with this envelope stops within the
// corridor is beyond the envelope, for both controllers).

#include "cmpcc/run/failure_cause.hpp"

#include <gtest/gtest.h>

#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/scenario/scenario_flight.hpp"

namespace cmpcc::run {
namespace {

// An axis-aligned box around `centre` with the half-widths `half`.
Corridor boxAround(const Eigen::Vector3d& centre, const Eigen::Vector3d& half) {
  Polyhedron::Normals normals(6, 3);
  Eigen::VectorXd offsets(6);
  for (int axis = 0; axis < 3; ++axis) {
    normals.row(2 * axis) = Eigen::Vector3d::Unit(axis).transpose();
    normals.row(2 * axis + 1) = -Eigen::Vector3d::Unit(axis).transpose();
    offsets(2 * axis) = centre(axis) + half(axis);
    offsets(2 * axis + 1) = -(centre(axis) - half(axis));
  }
  return Corridor({Polyhedron(normals, offsets)});
}

// One row outside the corridor at the reference's start, still air.
sim::FlightLog exitAtStart(const Trajectory& reference) {
  sim::FlightLog log;
  sim::FlightTick tick;
  tick.time = 1.0;
  tick.position = reference.position(reference.startTime()) + Eigen::Vector3d(0.0, 0.0, 0.6);
  tick.closest_time = reference.startTime();
  tick.clearance = -0.1;
  log.ticks.push_back(tick);
  return log;
}

TEST(FailureCause, TheRulesInTheirOrder) {
  const Trajectory reference = scenario::figureEightReference();
  const Eigen::Vector3d start = reference.position(reference.startTime());
  const sim::FlightSettings settings;
  const sim::FlightLog log = exitAtStart(reference);
  sim::FlightMetrics metrics;
  metrics.completed = true;
  const Corridor roomy = boxAround(start, Eigen::Vector3d(0.5, 0.5, 0.5));
  EXPECT_EQ(classifyFailure(log, metrics, settings, reference, roomy), FailureCause::none);
  metrics.completed = false;
  // Out with the reference 0.5 m from every wall, in still air, no hit: the controller's own.
  EXPECT_EQ(classifyFailure(log, metrics, settings, reference, roomy), FailureCause::controller);
  // The reference itself 5 mm from a wall there: no room.
  const Corridor tight =
      boxAround(start + Eigen::Vector3d(0.0, 0.0, 0.495), Eigen::Vector3d(0.5, 0.5, 0.5));
  EXPECT_EQ(classifyFailure(log, metrics, settings, reference, tight), FailureCause::no_room);
  // A fallback comes first.
  metrics.fallbacks = 1;
  EXPECT_EQ(classifyFailure(log, metrics, settings, reference, tight), FailureCause::fault);
}

// 10 N s across the 0.5 m half-width lap: 10.2 m/s on the 0.98 kg vehicle, which needs at least
// 10.2 (0.05 + 0.087) + 10.2^2 / (2 g tan 60) = 4.5 m to stop: beyond the envelope for both.
// 0.5 N s (0.5 m/s, 5 cm to stop) is not.
TEST(FailureCause, AHitNoVehicleStopsWithinTheCorridorIsBeyondTheEnvelope) {
  for (const double force : {100.0, 5.0}) {
    scenario::Scenario calm = scenario::builtinScenario("figure-eight-calm");
    sim::ImpulseDisturbance hit;
    hit.start_time = 11.0;
    hit.duration = 0.1;
    hit.force = Eigen::Vector3d(force, 0.0, 0.0);
    calm.disturbances.impulses.push_back(hit);
    for (const sim::ControllerKind kind :
         {sim::ControllerKind::cmpcc, sim::ControllerKind::tracking}) {
      const sim::FlightSettings settings = scenario::flightSettings(calm, kind);
      const sim::FlightLog log = sim::runFlight(calm.reference, calm.corridor, settings);
      const sim::FlightMetrics metrics = sim::computeMetrics(log);
      const FailureCause cause =
          classifyFailure(log, metrics, settings, calm.reference, calm.corridor);
      SCOPED_TRACE(::testing::Message() << force << " N, " << sim::toString(kind));
      if (force > 50.0) {
        EXPECT_FALSE(metrics.completed);
        EXPECT_EQ(cause, FailureCause::beyond_envelope);
      } else {
        EXPECT_NE(cause, FailureCause::beyond_envelope);
      }
    }
  }
}

}  // namespace
}  // namespace cmpcc::run
