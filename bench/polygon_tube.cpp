// Polygon tube timings: one 12-face polyhedron (goal: median under 2 us), a 60-face one, a
// 30-polyhedron corridor with and without the hint, and a corridor of boxes that only touch
// (face-only hand-overs) with and without their bridges.
//
//   bench_polygon_tube --benchmark_repetitions=10 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/geometry/face_handover.hpp"
#include "cmpcc/geometry/polygon_tube.hpp"
#include "cmpcc/geometry/polyhedron.hpp"

namespace {

using cmpcc::buildTube;
using cmpcc::Corridor;
using cmpcc::PolygonTube;
using cmpcc::Polyhedron;

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kSamples = 256;  // power of two: cheap wrap-around

double uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}

Eigen::Vector3d unitVector(std::mt19937_64& rng) {
  const double z = 2.0 * uniform(rng) - 1.0;
  const double phi = 2.0 * kPi * uniform(rng);
  const double r = std::sqrt(1.0 - z * z);
  return Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z);
}

// A rotated regular tetrahedron (inradius 2.5, keeps it bounded) and faces - 4 random planes at
// 0.5..2 m from `centre`.
Polyhedron randomPolyhedron(std::mt19937_64& rng, int faces, const Eigen::Vector3d& centre) {
  Polyhedron::Normals normals(faces, 3);
  Eigen::VectorXd offsets(faces);
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(2.0 * kPi * uniform(rng), unitVector(rng)).toRotationMatrix();
  const Eigen::Vector3d tetra[4] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  for (int k = 0; k < faces; ++k) {
    const Eigen::Vector3d n =
        k < 4 ? Eigen::Vector3d(rotation * tetra[k].normalized()) : unitVector(rng);
    normals.row(k) = n.transpose();
    offsets(k) = (k < 4 ? 2.5 : 0.5 + 1.5 * uniform(rng)) + n.dot(centre);
  }
  return Polyhedron(normals, offsets);
}

void singlePolyhedron(benchmark::State& state) {
  std::mt19937_64 rng(12);
  const int faces = static_cast<int>(state.range(0));
  const Polyhedron polyhedron = randomPolyhedron(rng, faces, Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> tangents;
  for (std::size_t k = 0; k < kSamples; ++k) {
    points.push_back(0.4 * uniform(rng) * unitVector(rng));
    tangents.push_back((0.5 + uniform(rng)) * unitVector(rng));
  }
  PolygonTube tube;
  std::size_t k = 0;
  long rows = 0;
  for (auto _ : state) {
    buildTube(polyhedron, points[k], tangents[k], tube);
    benchmark::DoNotOptimize(tube.area);
    benchmark::DoNotOptimize(tube.C.data());
    benchmark::ClobberMemory();
    rows += tube.rowCount();
    k = (k + 1) & (kSamples - 1);
  }
  state.counters["rows"] =
      benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kAvgIterations);
}
BENCHMARK(singlePolyhedron)->Arg(12)->Arg(60);

// 30 random 12-face polyhedra centred on a wavy line, 1 m apart, so 2-4 overlap at each point.
struct CorridorCase {
  Corridor corridor;
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> tangents;
  std::vector<int> hints;
};

const CorridorCase& corridorCase() {
  static const CorridorCase instance = [] {
    CorridorCase c;
    std::mt19937_64 rng(30);
    std::vector<Polyhedron> polyhedra;
    const auto centre = [](double s) {
      return Eigen::Vector3d(s, std::sin(0.3 * s), 0.5 * std::cos(0.2 * s));
    };
    for (int i = 0; i < 30; ++i) {
      polyhedra.push_back(randomPolyhedron(rng, 12, centre(i)));
    }
    c.corridor = Corridor(polyhedra);
    for (std::size_t k = 0; k < kSamples; ++k) {
      const double s = 29.0 * uniform(rng);
      c.points.push_back(centre(s));
      c.tangents.emplace_back(1.0, 0.3 * std::cos(0.3 * s), -0.1 * std::sin(0.2 * s));
      c.hints.push_back(static_cast<int>(std::lround(s)));
    }
    return c;
  }();
  return instance;
}

void corridorNoHint(benchmark::State& state) {
  const CorridorCase& c = corridorCase();
  PolygonTube tube;
  std::size_t k = 0;
  long ok = 0;
  for (auto _ : state) {
    ok += buildTube(c.corridor, c.points[k], c.tangents[k], tube) == cmpcc::TubeStatus::ok;
    benchmark::DoNotOptimize(tube.area);
    benchmark::ClobberMemory();
    k = (k + 1) & (kSamples - 1);
  }
  state.counters["ok"] =
      benchmark::Counter(static_cast<double>(ok), benchmark::Counter::kAvgIterations);
}
BENCHMARK(corridorNoHint);

