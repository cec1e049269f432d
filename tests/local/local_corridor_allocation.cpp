// Local corridor cutter: no heap allocation in update() after set-up, on every path (free seed,
// detour, blocked, bad input, map points). This executable counts allocations through
// support/allocation_counter.hpp (operator new and, on glibc without sanitizers, malloc).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <random>
#include <vector>

#include "cmpcc/local/local_corridor_cutter.hpp"
#include "local/local_test_worlds.hpp"
#include "support/allocation_counter.hpp"

namespace cmpcc::local {
namespace {

TEST(LocalCorridorAllocation, CounterSeesAllocations) {
  const long before = gAllocations.load();
  std::vector<double>* vector = new std::vector<double>(100, 1.0);
  delete vector;
  EXPECT_GE(gAllocations.load() - before, 2);
}

TEST(LocalCorridorAllocation, UpdateDoesNotAllocateAfterSetUp) {
  const LocalCorridorSettings settings;
  LocalCorridorCutter cutter(settings);
  std::mt19937 random(3);
  const std::vector<Eigen::Vector3d> seed =
      test::arcSeed(Eigen::Vector3d(0, 0, 1), 0.2, 0.03, 0.2, 20);
  const std::vector<Eigen::Vector3d> clutter = test::clutterAround(seed, 0.45, 0.08, 30, random);
  std::vector<Eigen::Vector3d> blocked = clutter;
  test::sampleBox(seed[10] - Eigen::Vector3d(0.3, 0.3, 0.3),
                  seed[10] + Eigen::Vector3d(0.3, 0.3, 0.3), 0.08, blocked);
  std::vector<Eigen::Vector3d> wall;
  test::sampleBox(Eigen::Vector3d(2.0, -9, -4), Eigen::Vector3d(2.2, 9, 6), 0.1, wall);
  const std::vector<Eigen::Vector3d> nothing;
  std::vector<Eigen::Vector3d> too_many(static_cast<std::size_t>(settings.max_points) + 1,
                                        Eigen::Vector3d::Zero());
  Eigen::Matrix3Xd matrix(3, static_cast<Eigen::Index>(clutter.size()));
  for (std::size_t i = 0; i < clutter.size(); ++i) {
    matrix.col(static_cast<Eigen::Index>(i)) = clutter[i];
  }
  const PointSpan clutter_span(clutter), blocked_span(blocked), wall_span(wall),
      nothing_span(nothing), many_span(too_many), matrix_span(matrix), seed_span(seed);
  const PointSpan one_stage(seed.data()->data(), 1);

  int counts[5] = {0, 0, 0, 0, 0};
  const long before = gAllocations.load();
  for (int round = 0; round < 3; ++round) {
    ++counts[static_cast<int>(cutter.update(clutter_span, seed_span))];
    ++counts[static_cast<int>(cutter.update(blocked_span, seed_span))];
    counts[0] += cutter.deepestPolyhedron(seed[10]) < 0 ? 100 : 0;  // a detour's polyhedron
    ++counts[static_cast<int>(cutter.update(wall_span, seed_span))];
    ++counts[static_cast<int>(cutter.update(nothing_span, one_stage, matrix_span))];
    ++counts[static_cast<int>(cutter.update(many_span, seed_span))];
    ++counts[static_cast<int>(cutter.update(clutter_span, nothing_span))];
  }
  const long allocations = gAllocations.load() - before;
  EXPECT_EQ(allocations, 0);
  // The measured region took every path.
  EXPECT_EQ(counts[static_cast<int>(LocalCorridorStatus::ok)], 6);
  EXPECT_EQ(counts[static_cast<int>(LocalCorridorStatus::detoured)], 3);
  EXPECT_EQ(counts[static_cast<int>(LocalCorridorStatus::blocked)], 3);
  EXPECT_EQ(counts[static_cast<int>(LocalCorridorStatus::too_many_points)], 3);
  EXPECT_EQ(counts[static_cast<int>(LocalCorridorStatus::invalid_seed)], 3);
}

}  // namespace
}  // namespace cmpcc::local
