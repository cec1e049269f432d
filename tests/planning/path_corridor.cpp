// Corridor generation along a taught path: box growth, obstacle-free polyhedra (checked exactly
// and independently of the planner's GJK and point grid), overlap of consecutive polyhedra,
// coverage of the path, a 100k-point cloud, and the errors for paths that cannot be covered.

#include <gtest/gtest.h>

#include <chrono>
#include <random>

#include "cmpcc/geometry/chebyshev_center.hpp"
#include "cmpcc/planning/box_corridor.hpp"
#include "cmpcc/planning/path_corridor.hpp"
#include "cmpcc/planning/random_world.hpp"
#include "planning/planning_test_support.hpp"
#include "support/build_kind.hpp"

namespace cmpcc::planning {
namespace {

/// Every check the issue asks of a corridor, with the world's own obstacles: each box inside the
/// free bounds and at least `radius` from every obstacle (exact, brute force over all points),
/// a positive Chebyshev radius, consecutive overlap >= min_overlap, and every path sample
/// inside some polyhedron.
void expectValidCorridor(const World& world, const TaughtPath& path, const PathCorridor& result,
                         double radius, double min_overlap, const std::string& name) {
  const Corridor& corridor = result.corridor;
  ASSERT_FALSE(corridor.empty()) << name;
  const AxisBox bounds{world.bounds_min + Eigen::Vector3d::Constant(radius),
                       world.bounds_max - Eigen::Vector3d::Constant(radius)};
  for (std::size_t i = 0; i < corridor.size(); ++i) {
    const AxisBox box = test::asAxisBox(corridor.polyhedron(i));
    EXPECT_TRUE((box.lower.array() >= bounds.lower.array()).all() &&
                (box.upper.array() <= bounds.upper.array()).all())
        << name << " polyhedron " << i;
    // Exact distances; 1e-12 m is rounding in the closed forms.
    for (std::size_t b = 0; b < world.boxes.size(); ++b) {
      EXPECT_GE(test::axisBoxOrientedBoxDistance(box, world.boxes[b]), radius - 1e-12)
          << name << " polyhedron " << i << " box " << b;
    }
    for (std::size_t c = 0; c < world.cylinders.size(); ++c) {
      EXPECT_GE(test::axisBoxCylinderDistance(box, world.cylinders[c]), radius - 1e-12)
          << name << " polyhedron " << i << " cylinder " << c;
    }
    double nearest_point = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& point : world.points) {
      nearest_point = std::min(nearest_point, test::pointAxisBoxDistance(point, box));
    }
    EXPECT_GE(nearest_point, radius - 1e-12) << name << " polyhedron " << i;
    EXPECT_GT(chebyshevCenter(corridor.polyhedron(i)).radius, min_overlap - 1e-12)
        << name << " polyhedron " << i;
  }
  const std::size_t pairs = path.closed ? corridor.size() : corridor.size() - 1;
  for (std::size_t i = 0; i < pairs; ++i) {
    const double overlap =
        chebyshevCenterOfIntersection(corridor.polyhedron(i),
                                      corridor.polyhedron((i + 1) % corridor.size()))
            .radius;
    // The shared ball is built in exactly (a seed ball inside both), up to LP rounding.
    EXPECT_GE(overlap, min_overlap - 1e-9) << name << " pair " << i;
  }
  const TaughtPolyline polyline(path);
  for (double arc : polyline.sampleArcs(0.01)) {
    const Eigen::Vector3d p = polyline.point(arc);
    bool inside = false;
    for (const Polyhedron& polyhedron : corridor.polyhedra())
      inside = inside || polyhedron.contains(p, 1e-9);
    EXPECT_TRUE(inside) << name << " arc " << arc;
  }
  ASSERT_EQ(result.handover_arc.size(), pairs) << name;
  for (std::size_t i = 1; i < pairs; ++i)
    EXPECT_GT(result.handover_arc[i], result.handover_arc[i - 1]) << name;
}

TEST(BoxGrowth, StopsWithinResolutionOfTheObstacle) {
  World world;
  world.bounds_min = {-10.0, -10.0, 0.0};
  world.bounds_max = {10.0, 10.0, 3.0};
  world.boxes.push_back({Eigen::Vector3d(2.0, 0.0, 1.5), Eigen::Matrix3d::Identity(),
                         Eigen::Vector3d(0.5, 5.0, 5.0)});
  const double radius = 0.2;
  const InflatedObstacles obstacles(world, radius);
  BoxGrowthSettings settings;
  settings.max_half_size = 3.0;
  const AxisBox seed{Eigen::Vector3d(-0.1, -0.1, 1.4), Eigen::Vector3d(0.1, 0.1, 1.6)};
  const AxisBox grown = growBox(obstacles, seed, settings);
  // +x stops short of the inflated wall (x = 1.5 - 0.2) by at most the resolution; the other
  // faces reach the size limit (3 m from the seed centre) or the bounds shrunk by the radius.
  EXPECT_LE(grown.upper.x(), 1.3);
  EXPECT_GE(grown.upper.x(), 1.3 - settings.resolution);
  EXPECT_DOUBLE_EQ(grown.lower.x(), -3.0);
  EXPECT_DOUBLE_EQ(grown.upper.y(), 3.0);
  EXPECT_DOUBLE_EQ(grown.lower.y(), -3.0);
  EXPECT_DOUBLE_EQ(grown.lower.z(), 0.2);
  EXPECT_DOUBLE_EQ(grown.upper.z(), 2.8);
  EXPECT_THROW(
      growBox(obstacles, AxisBox{Eigen::Vector3d(1.2, 0.0, 1.0), Eigen::Vector3d(1.4, 0.1, 1.1)},
              settings),
      std::invalid_argument);
}

TEST(PathCorridor, RandomWorldsAreFreeOverlappingAndCovering) {
  const PathCorridorSettings settings;
  for (WorldKind kind : {WorldKind::forest, WorldKind::room, WorldKind::window, WorldKind::lap}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const RandomWorld random = randomWorld(seed, kind);
      const InflatedObstacles obstacles(random.world, 0.2);
      const PathCorridor corridor =
          buildPathCorridor(obstacles, TaughtPolyline(random.path), settings);
      expectValidCorridor(random.world, random.path, corridor, 0.2, settings.min_overlap,
                          std::string(toString(kind)) + " seed " + std::to_string(seed));
    }
  }
}