void corridorWithHint(benchmark::State& state) {
  const CorridorCase& c = corridorCase();
  PolygonTube tube;
  std::size_t k = 0;
  long ok = 0;
  for (auto _ : state) {
    ok += buildTube(c.corridor, c.points[k], c.tangents[k], tube, cmpcc::TubeSettings(),
                    c.hints[k]) == cmpcc::TubeStatus::ok;
    benchmark::DoNotOptimize(tube.area);
    benchmark::ClobberMemory();
    k = (k + 1) & (kSamples - 1);
  }
  state.counters["ok"] =
      benchmark::Counter(static_cast<double>(ok), benchmark::Counter::kAvgIterations);
}
BENCHMARK(corridorWithHint);

// One controller step: N = 20 stages along the horizon, each with the previous stage's index
// as hint, as the MPC does every 50 ms.
void horizonOf20WithHints(benchmark::State& state) {
  const CorridorCase& c = corridorCase();
  PolygonTube tubes[20];
  std::size_t k = 0;
  for (auto _ : state) {
    int hint = c.hints[k];
    const double s0 = c.points[k].x();
    for (int stage = 0; stage < 20; ++stage) {
      const double s = s0 + 0.05 * stage > 29.0 ? 29.0 : s0 + 0.05 * stage;
      const Eigen::Vector3d p(s, std::sin(0.3 * s), 0.5 * std::cos(0.2 * s));
      const Eigen::Vector3d tau(1.0, 0.3 * std::cos(0.3 * s), -0.1 * std::sin(0.2 * s));
      buildTube(c.corridor, p, tau, tubes[stage], cmpcc::TubeSettings(), hint);
      hint = tubes[stage].polyhedron;
    }
    benchmark::DoNotOptimize(tubes[19].area);
    benchmark::ClobberMemory();
    k = (k + 1) & (kSamples - 1);
  }
}
BENCHMARK(horizonOf20WithHints);

// 30 boxes 1 m long meeting face to face on x = 0, 1, ..., 30, each 0.25 m higher in y than
// the one before (shared faces 0.55 m wide), and the horizon's 20 stages along a line rising
// through them: every stage near a shared plane also slices a bridge.
struct TouchingCase {
  Corridor corridor;
  cmpcc::FaceHandovers handovers;
};

const TouchingCase& touchingCase() {
  static const TouchingCase c = [] {
    std::vector<Polyhedron> boxes;
    for (int i = 0; i < 30; ++i) {
      Polyhedron::Normals normals(6, 3);
      normals << -1, 0, 0, 1, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, -1, 0, 0, 1;
      Eigen::VectorXd offsets(6);
      offsets << -i, i + 1.0, 0.4 - 0.25 * i, 0.4 + 0.25 * i, 0.5, 0.5;
      boxes.emplace_back(normals, offsets);
    }
    TouchingCase made{Corridor(boxes), {}};
    made.handovers = cmpcc::findFaceHandovers(made.corridor);
    return made;
  }();
  return c;
}

void touchingHorizonOf20(benchmark::State& state) {
  const TouchingCase& c = touchingCase();
  const bool bridges = state.range(0) != 0;
  cmpcc::TubeSettings settings;
  settings.face_handovers = bridges;
  PolygonTube tubes[20];
  std::size_t k = 0;
  long bridged = 0;
  for (auto _ : state) {
    int hint = static_cast<int>(k % 25);
    for (int stage = 0; stage < 20; ++stage) {
      const double s = static_cast<double>(k % 25) + 0.05 * stage + 0.013 * (k % 7);
      const Eigen::Vector3d p(s, 0.25 * s - 0.05, 0.1);
      const Eigen::Vector3d tau(1.0, 0.25, 0.0);
      buildTube(c.corridor, c.handovers, p, tau, tubes[stage], settings, hint, 0.05);
      hint = tubes[stage].polyhedron;
      bridged += tubes[stage].handover >= 0;
    }
    benchmark::DoNotOptimize(tubes[19].area);
    benchmark::ClobberMemory();
    k = (k + 1) & (kSamples - 1);
  }
  state.counters["bridged_stages"] =
      benchmark::Counter(static_cast<double>(bridged), benchmark::Counter::kAvgIterations);
}
BENCHMARK(touchingHorizonOf20)->Arg(0)->Arg(1);

}  // namespace
