// Global planner timings: a 40-polyhedron box corridor in a 100k-point cloud (issue goal: under
// 100 ms), its scaling with the cloud size and the path length, and full planTrack runs of random
// room, forest and lap tracks (goal for the default scenario's reference: under 1 s).
//
//   bench_planner --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "cmpcc/planning/global_planner.hpp"
#include "cmpcc/planning/obstacle_inflation.hpp"
#include "cmpcc/planning/path_corridor.hpp"
#include "cmpcc/planning/random_world.hpp"
#include "cmpcc/planning/taught_polyline.hpp"

namespace {

using namespace cmpcc::planning;

/// Deterministic uniform [0, 1) from a 64-bit LCG-mixed counter (the same numbers everywhere).
double unit(std::uint64_t& state) {
  state = state * 6364136223846793005ull + 1442695040888963407ull;
  return static_cast<double>(state >> 11) * 0x1.0p-53;
}

/// A scanned hall `length` m long, 12 m wide, 3 m high: point-sampled pillars (0.5 m radius
/// cylinder surfaces) every 2 m in x on rows y = 1, 6 and 11, and a zig-zag path between the
/// rows. The cloud has `points` points in all.
struct Hall {
  World world;
  TaughtPath path;
};

Hall scannedHall(double length, std::size_t points) {
  Hall hall;
  hall.world.bounds_min = {0.0, 0.0, 0.0};
  hall.world.bounds_max = {length, 12.0, 3.0};
  std::vector<Eigen::Vector2d> centers;
  for (double x = 1.0; x < length; x += 2.0) {
    for (double y : {1.0, 6.0, 11.0}) centers.emplace_back(x, y);
  }
  std::uint64_t state = 12345;
  hall.world.points.reserve(points);
  while (hall.world.points.size() < points) {
    const Eigen::Vector2d& c = centers[hall.world.points.size() % centers.size()];
    const double angle = 2.0 * 3.14159265358979323846 * unit(state);
    hall.world.points.emplace_back(c.x() + 0.5 * std::cos(angle), c.y() + 0.5 * std::sin(angle),
                                   3.0 * unit(state));
  }
  // Lanes at y = 3.5 and 8.5 between the rows, crossing from one to the other through the gaps
  // between pillars at x = 4 k (1 m wide, 0.6 m after inflation).
  hall.path.waypoints.emplace_back(0.8, 3.5, 1.5);
  bool upper = false;
  for (double x = 4.0; x < length - 1.0; x += 4.0) {
    hall.path.waypoints.emplace_back(x, upper ? 8.5 : 3.5, 1.5);
    hall.path.waypoints.emplace_back(x, upper ? 3.5 : 8.5, 1.5);
    upper = !upper;
  }
  hall.path.waypoints.emplace_back(length - 0.8, upper ? 8.5 : 3.5, 1.5);
  return hall;
}

/// Corridor only (inflation grid built inside the timing, as planTrack does). Args: hall length
/// (m), points.
void BM_BoxCorridorPointCloud(benchmark::State& state) {
  const Hall hall =
      scannedHall(static_cast<double>(state.range(0)), static_cast<std::size_t>(state.range(1)));
  const TaughtPolyline path(hall.path);
  std::size_t polyhedra = 0;
  for (auto _ : state) {
    const InflatedObstacles obstacles(hall.world, 0.2);
    const PathCorridor corridor = buildPathCorridor(obstacles, path, {});
    polyhedra = corridor.corridor.size();
    benchmark::DoNotOptimize(polyhedra);
  }
  state.counters["polyhedra"] = static_cast<double>(polyhedra);
  state.counters["path_m"] = path.length();
}
BENCHMARK(BM_BoxCorridorPointCloud)
    ->Args({40, 100000})
    ->Args({40, 25000})
    ->Args({40, 400000})
    ->Args({20, 100000})
    ->Args({80, 100000})
    ->Unit(benchmark::kMillisecond);

/// The same with general polyhedra (CorridorKind::polyhedron). Args: hall length, points.
void BM_PolyhedronCorridorPointCloud(benchmark::State& state) {
  const Hall hall =
      scannedHall(static_cast<double>(state.range(0)), static_cast<std::size_t>(state.range(1)));
  const TaughtPolyline path(hall.path);
  PathCorridorSettings settings;
  settings.kind = CorridorKind::polyhedron;
  std::size_t polyhedra = 0;
  for (auto _ : state) {
    const InflatedObstacles obstacles(hall.world, 0.2);
    const PathCorridor corridor = buildPathCorridor(obstacles, path, settings);
    polyhedra = corridor.corridor.size();
    benchmark::DoNotOptimize(polyhedra);
  }
  state.counters["polyhedra"] = static_cast<double>(polyhedra);
  state.counters["path_m"] = path.length();
}
BENCHMARK(BM_PolyhedronCorridorPointCloud)
    ->Args({80, 100000})
    ->Args({80, 25000})
    ->Unit(benchmark::kMillisecond);

/// The point grid alone (part of the above).
void BM_InflationGrid(benchmark::State& state) {
  const Hall hall = scannedHall(40.0, static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    const InflatedObstacles obstacles(hall.world, 0.2);
    benchmark::DoNotOptimize(&obstacles);
  }
}
BENCHMARK(BM_InflationGrid)->Arg(100000)->Unit(benchmark::kMillisecond);

/// planTrack end to end (corridor + time-refined reference) on random tracks; the world is
/// generated outside the timing. Arg: seed.
void planRandom(benchmark::State& state, WorldKind kind) {
  const RandomWorld random = randomWorld(static_cast<std::uint64_t>(state.range(0)), kind);
  double duration = 0.0;
  std::size_t polyhedra = 0;
  for (auto _ : state) {
    const PlannedTrack track = planTrack(random.world, random.path, {});
    duration = track.reference.duration();
    polyhedra = track.corridor.size();
    benchmark::DoNotOptimize(duration);
  }
  state.counters["track_s"] = duration;
  state.counters["polyhedra"] = static_cast<double>(polyhedra);
}
void BM_PlanTrackRoom(benchmark::State& state) { planRandom(state, WorldKind::room); }
void BM_PlanTrackForest(benchmark::State& state) { planRandom(state, WorldKind::forest); }
void BM_PlanTrackLap(benchmark::State& state) { planRandom(state, WorldKind::lap); }
// Seed 6 is the default scenario `room` (src/scenario/builtin_scenarios.cpp, kRoomSeed).
BENCHMARK(BM_PlanTrackRoom)->Arg(6)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanTrackForest)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanTrackLap)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
