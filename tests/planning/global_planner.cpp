// planTrack as one call: settings validation, determinism, degenerate and bad inputs, and the
// random world generator's determinism and kinds.

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>

#include "cmpcc/geometry/corridor_validation.hpp"
#include "cmpcc/planning/global_planner.hpp"
#include "cmpcc/planning/random_world.hpp"
#include "cmpcc/planning/reference_optimizer.hpp"

namespace cmpcc::planning {
namespace {

World smallRoom() {
  World world;
  world.bounds_min = {0.0, 0.0, 0.0};
  world.bounds_max = {12.0, 8.0, 3.0};
  world.boxes.push_back({Eigen::Vector3d(6.0, 3.0, 1.5), Eigen::Matrix3d::Identity(),
                         Eigen::Vector3d(1.0, 3.0, 1.5)});
  return world;
}

TaughtPath smallRoomPath() {
  TaughtPath path;
  path.waypoints = {{1.5, 1.5, 1.2}, {4.0, 6.8, 1.5}, {8.0, 6.8, 1.5}, {10.5, 1.5, 1.2}};
  return path;
}

std::string planError(const World& world, const TaughtPath& path,
                      const PlannerSettings& settings = {}) {
  try {
    planTrack(world, path, settings);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

bool sameBits(const Trajectory& a, const Trajectory& b) {
  if (a.segmentCount() != b.segmentCount()) return false;
  for (std::size_t k = 0; k < a.segmentCount(); ++k) {
    const PolynomialSegment& x = a.segment(k);
    const PolynomialSegment& y = b.segment(k);
    if (x.duration != y.duration || x.coefficients.cols() != y.coefficients.cols()) return false;
    if (std::memcmp(x.coefficients.data(), y.coefficients.data(),
                    sizeof(double) * x.coefficients.size()) != 0) {
      return false;
    }
  }
  return true;
}

bool sameBits(const Corridor& a, const Corridor& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Polyhedron& x = a.polyhedron(i);
    const Polyhedron& y = b.polyhedron(i);
    if (x.faceCount() != y.faceCount()) return false;
    if (std::memcmp(x.normals().data(), y.normals().data(), sizeof(double) * x.normals().size()) !=
        0)
      return false;
    if (std::memcmp(x.offsets().data(), y.offsets().data(), sizeof(double) * x.offsets().size()) !=
        0)
      return false;
  }
  return true;
}

TEST(PlanTrack, SmallRoomIsCoveredAndDeterministic) {
  const PlannedTrack first = planTrack(smallRoom(), smallRoomPath(), {});
  const PlannedTrack second = planTrack(smallRoom(), smallRoomPath(), {});
  EXPECT_TRUE(sameBits(first.reference, second.reference));
  EXPECT_TRUE(sameBits(first.corridor, second.corridor));
  CorridorValidationSettings settings;
  settings.sample_step = 0.001;
  EXPECT_TRUE(validateCorridor(first.corridor, first.reference, settings).covered());
}

TEST(PlanTrack, RepeatedWaypointIsDropped) {
  TaughtPath repeated = smallRoomPath();
  repeated.waypoints.insert(repeated.waypoints.begin() + 2, repeated.waypoints[2]);
  const PlannedTrack plain = planTrack(smallRoom(), smallRoomPath(), {});
  const PlannedTrack with_repeat = planTrack(smallRoom(), repeated, {});
  // A zero-length segment changes nothing: the same polyline, bit for bit the same plan.
  EXPECT_TRUE(sameBits(plain.reference, with_repeat.reference));
}

TEST(PlanTrack, BadInputsNameTheCulprit) {
  TaughtPath inside = smallRoomPath();
  inside.waypoints[2] = {6.0, 3.0, 1.0};
  const std::string in_obstacle = planError(smallRoom(), inside);
  EXPECT_NE(in_obstacle.find("path.waypoints[2]"), std::string::npos) << in_obstacle;
  EXPECT_NE(in_obstacle.find("world.boxes[0]"), std::string::npos) << in_obstacle;

  TaughtPath outside = smallRoomPath();
  outside.waypoints[1].z() = 3.5;
  const std::string out_of_bounds = planError(smallRoom(), outside);
  EXPECT_NE(out_of_bounds.find("path.waypoints[1]"), std::string::npos) << out_of_bounds;
  EXPECT_NE(out_of_bounds.find("outside the world bounds"), std::string::npos) << out_of_bounds;

  TaughtPath crossing;  // both waypoints free, the segment between them through the box
  crossing.waypoints = {{3.0, 3.0, 1.5}, {9.0, 3.0, 1.5}};
  const std::string through = planError(smallRoom(), crossing);
  EXPECT_NE(through.find("passes through world.boxes[0]"), std::string::npos) << through;

  TaughtPath single;
  single.waypoints = {{1.5, 1.5, 1.2}, {1.5, 1.5, 1.2}};
  const std::string degenerate = planError(smallRoom(), single);
  EXPECT_NE(degenerate.find("distinct waypoints"), std::string::npos) << degenerate;

  PlannerSettings settings;
  settings.max_speed = -1.0;
  EXPECT_NE(planError(smallRoom(), smallRoomPath(), settings)
                .find("PlannerSettings.max_speed: -1 is not in [0.5, 50]"),
            std::string::npos);
  settings = {};
  settings.dt = 0.5;
  EXPECT_NE(planError(smallRoom(), smallRoomPath(), settings)
                .find("PlannerSettings.dt: 0.5 is not in [0.005, 0.1]"),
            std::string::npos);
  settings = {};
  settings.min_overlap = 5.0;
  EXPECT_NE(planError(smallRoom(), smallRoomPath(), settings)
                .find("PlannerSettings.min_overlap: 5 is not < max_half_size (3)"),
            std::string::npos);
}

// The world's size is not bounded by the settings' ranges: a long path at the slow ends is
// refused by the optimiser's stage limit (kMaxReferenceStages) before any QP is built.
TEST(GlobalPlanner, APathTooLongForTheStageLimitIsRefusedNamingTheStages) {
  World hall;
  hall.bounds_min = {0.0, 0.0, 0.0};
  hall.bounds_max = {400.0, 6.0, 3.0};
  TaughtPath path;
  path.waypoints = {{1.0, 3.0, 1.5}, {399.0, 3.0, 1.5}};
  PlannerSettings settings;
  settings.max_speed = 0.5;
  settings.dt = 0.005;
  const auto started = std::chrono::steady_clock::now();
  const std::string error = planError(hall, path, settings);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), 5.0);
  EXPECT_NE(error.find("stages"), std::string::npos) << error;
  EXPECT_NE(error.find("more than " + std::to_string(kMaxReferenceStages)), std::string::npos)
      << error;
  EXPECT_NE(error.find("planner.dt"), std::string::npos) << error;
}

TEST(RandomWorld, SameSeedSameBits) {
  for (WorldKind kind : {WorldKind::forest, WorldKind::room, WorldKind::window, WorldKind::lap}) {
    const RandomWorld a = randomWorld(3, kind);
    const RandomWorld b = randomWorld(3, kind);
    ASSERT_EQ(a.path.waypoints.size(), b.path.waypoints.size());
    EXPECT_EQ(std::memcmp(a.path.waypoints.data(), b.path.waypoints.data(),
                          sizeof(Eigen::Vector3d) * a.path.waypoints.size()),
              0);
    ASSERT_EQ(a.world.boxes.size(), b.world.boxes.size());
    for (std::size_t i = 0; i < a.world.boxes.size(); ++i) {
      EXPECT_EQ(a.world.boxes[i].center, b.world.boxes[i].center);
      EXPECT_EQ(a.world.boxes[i].rotation, b.world.boxes[i].rotation);
    }
    ASSERT_EQ(a.world.cylinders.size(), b.world.cylinders.size());
    ASSERT_EQ(a.world.points.size(), b.world.points.size());
    EXPECT_EQ(a.path.closed, kind == WorldKind::lap);
    // Different seeds differ.
    const RandomWorld c = randomWorld(4, kind);
    EXPECT_NE(c.path.waypoints.front(), a.path.waypoints.front());
  }
}

TEST(RandomWorld, KindNames) {
  for (WorldKind kind : {WorldKind::forest, WorldKind::room, WorldKind::window, WorldKind::lap}) {
    EXPECT_EQ(parseWorldKind(toString(kind)), kind);
  }
  try {
    parseWorldKind("jungle");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("\"jungle\""), std::string::npos) << error.what();
  }
  EXPECT_THROW(randomWorld(1, WorldKind::room, 0.9), std::invalid_argument);
}

}  // namespace
}  // namespace cmpcc::planning
