#include "cmpcc/scenario/builtin_scenarios.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>

#include "cmpcc/geometry/corridor_builder.hpp"
#include "cmpcc/geometry/corridor_validation.hpp"
#include "cmpcc/planning/random_world.hpp"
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

// ---- planner-made scenarios ------------------------------------------------------------------

// Seeds of the random worlds behind the planner-made built-in scenarios (planning::randomWorld):
// fixed, so a name always means the same world and track.
constexpr std::uint64_t kRoomSeed = 6;
constexpr std::uint64_t kForestSeed = 1;
constexpr std::uint64_t kWindowSeed = 1;

// The default scenario's disturbances (docs/decisions.md, "The default scenario"): strong enough
// that the tracking baseline leaves the corridor at both places, and with room to spare for
// CMPCC, whose clearance stays at its undisturbed value up to a 12 m/s fan and a 1 N s hit.
constexpr double kRoomFanWind = 9.0;   // m/s
constexpr double kRoomHitForce = 9.0;  // N, for 0.1 s

Scenario plannedScenario(const std::string& name, const std::string& description,
                         const planning::World& world, const planning::TaughtPath& path,
                         const planning::PlannerSettings& settings,
                         std::optional<planning::PlannedTrack> track = std::nullopt) {
  if (!track) track = planning::planTrack(world, path, settings);
  Scenario scenario = plannedTrackScenario(name, description, std::move(*track));
  scenario.jerk_limit = kBuiltinJerkLimit;
  scenario.world = world;
  scenario.path = path;
  scenario.planner = settings;
  return scenario;
}

Scenario randomWorldScenario(const std::string& name, const std::string& description,
                             std::uint64_t seed, planning::WorldKind kind) {
  const planning::PlannerSettings settings;
  std::optional<planning::PlannedTrack> track;
  const planning::RandomWorld random =
      planning::randomWorld(seed, kind, settings.vehicle_radius, &track);
  return plannedScenario(name, description, random.world, random.path, settings, std::move(track));
}

// The figure-eight taught as an open path, rest to rest: 16 waypoints of the lap curve 1.25 s
// of lap time apart (the last 1.5 m short of the start), in a room with a pillar in each loop.
Scenario openFigureEight() {
  planning::World world;
  world.bounds_min = Eigen::Vector3d(-6.0, -4.0, 0.0);
  world.bounds_max = Eigen::Vector3d(6.0, 4.0, 3.0);
  for (const double x : {-2.4, 2.4}) {
    planning::Cylinder pillar;
    pillar.center = Eigen::Vector2d(x, 0.0);
    pillar.radius = 0.3;
    pillar.z_min = world.bounds_min.z();
    pillar.z_max = world.bounds_max.z();
    world.cylinders.push_back(pillar);
  }
  planning::TaughtPath path;
  for (int i = 0; i < 16; ++i) path.waypoints.push_back(lapPosition(1.25 * i));
  return plannedScenario("figure-eight-open",
                         "the figure-eight taught as an open path, planned rest to rest around "
                         "two pillars",
                         world, path, planning::PlannerSettings{});
}

// A fan and a hit where a planned track is tightest: the fan's box (1.6 m x 1.6 m x 2 m) around
// the reference where its clearance to the corridor boundary is smallest (a corner the
// reference cuts to the wall), blowing `wind` m/s horizontally towards that nearest wall; a
// `force` N hit for 0.1 s towards the nearest wall at the next smallest local minimum of the
// clearance at least 2 s away (and 1 s after the start). The hit's time is flight time, which
// the tracks keep within about 1 % of the reference's clock.
void addFanAndHit(Scenario& scenario, double wind, double force) {
  const Trajectory& reference = scenario.reference;
  const CorridorValidation validation = validateCorridor(scenario.corridor, reference);
  const auto wallward = [&](const ClearancePoint& point) {
    const Eigen::Vector3d normal =
        scenario.corridor.polyhedron(point.polyhedron).normals().row(point.face).transpose();
    const Eigen::Vector3d horizontal(normal.x(), normal.y(), 0.0);
    return horizontal.norm() > 1e-9 ? Eigen::Vector3d(horizontal.normalized())
                                    : Eigen::Vector3d::UnitX();
  };
  // The minima come sorted by clearance, smallest first.
  const std::vector<ClearancePoint>& minima = validation.clearance_minima;
  const ClearancePoint* tightest = nullptr;
  const ClearancePoint* next = nullptr;
  for (const ClearancePoint& point : minima) {
    if (point.face < 0) continue;
    if (!tightest) {
      tightest = &point;
    } else if (std::abs(point.time - tightest->time) > 2.0 &&
               point.time > reference.startTime() + 1.0) {
      next = &point;
      break;
    }
  }
  if (!tightest || !next) {
    throw std::logic_error("builtin scenario " + scenario.name +
                           ": no two clearance minima to place the fan and the hit");
  }
  sim::FanDisturbance fan;
  fan.region.shape = sim::RegionShape::box;
  const Eigen::Vector3d centre = reference.position(tightest->time);
  fan.region.box_min = centre - Eigen::Vector3d(0.8, 0.8, 1.0);
  fan.region.box_max = centre + Eigen::Vector3d(0.8, 0.8, 1.0);
  fan.wind = wind * wallward(*tightest);
  scenario.disturbances.fans.push_back(fan);
  sim::ImpulseDisturbance hit;
  hit.start_time = next->time - reference.startTime();
  hit.duration = 0.1;
  hit.force = force * wallward(*next);
  scenario.disturbances.impulses.push_back(hit);
}

}  // namespace

