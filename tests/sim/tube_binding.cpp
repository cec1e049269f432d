// Flights where the tube decides: the figure-eight with its corridor raised so that the reference
// runs 2 cm above the floor of every box (the way a planner's reference skims a wall), under a
// downdraft over half of the lap. With the tube CMPCC keeps its margin and stays inside; the
// same flight without the tube, and the tracking baseline, touch the floor.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "cmpcc/geometry/corridor_validation.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/scenario/scenario_flight.hpp"
#include "cmpcc/sim/flight_metrics.hpp"
#include "cmpcc/sim/flight_run.hpp"

namespace cmpcc::sim {
namespace {

// The built-in boxes are 0.35 m half-height about the reference: raised by 0.33 m, the floor is
// 2 cm under the reference everywhere (their chamfers only cut the upper and lower edges).
constexpr double kRaise = 0.33;

Corridor raisedCorridor() {
  const Corridor original = scenario::figureEightCorridor();
  std::vector<Polyhedron> raised;
  for (const Polyhedron& polyhedron : original.polyhedra()) {
    Eigen::VectorXd offsets = polyhedron.offsets();
    for (Eigen::Index face = 0; face < offsets.size(); ++face) {
      offsets(face) += polyhedron.normals()(face, 2) * kRaise;
    }
    raised.emplace_back(polyhedron.normals(), offsets);
  }
  return Corridor(std::move(raised));
}

scenario::Scenario skimmingScenario(bool downdraft) {
  scenario::Scenario skimming = scenario::builtinScenario("figure-eight-calm");
  skimming.corridor = raisedCorridor();
  if (downdraft) {
    // 8 m/s down over x > 0 (the right loop): about 1.4 N of drag, 1.4 m/s^2, entered and left
    // through sharp edges, so the disturbance estimate has transients to catch up with.
    FanDisturbance fan;
    fan.region.box_min = Eigen::Vector3d(0.0, -10.0, -10.0);
    fan.region.box_max = Eigen::Vector3d(10.0, 10.0, 10.0);
    fan.wind = Eigen::Vector3d(0.0, 0.0, -8.0);
    skimming.disturbances.fans.push_back(fan);
  }
  return skimming;
}

struct Flight {
  FlightMetrics metrics;
  double settled_min_clearance = 1e9;  ///< after the first second (the start is on the reference)
};

Flight fly(const scenario::Scenario& scenario, ControllerKind kind, bool tube) {
  FlightSettings settings = scenario::flightSettings(scenario, kind);
  settings.cmpcc.mpc.tube_constraints = tube;
  const FlightLog log = runFlight(scenario.reference, scenario.corridor, settings);
  Flight flight;
  flight.metrics = computeMetrics(log);
  for (const FlightTick& tick : log.ticks) {
    if (tick.time >= 1.0) {
      flight.settled_min_clearance = std::min(flight.settled_min_clearance, tick.clearance);
    }
  }
  std::printf("%s tube %d: exits %d, min clearance %.4f (after 1 s %.4f), max error %.4f\n",
              toString(kind), tube ? 1 : 0, flight.metrics.corridor_exits,
              flight.metrics.min_clearance_m, flight.settled_min_clearance,
              flight.metrics.max_tracking_error_m);
  return flight;
}

TEST(TubeBinding, TheRaisedCorridorCoversTheReferenceTwoCentimetresAboveTheFloor) {
  const scenario::Scenario skimming = skimmingScenario(false);
  const CorridorValidation validation = validateCorridor(skimming.corridor, skimming.reference);
  EXPECT_TRUE(validation.covered());
  // 0.35 m half-height less the 0.33 m raise, less the reference's small height change across a
  // box's chord (the lowest point of the lap is the box's lowest too).
  EXPECT_NEAR(validation.min_clearance, 0.02, 0.005);
}

TEST(TubeBinding, UndisturbedThePlanKeepsTheMarginWhereTheReferenceSkimsTheFloor) {
  const scenario::Scenario skimming = skimmingScenario(false);
  const double margin = MpcSettings().tube_margin;
  const Flight with = fly(skimming, ControllerKind::cmpcc, true);
  const Flight without = fly(skimming, ControllerKind::cmpcc, false);
  EXPECT_EQ(with.metrics.corridor_exits, 0);
  EXPECT_EQ(with.metrics.fallbacks, 0);
  // The plan leaves the reference to keep the margin: its clearance is the margin less the
  // vehicle's millimetre tracking error, against the reference's 2 cm without the tube.
  EXPECT_GT(with.settled_min_clearance, margin - 0.01);
  EXPECT_LT(without.settled_min_clearance, 0.025);
  EXPECT_GT(with.metrics.max_tracking_error_m, margin - 0.02 - 0.01);
}

TEST(TubeBinding, UnderADowndraftTheTubeKeepsCmpccInsideAndWithoutItItLeaves) {
  const scenario::Scenario skimming = skimmingScenario(true);
  const Flight with = fly(skimming, ControllerKind::cmpcc, true);
  const Flight without = fly(skimming, ControllerKind::cmpcc, false);
  const Flight baseline = fly(skimming, ControllerKind::tracking, true);
  EXPECT_EQ(with.metrics.corridor_exits, 0);
  EXPECT_TRUE(with.metrics.completed);
  EXPECT_GE(without.metrics.corridor_exits, 1);
  EXPECT_GE(baseline.metrics.corridor_exits, 1);
}

}  // namespace
}  // namespace cmpcc::sim