/// A 30 m x 12 m x 3 m hall scanned into 100k points: walls of points around pillars and
/// shelves, and a zig-zag path through the gaps.
World pointCloudHall(std::size_t count) {
  World world;
  world.bounds_min = {0.0, 0.0, 0.0};
  world.bounds_max = {30.0, 12.0, 3.0};
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Point-sampled pillars (cylinder surfaces) on a grid, away from the corridor lanes y = 3 and
  // y = 9 and the crossings at x = 5, 15, 25.
  std::vector<Eigen::Vector3d> centers;
  for (double x = 2.0; x < 29.0; x += 3.0) {
    for (double y : {1.0, 6.0, 11.0}) {
      if (std::abs(x - 5.0) < 1.5 || std::abs(x - 15.0) < 1.5 || std::abs(x - 25.0) < 1.5) continue;
      centers.emplace_back(x, y, 0.0);
    }
  }
  while (world.points.size() < count) {
    const Eigen::Vector3d& c = centers[world.points.size() % centers.size()];
    const double angle = 2.0 * 3.14159265358979 * unit(rng);
    world.points.emplace_back(c.x() + 0.5 * std::cos(angle), c.y() + 0.5 * std::sin(angle),
                              3.0 * unit(rng));
  }
  return world;
}

TEST(PathCorridor, HundredThousandPointCloudEveryPointChecked) {
  const World world = pointCloudHall(100000);
  TaughtPath path;
  path.waypoints = {{1.0, 3.0, 1.5},  {5.0, 3.0, 1.5},  {5.0, 9.0, 1.5},  {15.0, 9.0, 1.0},
                    {15.0, 3.0, 2.0}, {25.0, 3.0, 1.5}, {25.0, 9.0, 1.5}, {29.0, 9.0, 1.5}};
  const InflatedObstacles obstacles(world, 0.2);
  const PathCorridorSettings settings;
  const auto start = std::chrono::steady_clock::now();
  const PathCorridor corridor = buildPathCorridor(obstacles, TaughtPolyline(path), settings);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  expectValidCorridor(world, path, corridor, 0.2, settings.min_overlap, "point hall");
  EXPECT_GE(corridor.corridor.size(), 6u);
  // Loose sanity bound (the benchmark measures it): about 5 ms here; 50x for a loaded machine,
  // times the sanitizers' slowdown in a sanitizer build (support/build_kind.hpp).
  EXPECT_LT(seconds, 0.25 * ::cmpcc::test::kTimeScale);
}

