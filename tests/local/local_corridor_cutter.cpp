// The local corridor cutter on seeded random worlds: every guarantee checked against every point
// (tests/local/local_test_worlds.hpp), detours around a blocked seed, a filled passage reported
// where it begins, and the degenerate inputs.

#include "cmpcc/local/local_corridor_cutter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "cmpcc/geometry/polygon_tube.hpp"
#include "local/local_test_worlds.hpp"

namespace cmpcc::local {
namespace {

using test::arcSeed;
using test::clutterAround;
using test::expectCorridorGuarantees;
using test::sampleBox;
using test::segmentPointSquared;

constexpr int kSeeds = 12;

double clearanceOf(const LocalCorridorSettings& s) { return s.robot_radius + s.min_overlap; }

TEST(LocalCorridorCutter, FreeSeedIsTheSpineAndItsStagesStayInside) {
  const LocalCorridorSettings settings;
  LocalCorridorCutter cutter(settings);
  int faces_cut = 0;
  for (int seed_number = 1; seed_number <= kSeeds; ++seed_number) {
    std::mt19937 random(static_cast<unsigned>(seed_number));
    std::uniform_real_distribution<double> heading(-M_PI, M_PI), turn(-0.12, 0.12);
    const std::vector<Eigen::Vector3d> seed =
        arcSeed(Eigen::Vector3d(0, 0, 1), heading(random), turn(random), 0.15, 20);
    const std::vector<Eigen::Vector3d> cloud =
        clutterAround(seed, clearanceOf(settings) + 0.02, 0.08, 40, random);
    ASSERT_EQ(cutter.update(cloud, seed), LocalCorridorStatus::ok) << "seed " << seed_number;
    SCOPED_TRACE("seed " + std::to_string(seed_number));
    ASSERT_EQ(cutter.spineSize(), 21);
    EXPECT_EQ(cutter.blockCause(), BlockCause::none);
    EXPECT_EQ(cutter.blockedStage(), -1);
    for (int k = 0; k <= 20; ++k) {
      EXPECT_EQ(cutter.spineStage(k), k);
      EXPECT_EQ(cutter.spineVertex(k), seed[static_cast<std::size_t>(k)]);
      const int p = cutter.stagePolyhedron(k);
      ASSERT_GE(p, 0);
      // The previous plan's stage is min_overlap deep in its polyhedron (1e-8: the cut's slack).
      EXPECT_LE(cutter.polyhedron(p).signedDistance(seed[static_cast<std::size_t>(k)]),
                -settings.min_overlap + 1e-8);
      // The tube takes the polyhedron as it is (repeated faces are ignored).
      const Eigen::Vector3d tangent = seed[static_cast<std::size_t>(std::min(k + 1, 20))] -
                                      seed[static_cast<std::size_t>(std::min(k + 1, 20) - 1)];
      PolygonTube tube;
      EXPECT_EQ(buildTube(cutter.polyhedron(p), seed[static_cast<std::size_t>(k)], tangent, tube),
                TubeStatus::ok);
      EXPECT_LE(tube.rowCount(), cutter.faceCount(p));
    }
    for (int i = 0; i < cutter.polyhedronCount(); ++i) faces_cut += cutter.faceCount(i) - 6;
    expectCorridorGuarantees(cutter, cloud);
  }
  // The worlds are cluttered enough that the cuts, not the boxes, shape the polyhedra.
  EXPECT_GT(faces_cut, 5 * kSeeds);
}

TEST(LocalCorridorCutter, BlockedSeedDetoursCollisionFreeAndRejoins) {
  const LocalCorridorSettings settings;
  LocalCorridorCutter cutter(settings);
  for (int seed_number = 1; seed_number <= kSeeds; ++seed_number) {
    SCOPED_TRACE("seed " + std::to_string(seed_number));
    std::mt19937 random(static_cast<unsigned>(100 + seed_number));
    std::uniform_real_distribution<double> where(1.5, 2.5), offset(-0.3, 0.3), half(0.2, 0.6);
    const std::vector<Eigen::Vector3d> seed = arcSeed(Eigen::Vector3d(0, 0, 1), 0.0, 0.0, 0.2, 20);
    std::vector<Eigen::Vector3d> cloud =
        clutterAround(seed, clearanceOf(settings) + 0.02, 0.08, 15, random);
    const Eigen::Vector3d center(where(random), offset(random), 1.0 + offset(random));
    const Eigen::Vector3d extent(half(random), half(random), half(random));
    sampleBox(center - extent, center + extent, 0.08, cloud);

    ASSERT_EQ(cutter.update(cloud, seed), LocalCorridorStatus::detoured);
    EXPECT_EQ(cutter.detourCount(), 1);
    expectCorridorGuarantees(cutter, cloud);
    // It rejoins: the spine ends at the seed's last stage, the stages after the box are on it.
    ASSERT_GT(cutter.spineSize(), 2);
    EXPECT_EQ(cutter.spineStage(cutter.spineSize() - 1), 20);
    int detour_vertices = 0;
    for (int v = 0; v < cutter.spineSize(); ++v) detour_vertices += cutter.spineStage(v) < 0;
    EXPECT_GT(detour_vertices, 0);
    // Where the detour may leave and rejoin: a stage beyond the clearance, and two cells more.
    const double reach = extent(0) + clearanceOf(settings) + 0.2 + 0.4;
    for (int k = 0; k <= 20; ++k) {
      const double x = seed[static_cast<std::size_t>(k)](0);
      if (x < center(0) - reach || x > center(0) + reach) {
        EXPECT_GE(cutter.stagePolyhedron(k), 0) << "stage " << k << " at x " << x;
      }
      if (std::abs(x - center(0)) < extent(0)) {
        EXPECT_EQ(cutter.stagePolyhedron(k), -1);
      }
    }
  }
}

// The first arc length at which the straight seed comes closer than `clearance` to a point,
// by bisection on the brute-force distance (the distance to a wall ahead only decreases).
// `blocked_at` is an arc length known to be blocked.
double bruteForceBlockedArc(const std::vector<Eigen::Vector3d>& seed,
                            const std::vector<Eigen::Vector3d>& cloud, double clearance,
                            double blocked_at) {
  const Eigen::Vector3d direction = (seed.back() - seed.front()).normalized();
  const auto blocked = [&](double arc) {
    const Eigen::Vector3d at = seed.front() + arc * direction;
    for (const Eigen::Vector3d& p : cloud) {
      if ((p - at).squaredNorm() < clearance * clearance) return true;
    }
    return false;
  };
  double low = 0.0, high = blocked_at;
  for (int i = 0; i < 60; ++i) {
    const double middle = 0.5 * (low + high);
    (blocked(middle) ? high : low) = middle;
  }
  return high;
}

TEST(LocalCorridorCutter, FilledPassageIsBlockedWhereItBegins) {
  LocalCorridorSettings settings;
  // Enough to search every cell in front of the wall (half the map's 108000).
  settings.max_search_nodes = 200000;
  LocalCorridorCutter cutter(settings), default_budget;
  for (int seed_number = 1; seed_number <= 6; ++seed_number) {
    SCOPED_TRACE("seed " + std::to_string(seed_number));
    std::mt19937 random(static_cast<unsigned>(200 + seed_number));
    std::uniform_real_distribution<double> where(1.2, 3.2);
    const std::vector<Eigen::Vector3d> seed = arcSeed(Eigen::Vector3d(0, 0, 1), 0.0, 0.0, 0.2, 20);
    // A wall across the whole map (its box reaches past the map on every side but the front).
    std::vector<Eigen::Vector3d> cloud;
    const double x = where(random);
    sampleBox(Eigen::Vector3d(x, -9, -4), Eigen::Vector3d(x + 0.2, 9, 6), 0.1, cloud);

    ASSERT_EQ(cutter.update(cloud, seed), LocalCorridorStatus::blocked);
    EXPECT_EQ(cutter.blockCause(), BlockCause::obstacle);
    // With the default budget the search gives up first, at the same place.
    const double arc_searched = cutter.blockedArc();
    ASSERT_EQ(default_budget.update(cloud, seed), LocalCorridorStatus::blocked);
    EXPECT_EQ(default_budget.blockCause(), BlockCause::search_limit);
    EXPECT_EQ(default_budget.blockedArc(), arc_searched);
    ASSERT_EQ(cutter.update(cloud, seed), LocalCorridorStatus::blocked);
    const double arc = bruteForceBlockedArc(seed, cloud, clearanceOf(settings), x);
    EXPECT_NEAR(cutter.blockedArc(), arc, 1e-9);
    const int stage = cutter.blockedStage();
    ASSERT_GE(stage, 0);
    EXPECT_LE(0.2 * stage, arc + 1e-12);
    EXPECT_GT(0.2 * (stage + 1), arc);
    // The corridor goes up to the blocking stage and no further.
    EXPECT_EQ(cutter.spineStage(cutter.spineSize() - 1), stage);
    EXPECT_EQ(cutter.stagePolyhedron(stage), cutter.polyhedronCount() - 1);
    if (stage + 1 <= 20) {
      EXPECT_EQ(cutter.stagePolyhedron(stage + 1), -1);
    }
    expectCorridorGuarantees(cutter, cloud);
  }
}

TEST(LocalCorridorCutter, SeedLeavingTheMapIsBlockedAtTheEdge) {
  LocalCorridorSettings settings;
  settings.map_half_size = Eigen::Vector3d(1.5, 1.5, 1.5);
  LocalCorridorCutter cutter(settings);
  // 8 m long: the map (3 m wide, centred on the seed) holds its middle only.
  const std::vector<Eigen::Vector3d> seed = arcSeed(Eigen::Vector3d(0, 0, 1), 0.0, 0.0, 0.4, 20);
  ASSERT_EQ(cutter.update(std::vector<Eigen::Vector3d>{}, seed), LocalCorridorStatus::blocked);
  EXPECT_EQ(cutter.blockCause(), BlockCause::map_edge);
  EXPECT_EQ(cutter.blockedStage(), 0);
  EXPECT_EQ(cutter.polyhedronCount(), 0);
}

TEST(LocalCorridorCutter, EmptyCloudGivesTheBoxes) {
  const LocalCorridorSettings settings;
  LocalCorridorCutter cutter(settings);
  const std::vector<Eigen::Vector3d> seed = arcSeed(Eigen::Vector3d(1, 2, 1), 0.5, 0.05, 0.15, 20);
  ASSERT_EQ(cutter.update(std::vector<Eigen::Vector3d>{}, seed), LocalCorridorStatus::ok);
  ASSERT_EQ(cutter.polyhedronCount(), 5);  // 20 segments, 4 a polyhedron
  for (int i = 0; i < 5; ++i) EXPECT_EQ(cutter.faceCount(i), 6);
  expectCorridorGuarantees(cutter, {});
  EXPECT_EQ(cutter.mapPointCount(), 0u);
}

TEST(LocalCorridorCutter, AllStagesAtOnePoint) {
  const LocalCorridorSettings settings;
  LocalCorridorCutter cutter(settings);
  std::mt19937 random(7);
  const std::vector<Eigen::Vector3d> seed(21, Eigen::Vector3d(0.3, -0.2, 1.1));
  const std::vector<Eigen::Vector3d> cloud =
      clutterAround({seed[0]}, clearanceOf(settings) + 0.02, 0.08, 40, random);
  ASSERT_EQ(cutter.update(cloud, seed), LocalCorridorStatus::ok);
  EXPECT_EQ(cutter.polyhedronCount(), 5);
  for (int k = 0; k <= 20; ++k) {
    ASSERT_GE(cutter.stagePolyhedron(k), 0);
    EXPECT_LE(cutter.polyhedron(cutter.stagePolyhedron(k)).signedDistance(seed[0]),
              -settings.min_overlap + 1e-8);
  }
  expectCorridorGuarantees(cutter, cloud);
  // One stage only: one polyhedron around it.
  ASSERT_EQ(cutter.update(cloud, std::vector<Eigen::Vector3d>{seed[0]}), LocalCorridorStatus::ok);
  EXPECT_EQ(cutter.polyhedronCount(), 1);
  EXPECT_EQ(cutter.stagePolyhedron(0), 0);
  expectCorridorGuarantees(cutter, cloud);
}

TEST(LocalCorridorCutter, PointsExactlyOnTheSpine) {
  const LocalCorridorSettings settings;
  LocalCorridorCutter cutter(settings);
  const std::vector<Eigen::Vector3d> seed = arcSeed(Eigen::Vector3d(0, 0, 1), 0.0, 0.0, 0.2, 20);
  // On stage 10: the seed detours around the point.
  const std::vector<Eigen::Vector3d> on_stage{seed[10]};
  ASSERT_EQ(cutter.update(on_stage, seed), LocalCorridorStatus::detoured);
  EXPECT_EQ(cutter.stagePolyhedron(10), -1);
  expectCorridorGuarantees(cutter, on_stage);
  // On stage 0, where the vehicle is: blocked there, no polyhedron.
  const std::vector<Eigen::Vector3d> on_vehicle{seed[0]};
  ASSERT_EQ(cutter.update(on_vehicle, seed), LocalCorridorStatus::blocked);
  EXPECT_EQ(cutter.blockedStage(), 0);
  EXPECT_EQ(cutter.blockedArc(), 0.0);
  EXPECT_EQ(cutter.polyhedronCount(), 0);
  EXPECT_EQ(cutter.deepestPolyhedron(seed[0]), -1);
}

TEST(LocalCorridorCutter, BadInputIsReportedAndNothingIsCut) {
  LocalCorridorSettings settings;
  settings.max_stages = 10;
  settings.max_points = 100;
  LocalCorridorCutter cutter(settings);
  const std::vector<Eigen::Vector3d> seed = arcSeed(Eigen::Vector3d(0, 0, 1), 0.0, 0.0, 0.2, 10);
  EXPECT_EQ(cutter.update(std::vector<Eigen::Vector3d>{}, seed), LocalCorridorStatus::ok);
  const std::vector<Eigen::Vector3d> many(101, Eigen::Vector3d(5, 5, 5));
  EXPECT_EQ(cutter.update(many, seed), LocalCorridorStatus::too_many_points);
  EXPECT_EQ(cutter.polyhedronCount(), 0);
  // The limit is on cloud and map points together.
  const std::vector<Eigen::Vector3d> half(51, Eigen::Vector3d(5, 5, 5));
  EXPECT_EQ(cutter.update(half, seed, half), LocalCorridorStatus::too_many_points);
  EXPECT_EQ(cutter.update(std::vector<Eigen::Vector3d>{}, std::vector<Eigen::Vector3d>{}),
            LocalCorridorStatus::invalid_seed);
  const std::vector<Eigen::Vector3d> long_seed =
      arcSeed(Eigen::Vector3d(0, 0, 1), 0.0, 0.0, 0.1, 11);
  EXPECT_EQ(cutter.update(std::vector<Eigen::Vector3d>{}, long_seed),
            LocalCorridorStatus::invalid_seed);
  std::vector<Eigen::Vector3d> nan_seed = seed;
  nan_seed[3](1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(cutter.update(std::vector<Eigen::Vector3d>{}, nan_seed),
            LocalCorridorStatus::invalid_seed);
  EXPECT_EQ(cutter.polyhedronCount(), 0);
  // A non-finite cloud point carries no information and is ignored.
  std::vector<Eigen::Vector3d> nan_cloud{
      Eigen::Vector3d(std::nan(""), 0, 1),
      Eigen::Vector3d(1, std::numeric_limits<double>::infinity(), 1)};
  EXPECT_EQ(cutter.update(nan_cloud, seed), LocalCorridorStatus::ok);
  EXPECT_EQ(cutter.mapPointCount(), 0u);

  const auto message = [](LocalCorridorSettings bad) {
    try {
      bad.validate();
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  LocalCorridorSettings bad;
  bad.voxel_size = 0.0;
  EXPECT_EQ(message(bad), "LocalCorridorSettings.voxel_size: 0 is not in [0.05, 2]");
  bad = LocalCorridorSettings();
  bad.min_overlap = 2.5;
  EXPECT_EQ(message(bad), "LocalCorridorSettings.min_overlap: 2.5 is not < max_half_size (2)");
  bad = LocalCorridorSettings();
  bad.max_faces = 65;
  EXPECT_EQ(message(bad), "LocalCorridorSettings.max_faces: 65 is not in [8, 64]");
  bad = LocalCorridorSettings();
  bad.voxel_size = 0.05;
  bad.map_half_size = Eigen::Vector3d(20, 20, 10);
  EXPECT_NE(message(bad).find("more than 16 million"), std::string::npos) << message(bad);
  EXPECT_THROW(LocalCorridorCutter{bad}, std::invalid_argument);
}

TEST(LocalCorridorCutter, SameInputSameBitsAndNoStateCarriedOver) {
  const LocalCorridorSettings settings;
  std::mt19937 random(11);
  const std::vector<Eigen::Vector3d> seed = arcSeed(Eigen::Vector3d(0, 0, 1), 0.3, 0.05, 0.2, 20);
  std::vector<Eigen::Vector3d> cloud =
      clutterAround(seed, clearanceOf(settings) + 0.02, 0.08, 30, random);
  sampleBox(Eigen::Vector3d(1.6, -0.2, 0.7), Eigen::Vector3d(2.2, 1.2, 1.4), 0.08, cloud);
  LocalCorridorCutter first(settings), second(settings);
  first.update(cloud, seed);
  // The second cutter has seen another world first.
  second.update(std::vector<Eigen::Vector3d>(cloud.begin(), cloud.begin() + 100), seed);
  // The same points as a matrix (no copy of the cloud in the cutter either way).
  Eigen::Matrix3Xd matrix(3, static_cast<Eigen::Index>(cloud.size()));
  for (std::size_t i = 0; i < cloud.size(); ++i)
    matrix.col(static_cast<Eigen::Index>(i)) = cloud[i];
  second.update(matrix, seed);
  ASSERT_EQ(first.status(), second.status());
  ASSERT_EQ(first.polyhedronCount(), second.polyhedronCount());
  ASSERT_EQ(first.spineSize(), second.spineSize());
  for (int v = 0; v < first.spineSize(); ++v) {
    EXPECT_EQ(first.spineVertex(v), second.spineVertex(v));
  }
  for (int i = 0; i < first.polyhedronCount(); ++i) {
    EXPECT_EQ(first.polyhedron(i).normals(), second.polyhedron(i).normals());
    EXPECT_EQ(first.polyhedron(i).offsets(), second.polyhedron(i).offsets());
  }
  const Corridor corridor = first.corridor();
  ASSERT_EQ(static_cast<int>(corridor.size()), first.polyhedronCount());
  for (int i = 0; i < first.polyhedronCount(); ++i) {
    EXPECT_EQ(corridor.polyhedron(static_cast<std::size_t>(i)).faceCount(), first.faceCount(i));
  }
}

// The guarantees hold at the ends of the ranges that change the cut: one stage a polyhedron,
// the fewest faces (pieces halved, boxes shrunk, or the corridor ending for capacity), no
// radius, a fine and a coarse map, small and large boxes.
TEST(LocalCorridorCutter, SettingExtremesKeepTheGuarantees) {
  std::vector<LocalCorridorSettings> variants(7);
  variants[0].stages_per_polyhedron = 1;
  variants[1].max_faces = 8;
  variants[2].robot_radius = 0.0;
  variants[3].voxel_size = 0.05;
  variants[3].map_half_size = Eigen::Vector3d(4, 4, 2);
  variants[4].voxel_size = 0.5;
  variants[5].max_half_size = 0.15;
  variants[5].min_overlap = 0.05;
  variants[6].max_half_size = 8.0;
  variants[6].stages_per_polyhedron = 20;
  for (std::size_t v = 0; v < variants.size(); ++v) {
    LocalCorridorCutter cutter(variants[v]);
    for (int seed_number = 1; seed_number <= 4; ++seed_number) {
      SCOPED_TRACE("variant " + std::to_string(v) + " seed " + std::to_string(seed_number));
      std::mt19937 random(static_cast<unsigned>(300 + seed_number));
      const std::vector<Eigen::Vector3d> seed =
          arcSeed(Eigen::Vector3d(0, 0, 1), 0.2 * seed_number, 0.08, 0.15, 20);
      std::vector<Eigen::Vector3d> cloud =
          clutterAround(seed, clearanceOf(variants[v]) + 0.02, 0.08, 30, random);
      // And one box on the seed for a detour.
      sampleBox(seed[12] - Eigen::Vector3d(0.25, 0.25, 0.25),
                seed[12] + Eigen::Vector3d(0.25, 0.25, 0.25), 0.08, cloud);
      const LocalCorridorStatus status = cutter.update(cloud, seed);
      EXPECT_TRUE(
          status == LocalCorridorStatus::detoured ||
          (status == LocalCorridorStatus::blocked && (cutter.blockCause() == BlockCause::capacity ||
                                                      cutter.blockCause() == BlockCause::obstacle)))
          << toString(status) << ", " << toString(cutter.blockCause());
      EXPECT_GT(cutter.polyhedronCount(), 0);
      if (status == LocalCorridorStatus::blocked) {
        // The corridor reaches the stage it reports, and that stage ends the spine.
        EXPECT_EQ(cutter.spineStage(cutter.spineSize() - 1), cutter.blockedStage());
        EXPECT_EQ(cutter.pieceLast(cutter.polyhedronCount() - 1), cutter.spineSize() - 1);
        EXPECT_GE(cutter.stagePolyhedron(cutter.blockedStage()), 0);
      }
      for (int i = 0; i < cutter.polyhedronCount(); ++i) {
        EXPECT_LE(cutter.faceCount(i), variants[v].max_faces);
      }
      expectCorridorGuarantees(cutter, cloud);
    }
  }
}

TEST(LocalCorridorCutter, MapPointsAreObstaclesLikeTheCloud) {
  const LocalCorridorSettings settings;
  LocalCorridorCutter cutter(settings);
  std::mt19937 random(5);
  const std::vector<Eigen::Vector3d> seed = arcSeed(Eigen::Vector3d(0, 0, 1), 0.0, 0.1, 0.15, 20);
  const std::vector<Eigen::Vector3d> cloud =
      clutterAround(seed, clearanceOf(settings) + 0.02, 0.08, 20, random);
  const std::vector<Eigen::Vector3d> map =
      clutterAround(seed, clearanceOf(settings) + 0.02, 0.08, 20, random);
  ASSERT_EQ(cutter.update(cloud, seed, map), LocalCorridorStatus::ok);
  std::vector<Eigen::Vector3d> all = cloud;
  all.insert(all.end(), map.begin(), map.end());
  expectCorridorGuarantees(cutter, all);
}

}  // namespace
}  // namespace cmpcc::local

namespace cmpcc::local {
namespace {

// A known floor (z_min): the local map ends there. A wall the seed crosses, seen only from
// z = 1 m up (a sensor's lowest ray): without the floor the detour passes under it; with the
// floor 0.5 m below the wall's bottom (less than two clearances) the seed is blocked, and no
// polyhedron reaches below z_min + robot_radius.
TEST(LocalCorridorCutter, AKnownFloorBoundsTheMapTheSearchAndThePolyhedra) {
  LocalCorridorSettings settings;
  std::vector<Eigen::Vector3d> seed;
  for (int k = 0; k <= 20; ++k) seed.emplace_back(0.15 * k, 0.0, 1.5);
  std::vector<Eigen::Vector3d> wall;
  test::sampleBox(Eigen::Vector3d(1.4, -8.0, 1.0), Eigen::Vector3d(1.6, 8.0, 6.0), 0.08, wall);
  LocalCorridorCutter open(settings);
  ASSERT_EQ(open.update(wall, seed), LocalCorridorStatus::detoured);
  double lowest = 1e9;
  for (int v = 0; v < open.spineSize(); ++v) lowest = std::min(lowest, open.spineVertex(v).z());
  EXPECT_LT(lowest, 1.0 - clearanceOf(settings)) << "under the wall";

  settings.z_min = 0.5;
  LocalCorridorCutter floored(settings);
  ASSERT_EQ(floored.update(wall, seed), LocalCorridorStatus::blocked);
  EXPECT_EQ(floored.blockCause(), BlockCause::obstacle);
  for (int v = 0; v < floored.spineSize(); ++v) {
    EXPECT_GE(floored.spineVertex(v).z(), settings.z_min + clearanceOf(settings) - 1e-9);
  }
  ASSERT_GT(floored.polyhedronCount(), 0);
  for (int i = 0; i < floored.polyhedronCount(); ++i) {
    for (int v = 0; v < floored.spineSize(); ++v) {
      Eigen::Vector3d below = floored.spineVertex(v);
      below.z() = settings.z_min + settings.robot_radius - 1e-6;
      EXPECT_GT(floored.polyhedron(i).signedDistance(below), 0.0) << i << " " << v;
    }
  }
  // z_min must stay below z_max.
  settings.z_max = settings.z_min;
  EXPECT_THROW(settings.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace cmpcc::local

namespace cmpcc::local {
namespace {

// The fallback radius: the vehicle (stage 0) within robot_radius + min_overlap of a point but
// beyond fallback_robot_radius + min_overlap. With robot_radius the seed is blocked at stage 0
// (no polyhedron: the controller could only hold position); with the fallback the corridor is
// cut and every point is the fallback radius beyond every polyhedron; switching back restores
// the first answer bit for bit. Random clutter, the near point at a random bearing.
TEST(LocalCorridorCutter, TheFallbackRadiusCutsWhereTheVehicleIsInsideTheClearance) {
  LocalCorridorSettings settings;
  settings.robot_radius = 0.35;
  settings.fallback_robot_radius = 0.2;
  settings.min_overlap = 0.03;
  LocalCorridorCutter cutter(settings);
  EXPECT_TRUE(cutter.hasFallbackRadius());
  for (int seed_number = 1; seed_number <= kSeeds; ++seed_number) {
    SCOPED_TRACE("seed " + std::to_string(seed_number));
    std::mt19937 random(static_cast<unsigned>(300 + seed_number));
    std::uniform_real_distribution<double> bearing(-M_PI, M_PI), gap(0.24, 0.37);
    const std::vector<Eigen::Vector3d> seed = arcSeed(Eigen::Vector3d(0, 0, 1), 0.0, 0.0, 0.2, 20);
    std::vector<Eigen::Vector3d> cloud = clutterAround(seed, 0.6, 0.08, 20, random);
    // One point beside stage 0, across the seed: inside the full clearance (0.38), outside the
    // fallback's (0.23).
    const double angle = bearing(random);
    cloud.push_back(seed[0] + gap(random) * Eigen::Vector3d(0.0, std::cos(angle), std::sin(angle)));
    cutter.useFallbackRadius(false);
    ASSERT_EQ(cutter.update(cloud, seed), LocalCorridorStatus::blocked);
    EXPECT_EQ(cutter.blockedStage(), 0);
    EXPECT_EQ(cutter.polyhedronCount(), 0);
    cutter.useFallbackRadius(true);
    EXPECT_EQ(cutter.activeRadius(), 0.2);
    const LocalCorridorStatus status = cutter.update(cloud, seed);
    EXPECT_NE(status, LocalCorridorStatus::blocked);
    ASSERT_GT(cutter.polyhedronCount(), 0);
    expectCorridorGuarantees(cutter, cloud);
    cutter.useFallbackRadius(false);
    EXPECT_EQ(cutter.activeRadius(), 0.35);
    EXPECT_EQ(cutter.update(cloud, seed), LocalCorridorStatus::blocked);
    EXPECT_EQ(cutter.polyhedronCount(), 0);
  }
  // Without a fallback radius the switch changes nothing; a fallback above the radius is refused.
  LocalCorridorCutter plain{LocalCorridorSettings{}};
  EXPECT_FALSE(plain.hasFallbackRadius());
  plain.useFallbackRadius(true);
  EXPECT_EQ(plain.activeRadius(), LocalCorridorSettings{}.robot_radius);
  settings.fallback_robot_radius = 0.4;
  try {
    settings.validate();
    ADD_FAILURE() << "a fallback radius above robot_radius validated";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("fallback_robot_radius: 0.4"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace cmpcc::local
