// One update of the local corridor cutter (include/cmpcc/local/local_corridor_cutter.hpp): a
// seeded cluttered world of boxes and vertical cylinders sampled into `points` surface points
// (all inside the default 12 x 12 x 6 m local map), a gently curving seed of `stages` stages
// 0.15 m apart (3 m/s at dt 0.05 s) kept free of them. BM_LocalCorridorDetour adds a box across
// the seed's middle, so the update also searches and cuts a detour; BM_LocalCorridorBlocked a
// wall across the whole map (the worst case: the search expands max_search_nodes cells).
// Counters: polyhedra, their distinct faces, the points inside the map.

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "cmpcc/local/local_corridor_cutter.hpp"

namespace {

using cmpcc::local::LocalCorridorCutter;
using cmpcc::local::LocalCorridorSettings;

std::vector<Eigen::Vector3d> benchSeed(int stages) {
  std::vector<Eigen::Vector3d> seed{Eigen::Vector3d(0, 0, 1.5)};
  double heading = 0.0;
  for (int k = 0; k < stages; ++k) {
    heading += 0.02;
    seed.push_back(seed.back() + 0.15 * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0));
  }
  return seed;
}

double segmentDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-30), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

// Boxes (half sizes 0.2 to 1 m) and cylinders (radius 0.1 to 0.5 m, 3 m tall) around the seed,
// none within 0.5 m of it, their surfaces sampled at the spacing that gives `count` points.
std::vector<Eigen::Vector3d> benchCloud(const std::vector<Eigen::Vector3d>& seed, int count) {
  struct Shape {
    bool box;
    Eigen::Vector3d center, half;
  };
  std::mt19937 random(2026);
  std::uniform_real_distribution<double> x(-4.0, 10.0), y(-5.0, 5.0), z(0.0, 3.0), size(0.2, 1.0),
      unit(0.0, 1.0);
  std::vector<Shape> shapes;
  double area = 0.0;
  while (shapes.size() < 80) {
    Shape shape{unit(random) < 0.5, Eigen::Vector3d(x(random), y(random), z(random)),
                Eigen::Vector3d(size(random), size(random), size(random))};
    if (!shape.box) shape.half = Eigen::Vector3d(0.5 * shape.half(0), 0.5 * shape.half(0), 1.5);
    bool clear = true;
    for (std::size_t k = 0; k + 1 < seed.size(); ++k) {
      // Conservative: the shape's bounding sphere.
      clear =
          clear && segmentDistance(seed[k], seed[k + 1], shape.center) > shape.half.norm() + 0.5;
    }
    if (!clear) continue;
    shapes.push_back(shape);
    const Eigen::Vector3d& h = shape.half;
    area += shape.box ? 8.0 * (h(0) * h(1) + h(1) * h(2) + h(0) * h(2))
                      : 2.0 * M_PI * h(0) * 2.0 * h(2);
  }
  const double spacing = std::sqrt(area / count);
  std::vector<Eigen::Vector3d> points;
  std::uniform_real_distribution<double> side(-1.0, 1.0);
  // Random points on the surfaces, in proportion to each surface's area.
  for (const Shape& shape : shapes) {
    const Eigen::Vector3d& h = shape.half;
    const double shape_area = shape.box ? 8.0 * (h(0) * h(1) + h(1) * h(2) + h(0) * h(2))
                                        : 2.0 * M_PI * h(0) * 2.0 * h(2);
    const int n = static_cast<int>(std::lround(shape_area / (spacing * spacing)));
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d p;
      if (shape.box) {
        p = Eigen::Vector3d(side(random), side(random), side(random));
        const int axis = static_cast<int>(3.0 * unit(random)) % 3;
        p(axis) = p(axis) < 0.0 ? -1.0 : 1.0;
        p = shape.center + p.cwiseProduct(h);
      } else {
        const double angle = M_PI * side(random);
        p = shape.center +
            Eigen::Vector3d(h(0) * std::cos(angle), h(0) * std::sin(angle), h(2) * side(random));
      }
      points.push_back(p);
    }
  }
  points.resize(static_cast<std::size_t>(count), Eigen::Vector3d(20, 20, 20));
  return points;
}

enum class Case { free, detour, blocked };

void run(benchmark::State& state, Case kind) {
  const bool detour = kind == Case::detour;
  const int count = static_cast<int>(state.range(0));
  const int stages = static_cast<int>(state.range(1));
  const std::vector<Eigen::Vector3d> seed = benchSeed(stages);
  std::vector<Eigen::Vector3d> cloud = benchCloud(seed, count);
  if (detour) {
    // A 0.6 m cube of 400 points on the seed's middle stage.
    const Eigen::Vector3d middle = seed[static_cast<std::size_t>(stages / 2)];
    std::mt19937 random(7);
    std::uniform_real_distribution<double> side(-0.3, 0.3);
    for (int i = 0; i < 400; ++i) {
      Eigen::Vector3d p(side(random), side(random), side(random));
      p(i % 3) = i % 2 == 0 ? -0.3 : 0.3;
      cloud[static_cast<std::size_t>(i)] = middle + p;
    }
  }
  if (kind == Case::blocked) {
    // A wall of 10000 points across the whole map, 1.5 m ahead: the search gives up after
    // max_search_nodes cells.
    for (int i = 0; i < 10000; ++i) {
      cloud[static_cast<std::size_t>(i)] =
          Eigen::Vector3d(1.5, -8.0 + 16.0 * (i % 100) / 99.0, -3.0 + 9.0 * (i / 100) / 99.0);
    }
  }
  LocalCorridorSettings settings;
  settings.max_stages = std::max(settings.max_stages, stages);
  LocalCorridorCutter cutter(settings);
  const auto expected = kind == Case::free     ? cmpcc::local::LocalCorridorStatus::ok
                        : kind == Case::detour ? cmpcc::local::LocalCorridorStatus::detoured
                                               : cmpcc::local::LocalCorridorStatus::blocked;
  if (cutter.update(cloud, seed) != expected) {
    state.SkipWithError(cmpcc::local::toString(cutter.status()));
    return;
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(cutter.update(cloud, seed));
  }
  int faces = 0;
  for (int i = 0; i < cutter.polyhedronCount(); ++i) faces += cutter.faceCount(i);
  state.counters["polyhedra"] = cutter.polyhedronCount();
  state.counters["blocked_stage"] = cutter.blockedStage();
  state.counters["cause"] = static_cast<int>(cutter.blockCause());
  state.counters["faces"] = faces;
  state.counters["map_points"] = static_cast<double>(cutter.mapPointCount());
}

void BM_LocalCorridor(benchmark::State& state) { run(state, Case::free); }
void BM_LocalCorridorDetour(benchmark::State& state) { run(state, Case::detour); }
void BM_LocalCorridorBlocked(benchmark::State& state) { run(state, Case::blocked); }

BENCHMARK(BM_LocalCorridor)
    ->ArgNames({"points", "stages"})
    ->Args({10000, 20})
    ->Args({100000, 20})
    ->Args({300000, 20})
    ->Args({100000, 10})
    ->Args({100000, 40})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LocalCorridorDetour)
    ->ArgNames({"points", "stages"})
    ->Args({100000, 20})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LocalCorridorBlocked)
    ->ArgNames({"points", "stages"})
    ->Args({100000, 20})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