TEST(PathCorridor, ClosedLapOverlapsAcrossTheSeam) {
  World world;
  world.bounds_min = {-6.0, -6.0, 0.0};
  world.bounds_max = {6.0, 6.0, 3.0};
  world.boxes.push_back({Eigen::Vector3d(0.0, 0.0, 1.5), Eigen::Matrix3d::Identity(),
                         Eigen::Vector3d(2.0, 2.0, 1.5)});
  TaughtPath path;
  path.closed = true;
  path.waypoints = {{-4.0, -4.0, 1.5}, {4.0, -4.0, 1.5}, {4.0, 4.0, 1.5}, {-4.0, 4.0, 1.5}};
  const PathCorridor corridor =
      buildPathCorridor(InflatedObstacles(world, 0.2), TaughtPolyline(path), {});
  expectValidCorridor(world, path, corridor, 0.2, 0.1, "square lap");
}

std::string corridorError(const World& world, const TaughtPath& path) {
  try {
    buildPathCorridor(InflatedObstacles(world, 0.2), TaughtPolyline(path), {});
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

TEST(PathCorridor, ErrorsNameThePlaceAndTheObstacle) {
  World world;
  world.bounds_min = {-6.0, -6.0, 0.0};
  world.bounds_max = {6.0, 6.0, 3.0};
  world.cylinders.push_back({Eigen::Vector2d(0.0, 0.0), 0.5, 0.0, 3.0});
  TaughtPath through;
  through.waypoints = {{-4.0, 0.0, 1.5}, {4.0, 0.0, 1.5}};
  const std::string passes = corridorError(world, through);
  EXPECT_NE(passes.find("passes through world.cylinders[0]"), std::string::npos) << passes;
  TaughtPath outside;
  outside.waypoints = {{-4.0, 2.0, 1.5}, {4.0, 2.0, 2.9}};
  const std::string leaves = corridorError(world, outside);
  EXPECT_NE(leaves.find("leaves the world bounds"), std::string::npos) << leaves;
  // 0.05 m beyond the radius from the pillar: free, but a min_overlap ball does not fit.
  TaughtPath tight;
  tight.waypoints = {{-4.0, 0.75, 1.5}, {4.0, 0.75, 1.5}};
  const std::string narrow = corridorError(world, tight);
  EXPECT_NE(narrow.find("cannot cover the path"), std::string::npos) << narrow;
  EXPECT_NE(narrow.find("world.cylinders[0]"), std::string::npos) << narrow;
  // Starting in the narrow place: the seed itself does not fit.
  TaughtPath starting_tight;
  starting_tight.waypoints = {{0.0, 0.75, 1.5}, {4.0, 0.75, 1.5}};
  const std::string seed = corridorError(world, starting_tight);
  EXPECT_NE(seed.find("narrower than min_overlap"), std::string::npos) << seed;
}

}  // namespace
}  // namespace cmpcc::planning
