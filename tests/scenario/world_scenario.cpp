// World + path scenario files: parsing, planning on load, errors naming file, field and value,
// the scenario writer's round trip, `randomScenarioYaml`'s determinism, and the planner-made
// built-in scenarios.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "cmpcc/geometry/corridor_validation.hpp"
#include "cmpcc/io/load_error.hpp"
#include "cmpcc/planning/random_world.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/scenario/scenario_file.hpp"
#include "cmpcc/scenario/scenario_flight.hpp"
#include "cmpcc/sim/flight_metrics.hpp"
#include "cmpcc/sim/flight_run.hpp"
#include "support/measured.hpp"

namespace cmpcc::scenario {
namespace {

const std::string kExamples = std::string(CMPCC_SOURCE_DIR) + "/examples/";

std::filesystem::path testDirectory() {
  const auto dir = std::filesystem::path(CMPCC_BINARY_DIR) / "test-scratch" / "world_scenario" /
                   ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(dir);
  return dir;
}

std::string writeFile(const std::string& name, const std::string& text) {
  const auto path = testDirectory() / name;
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

// A 10 m x 6 m room with a box and a pillar between the ends of a three-waypoint path.
const std::string kHeader = "format: cmpcc-scenario\nversion: 1\n";
const std::string kWorld =
    "world:\n"
    "  bounds: {min: [0, 0, 0], max: [10, 6, 3]}\n"
    "  boxes:\n"
    "    - {center: [4, 1.5, 1.5], size: [1, 3, 3]}\n"
    "  cylinders:\n"
    "    - {center: [7, 4.5], radius: 0.3}\n"
    "  points:\n"
    "    - [2, 5, 1]\n";
const std::string kPath =
    "path:\n"
    "  waypoints:\n"
    "    - [1, 1, 1.2]\n"
    "    - [4, 4.5, 1.5]\n"
    "    - [9, 2, 1.2]\n";

void expectError(const std::string& body, const std::string& field, const std::string& value) {
  const std::string path = writeFile("bad.yaml", kHeader + body);
  try {
    loadScenario(path);
    FAIL() << "accepted:\n" << body;
  } catch (const io::LoadError& error) {
    const std::string what = error.what();
    EXPECT_EQ(what.rfind(path, 0), 0u) << what;  // starts with the file
    EXPECT_NE(what.find(field), std::string::npos) << what;
    EXPECT_NE(what.find(value), std::string::npos) << what;
  }
}

TEST(WorldScenario, AnInlineWorldIsPlannedOnLoad) {
  const Scenario scenario = loadScenario(
      writeFile("room.yaml", kHeader + "name: room\n" + kWorld + kPath +
                                 "planner: {vehicle_radius: 0.25, corridor: box, max_speed: 3}\n"));
  ASSERT_TRUE(scenario.world && scenario.path && scenario.planner);
  EXPECT_EQ(scenario.world->boxes.size(), 1u);
  EXPECT_EQ(scenario.world->cylinders.size(), 1u);
  EXPECT_EQ(scenario.world->points.size(), 1u);
  EXPECT_DOUBLE_EQ(scenario.world->cylinders[0].z_max, 3.0);  // default: the ceiling
  EXPECT_EQ(scenario.path->waypoints.size(), 3u);
  EXPECT_FALSE(scenario.path->closed);
  EXPECT_DOUBLE_EQ(scenario.planner->vehicle_radius, 0.25);
  EXPECT_DOUBLE_EQ(scenario.planner->max_speed, 3.0);
  EXPECT_DOUBLE_EQ(scenario.planner->max_acceleration,
                   planning::PlannerSettings{}.max_acceleration);
  EXPECT_FALSE(scenario.reference.isClosed());
  EXPECT_GT(scenario.corridor.size(), 1u);
  // The planned reference lies in the planned corridor (the planner's own guarantee, seen here
  // through the scenario).
  const CorridorValidation validation = validateCorridor(scenario.corridor, scenario.reference);
  EXPECT_TRUE(validation.covered());
  // Rest to rest, from the first waypoint to the last (the planner's ends; 1 mm covers its
  // discretisation, the ends are pinned).
  EXPECT_LT(
      (scenario.reference.position(scenario.reference.startTime()) - Eigen::Vector3d(1, 1, 1.2))
          .norm(),
      1e-3);
  EXPECT_LT((scenario.reference.position(scenario.reference.endTime()) - Eigen::Vector3d(9, 2, 1.2))
                .norm(),
            1e-3);
  EXPECT_LT(scenario.reference.velocity(scenario.reference.endTime()).norm(), 1e-3);
}

TEST(WorldScenario, AWorldFileIsRelativeToTheScenario) {
  const Scenario scenario = loadScenario(kExamples + "hall_scenario.yaml");
  EXPECT_EQ(scenario.name, "hall");
  ASSERT_TRUE(scenario.world);
  EXPECT_EQ(scenario.world->boxes.size(), 3u);
  EXPECT_EQ(scenario.world->points.size(), 81u);  // the scan beside world_hall.yaml
  EXPECT_TRUE(validateCorridor(scenario.corridor, scenario.reference).covered());
}

TEST(WorldScenario, BadFieldsNameFileFieldAndValue) {
  expectError(kWorld + kPath + "planner: {corridor: sphere}\n", "planner.corridor", "sphere");
  expectError(kWorld + kPath + "planner: {max_speed: 0}\n", "planner.max_speed", "'0'");
  expectError(kWorld + kPath + "planner: {vehicle_radius: -1}\n", "planner.vehicle_radius", "-1");
  expectError(kWorld + kPath + "planner: {dt: 0.5}\n", "planner.dt", "0.5 is not in [0.005, 0.1]");
  // Below the ranges the planner used to exhaust memory (dt 1e-7: past 8 GB in 20 s).
  expectError(kWorld + kPath + "planner: {dt: 1e-7}\n", "planner.dt",
              "1e-07 is not in [0.005, 0.1]");
  expectError(kWorld + kPath + "planner: {max_acceleration: 1e-9}\n", "planner.max_acceleration",
              "1e-09 is not in [0.1, 100]");
  // A rule between two fields, after the ranges: named by the planner's settings.
  expectError(kWorld + kPath + "planner: {min_overlap: 4}\n", "planner",
              "PlannerSettings.min_overlap: 4 is not < max_half_size (3)");
  expectError(kWorld + kPath + "planner: {speed: 3}\n", "planner.speed", "unknown field");
  expectError(kWorld + kPath + "planner: {time_profile: maybe}\n", "planner.time_profile", "maybe");
  expectError(kWorld + "path: {waypoints: [[1, 1, 1]]}\n", "path.waypoints",
              "at least 2 waypoints");
  expectError(kWorld + "path: {waypoints: [[1, 1, 1], [1, 2]]}\n", "path.waypoints[1]", "[1, 2]");
  expectError(kWorld + "path: {waypoints: [[1, 1, 1], [2, 2, 2]], closed: maybe}\n", "path.closed",
              "maybe");
  expectError(kWorld + "path: {points: []}\n", "path.points", "unknown field");
  expectError(kWorld, "path", "missing");
  expectError(kPath, "world", "missing");
  expectError(
      "world:\n  bounds: {min: [0, 0, 0], max: [10, 6, 3]}\n  boxes:\n"
      "    - {center: [4, 1.5, 1.5], size: [1, 3, 0]}\n" +
          kPath,
      "world.boxes[0].size[2]", "must be positive");
  expectError("world:\n  bounds: {min: [0, 0, 0], max: [10, 6, 3]}\n  boxs: []\n" + kPath,
              "world.boxs", "unknown field");
  expectError("world: no-such-world.yaml\n" + kPath, "line 3, world: cannot open the world file",
              "(value: 'no-such-world.yaml')");
  expectError("reference: r.yaml\n" + kWorld + kPath, "world", "not both");
  expectError("reference: " + kExamples + "lap_reference.yaml\ncorridor: " + kExamples +
                  "lap_corridor.yaml\nplanner: {max_speed: 3}\n",
              "planner", "need a world");
  expectError("wrld: {}\n", "wrld", "unknown field");
}

TEST(WorldScenario, PlanningFailuresNameTheScenarioFile) {
  // The first waypoint inside the box.
  expectError(kWorld + "path: {waypoints: [[4, 1, 1], [9, 2, 1.2]]}\n",
              "world + path: planning failed", "path.waypoints[0]");
  // A taught segment straight through the box.
  expectError(kWorld + "path: {waypoints: [[3, 1.5, 1.5], [5, 1.5, 1.5]]}\n",
              "world + path: planning failed", "passes through world.boxes[0]");
}

TEST(WorldScenario, PolyhedronCorridorsAndTheTimeProfilePlan) {
  const Scenario scenario = loadScenario(writeFile(
      "poly.yaml",
      kHeader + kWorld + kPath + "planner: {corridor: polyhedron, time_profile: true}\n"));
  EXPECT_EQ(scenario.planner->corridor_kind, planning::CorridorKind::polyhedron);
  EXPECT_TRUE(scenario.planner->separate_time_profile);
  EXPECT_TRUE(validateCorridor(scenario.corridor, scenario.reference).covered());
  // The scenario flies the path re-timed by the profile (planning::retimedReference), rest to
  // rest on the same path, and keeps both parts.
  ASSERT_TRUE(scenario.time_profile && scenario.path_reference);
  EXPECT_NEAR(scenario.reference.duration(), scenario.time_profile->duration(), 1e-9);
  EXPECT_NE(scenario.reference.duration(), scenario.path_reference->duration());
  EXPECT_LT((scenario.reference.position(scenario.reference.endTime()) -
             scenario.path_reference->position(scenario.path_reference->endTime()))
                .norm(),
            1e-12);
  EXPECT_LT(scenario.reference.velocity(scenario.reference.endTime()).norm(), 1e-9);
  const Scenario plain = loadScenario(writeFile("plain.yaml", kHeader + kWorld + kPath));
  EXPECT_FALSE(plain.time_profile || plain.path_reference);
}

TEST(WorldScenario, TheWriterRoundTripsARandomWorld) {
  const planning::RandomWorld random = planning::randomWorld(
      4, planning::WorldKind::room, planning::PlannerSettings{}.vehicle_radius);
  const std::string text =
      worldScenarioYaml("r", "d", random.world, random.path, planning::PlannerSettings{});
  const Scenario scenario = loadScenario(writeFile("random.yaml", text));
  ASSERT_TRUE(scenario.world);
  const planning::World& world = *scenario.world;
  EXPECT_EQ(world.bounds_min, random.world.bounds_min);
  EXPECT_EQ(world.bounds_max, random.world.bounds_max);
  ASSERT_EQ(world.boxes.size(), random.world.boxes.size());
  for (std::size_t i = 0; i < world.boxes.size(); ++i) {
    EXPECT_EQ(world.boxes[i].center, random.world.boxes[i].center) << i;
    EXPECT_EQ(world.boxes[i].half_extent, random.world.boxes[i].half_extent) << i;
    // A yaw read back: atan2 of the matrix entries and back, a few ulps.
    EXPECT_LT((world.boxes[i].rotation - random.world.boxes[i].rotation).cwiseAbs().maxCoeff(),
              1e-15)
        << i;
  }
  ASSERT_EQ(world.cylinders.size(), random.world.cylinders.size());
  for (std::size_t i = 0; i < world.cylinders.size(); ++i) {
    EXPECT_EQ(world.cylinders[i].center, random.world.cylinders[i].center);
    EXPECT_EQ(world.cylinders[i].radius, random.world.cylinders[i].radius);
    EXPECT_EQ(world.cylinders[i].z_min, random.world.cylinders[i].z_min);
    EXPECT_EQ(world.cylinders[i].z_max, random.world.cylinders[i].z_max);
  }
  EXPECT_EQ(world.points, random.world.points);
  EXPECT_EQ(scenario.path->waypoints, random.path.waypoints);
  EXPECT_EQ(scenario.path->closed, random.path.closed);
}

TEST(WorldScenario, RandomScenarioTextIsDeterministicPerSeedAndKind) {
  const std::string first = randomScenarioYaml(7, planning::WorldKind::forest);
  EXPECT_EQ(first, randomScenarioYaml(7, planning::WorldKind::forest));
  EXPECT_NE(first, randomScenarioYaml(8, planning::WorldKind::forest));
  EXPECT_NE(first, randomScenarioYaml(7, planning::WorldKind::window));
  EXPECT_NE(first.find("name: \"random-forest-7\""), std::string::npos);
  const Scenario lap =
      loadScenario(writeFile("lap.yaml", randomScenarioYaml(2, planning::WorldKind::lap)));
  EXPECT_TRUE(lap.path->closed);
  EXPECT_TRUE(lap.reference.isClosed());
}

TEST(BuiltinScenarios, PlannerMadeScenariosKeepTheirWorldAndAreCovered) {
  for (const std::string name : {"room", "room-calm", "forest", "window", "figure-eight-open"}) {
    const Scenario scenario = builtinScenario(name);
    EXPECT_EQ(scenario.name, name);
    ASSERT_TRUE(scenario.world && scenario.path && scenario.planner) << name;
    EXPECT_DOUBLE_EQ(scenario.jerk_limit, 30.0);
    EXPECT_FALSE(scenario.reference.isClosed()) << name;
    EXPECT_TRUE(validateCorridor(scenario.corridor, scenario.reference).covered()) << name;
  }
  const Scenario room = builtinScenario("room");
  EXPECT_EQ(room.disturbances.fans.size(), 1u);
  EXPECT_EQ(room.disturbances.impulses.size(), 1u);
  EXPECT_TRUE(builtinScenario("room-calm").disturbances.fans.empty());
  // The same name, the same track.
  EXPECT_EQ(builtinScenario("forest").reference.duration(),
            builtinScenario("forest").reference.duration());
}

TEST(BuiltinScenarios, TheDefaultRoomPushesTheBaselineOutAndTheTubeKeepsCmpccIn) {
  const Scenario room = builtinScenario("room");
  ASSERT_EQ(builtinScenarioNames().front(), "room");
  const auto fly = [&](sim::ControllerKind kind,
                       const std::function<void(sim::FlightSettings&)>& change = {}) {
    sim::FlightSettings settings = flightSettings(room, kind);
    if (change) change(settings);
    return sim::computeMetrics(sim::runFlight(room.reference, room.corridor, settings));
  };
  const sim::FlightMetrics cmpcc = fly(sim::ControllerKind::cmpcc);
  const sim::FlightMetrics baseline = fly(sim::ControllerKind::tracking);
  CMPCC_EXPECT_MEASURED_GT("room peak speed (m/s)", cmpcc.max_speed_mps, 3.5);
  // The fan at the tightest corner and the hit at the next one push the baseline out (measured:
  // 2 exits, -0.053 m); CMPCC keeps its undisturbed clearance (measured 0.035 m: the 0.05 m tube
  // margin less 9 mm of tube slack). Bounds: half the measured margins.
  EXPECT_GE(baseline.corridor_exits, 1);
  CMPCC_EXPECT_MEASURED_LT("room baseline min clearance (m)", baseline.min_clearance_m, -0.026);
  EXPECT_TRUE(cmpcc.completed);
  EXPECT_EQ(cmpcc.corridor_exits, 0);
  CMPCC_EXPECT_MEASURED_GT("room cmpcc min clearance (m)", cmpcc.min_clearance_m, 0.017);
  // The tube decides: without it CMPCC leaves too (measured: 3 exits, -0.039 m).
  const sim::FlightMetrics no_tube = fly(sim::ControllerKind::cmpcc, [](sim::FlightSettings& s) {
    s.cmpcc.mpc.tube_constraints = false;
  });
  EXPECT_GE(no_tube.corridor_exits, 1);
  // Not balanced on an edge of the tuning: CMPCC stays inside with the clock term weak or four
  // times stronger, a smaller tube margin and light gusts (measured minima 0.036, 0.030, 0.020,
  // 0.023 m). With the clock term off it leaves by 8 mm at the fan's corner when its QPs are
  // solved to 1e-9 (docs/decisions.md, "The default scenario"), so that variant is not asserted.
  const std::vector<std::pair<std::string, std::function<void(sim::FlightSettings&)>>> variants{
      {"clock weight 0.1", [](sim::FlightSettings& s) { s.cmpcc.mpc.clock_weight = 0.1; }},
      {"clock weight 2", [](sim::FlightSettings& s) { s.cmpcc.mpc.clock_weight = 2.0; }},
      {"tube margin 0.03", [](sim::FlightSettings& s) { s.cmpcc.mpc.tube_margin = 0.03; }},
      {"gusts 0.5 m/s",
       [](sim::FlightSettings& s) {
         s.simulator.disturbances.gusts.push_back({0.5, 0.5});
         s.simulator.disturbances.seed = 3;
       }},
  };
  for (const auto& [label, change] : variants) {
    const sim::FlightMetrics variant = fly(sim::ControllerKind::cmpcc, change);
    EXPECT_EQ(variant.corridor_exits, 0) << label;
    EXPECT_TRUE(variant.completed) << label;
  }
}

}  // namespace
}  // namespace cmpcc::scenario