namespace {

// Where the reference is at `fraction` of its duration, and the horizontal direction at right
// angles to it there (x when it moves vertically).
void referenceAt(const Trajectory& reference, double fraction, Eigen::Vector3d& position,
                 Eigen::Vector3d& across) {
  const TrajectorySample sample =
      reference.evaluate(reference.startTime() + fraction * reference.duration());
  position = sample.position;
  const Eigen::Vector3d horizontal(sample.velocity.x(), sample.velocity.y(), 0.0);
  const Eigen::Vector3d along = horizontal.norm() > 1e-9 ? Eigen::Vector3d(horizontal.normalized())
                                                         : Eigen::Vector3d::UnitX();
  across = Eigen::Vector3d(-along.y(), along.x(), 0.0);
}

}  // namespace

planning::UnmappedObstacle crossingBall(const Trajectory& reference, double fraction, double speed,
                                        double radius) {
  Eigen::Vector3d position;
  Eigen::Vector3d across;
  referenceAt(reference, fraction, position, across);
  planning::UnmappedObstacle ball;
  ball.shape = planning::UnmappedObstacle::Shape::sphere;
  ball.sphere.radius = radius;
  ball.motion.kind = planning::ObstacleMotion::Kind::constant_velocity;
  ball.motion.velocity = speed * across;
  // On the reference when a vehicle on time is there: flight time = reference time - start.
  ball.sphere.center = position - ball.motion.velocity * (fraction * reference.duration());
  return ball;
}

void addUnmappedObstacles(Scenario& scenario, double standing_fraction, double crossing_fraction) {
  if (!scenario.world) {
    throw std::invalid_argument("addUnmappedObstacles: scenario " + scenario.name +
                                " has no world");
  }
  planning::World& world = *scenario.world;
  Eigen::Vector3d position;
  Eigen::Vector3d across;
  referenceAt(scenario.reference, standing_fraction, position, across);
  planning::UnmappedObstacle pillar;
  pillar.shape = planning::UnmappedObstacle::Shape::cylinder;
  pillar.cylinder.center = position.head<2>();
  pillar.cylinder.radius = kUnmappedPillarRadius;
  pillar.cylinder.z_min = world.bounds_min.z();
  pillar.cylinder.z_max = world.bounds_max.z();
  world.unmapped.push_back(pillar);
  world.unmapped.push_back(
      crossingBall(scenario.reference, crossing_fraction, kUnmappedBallSpeed, kUnmappedBallRadius));
}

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
  return {"room",
          "room-calm",
          "figure-eight",
          "figure-eight-calm",
          "figure-eight-fan",
          "figure-eight-hit",
          "forest",
          "window",
          "figure-eight-open",
          "forest-unmapped",
          "forest-crossing"};
}

Scenario builtinScenario(const std::string& name) {
  if (name == "room" || name == "room-calm") {
    Scenario room = randomWorldScenario(
        name, "a planner-made track through a cluttered room (random room, seed 6)", kRoomSeed,
        planning::WorldKind::room);
    if (name == "room") {
      room.description +=
          ", a 9 m/s fan and a 0.9 N s hit towards the walls where the track is tightest";
      addFanAndHit(room, kRoomFanWind, kRoomHitForce);
    }
    return room;
  }
  if (name == "forest") {
    return randomWorldScenario(name, "a planner-made track through a forest of pillars",
                               kForestSeed, planning::WorldKind::forest);
  }
  if (name == "window") {
    return randomWorldScenario(name, "a planner-made track through a narrow window in a wall",
                               kWindowSeed, planning::WorldKind::window);
  }
  if (name == "figure-eight-open") return openFigureEight();
  if (name == "forest-unmapped") {
    Scenario forest = randomWorldScenario(
        name,
        "the forest track with two obstacles not in the global map: a pillar standing on the "
        "reference and a ball crossing it at 1 m/s",
        kForestSeed, planning::WorldKind::forest);
    addUnmappedObstacles(forest);
    return forest;
  }
  if (name == "forest-crossing") {
    Scenario forest = randomWorldScenario(
        name,
        "the forest track for obstacle studies: undisturbed, and each Monte Carlo run draws a "
        "ball not in the map crossing it (0-2 m/s, radius 0.2-0.5 m) instead of hits, wind and "
        "gusts",
        kForestSeed, planning::WorldKind::forest);
    forest.montecarlo.obstacle_speed = {true, 0.0, 2.0};
    forest.montecarlo.hit_impulse.enabled = false;
    forest.montecarlo.wind_speed.enabled = false;
    forest.montecarlo.gust_intensity.enabled = false;
    return forest;
  }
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
