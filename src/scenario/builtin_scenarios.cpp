#include "cmpcc/scenario/builtin_scenarios.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "cmpcc/geometry/corridor_builder.hpp"
#include "cmpcc/trajectory/interpolation.hpp"

namespace cmpcc::scenario {
namespace {

constexpr double kLap = 20.0;
// m/s^3: what the simulated vehicle can follow (see Scenario::jerk_limit).
constexpr double kBuiltinJerkLimit = 30.0;

double omega() { return 2.0 * M_PI / kLap; }

Eigen::Vector3d lapPosition(double t) {
  const double w = omega();
  return {4.0 * std::sin(w * t), 2.0 * std::sin(2.0 * w * t), 1.5 + 0.5 * std::cos(w * t)};
}

Eigen::Vector3d lapVelocity(double t) {
  const double w = omega();
  return {4.0 * w * std::cos(w * t), 4.0 * w * std::cos(2.0 * w * t), -0.5 * w * std::sin(w * t)};
}

Eigen::Vector3d lapAcceleration(double t) {
  const double w = omega();
  return {-4.0 * w * w * std::sin(w * t), -8.0 * w * w * std::sin(2.0 * w * t),
          -0.5 * w * w * std::cos(w * t)};
}

// The fan stands beside the straight leg through the crossing (t near 0 and 10 s) and blows
// across it: a box region around the first leg, wind along -y x.
sim::FanDisturbance crossingFan() {
  sim::FanDisturbance fan;
  fan.region.shape = sim::RegionShape::box;
  fan.region.box_min = Eigen::Vector3d(1.2, 0.6, 0.5);
  fan.region.box_max = Eigen::Vector3d(2.8, 2.4, 2.5);
  fan.wind = Eigen::Vector3d(16.0, -16.0, 0.0);
  return fan;
}

// A sideways hit on the leg after the crossing, at t = 11 s: `force` N for 0.1 s.
sim::ImpulseDisturbance sideHit(double force) {
  sim::ImpulseDisturbance hit;
  hit.start_time = 11.0;
  hit.duration = 0.1;
  const Eigen::Vector3d tangent = lapVelocity(11.0).normalized();
  const Eigen::Vector3d lateral = Eigen::Vector3d::UnitZ().cross(tangent).normalized();
  hit.force = force * lateral;
  return hit;
}

}  // namespace

Trajectory figureEightReference(int segments) {
  if (segments < 4) {
    throw std::invalid_argument("figureEightReference: segments = " + std::to_string(segments) +
                                ": must be >= 4");
  }
  std::vector<PolynomialSegment> pieces;
  pieces.reserve(static_cast<std::size_t>(segments));
  const double step = kLap / segments;
  for (int i = 0; i < segments; ++i) {
    const double t0 = i * step;
    const double t1 = (i + 1) * step;
    pieces.push_back(quinticHermiteSegment(step, lapPosition(t0), lapVelocity(t0),
                                           lapAcceleration(t0), lapPosition(t1), lapVelocity(t1),
                                           lapAcceleration(t1)));
  }
  return Trajectory(0.0, std::move(pieces), TrajectoryTopology::closed);
}

Corridor figureEightCorridor(double half_width) {
  if (!(half_width >= 0.2 && half_width <= 1.5)) {
    throw std::invalid_argument("figureEightCorridor: half_width = " + std::to_string(half_width) +
                                ": must be in [0.2, 1.5] m");
  }
  constexpr int kChords = 40;
  std::vector<Eigen::Vector3d> points;
  std::vector<ChordBoxShape> shapes;
  for (int i = 0; i < kChords; ++i) {
    points.push_back(lapPosition(i * kLap / kChords));
    ChordBoxShape shape;
    shape.half_width = half_width;
    if (i % 2 == 1) shape.edge_chamfer = 0.12;
    if (i % 4 == 1) shape.end_chamfer = 0.1;
    shapes.push_back(shape);
  }
  return corridorAroundPath(points, shapes, true);
}

std::vector<std::string> builtinScenarioNames() {
  return {"figure-eight", "figure-eight-calm", "figure-eight-fan", "figure-eight-hit"};
}

Scenario builtinScenario(const std::string& name) {
  Scenario scenario{name, "", figureEightReference(), figureEightCorridor(), {}, 1.0};
  scenario.jerk_limit = kBuiltinJerkLimit;
  if (name == "figure-eight") {
    scenario.description = "figure-eight lap, 40 polyhedra, fan across the track and a hit at 11 s";
    scenario.disturbances.fans.push_back(crossingFan());
    scenario.disturbances.impulses.push_back(sideHit(12.0));
  } else if (name == "figure-eight-calm") {
    scenario.description = "figure-eight lap, 40 polyhedra, no disturbance";
  } else if (name == "figure-eight-fan") {
    scenario.description = "figure-eight lap, 40 polyhedra, fan across the track";
    scenario.disturbances.fans.push_back(crossingFan());
  } else if (name == "figure-eight-hit") {
    scenario.description = "figure-eight lap in a corridor 2 m wide, a 3 N s hit at 11 s";
    scenario.corridor = figureEightCorridor(1.0);
    scenario.disturbances.impulses.push_back(sideHit(30.0));
  } else {
    std::string known;
    for (const std::string& candidate : builtinScenarioNames()) {
      known += (known.empty() ? "" : ", ") + candidate;
    }
    throw std::invalid_argument("unknown built-in scenario '" + name + "' (known: " + known + ")");
  }
  return scenario;
}

}  // namespace cmpcc::scenario
