// One CMPCC controller step in the local corridor mode (corridor_source local: the seed, the
// cutter's update, the local tubes, the QP build and the solve) over a closed-loop lap of the
// built-in figure-eight in a seeded cloud of `points` surface points of boxes and vertical
// cylinders placed around the track (none within 0.8 m of the reference, so the lap is
// undisturbed). As bench/controller_step.cpp: the states of a perfect-tracking lap are recorded
// once, then replayed into a fresh controller. Counters: the cutter's share of the step (the
// seed and LocalCorridorCutter::update, StepProfile::local_corridor_us), the tubes', the
// solver's iterations, fallbacks.

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "cmpcc/mpc/controller.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"

namespace {

struct RecordedStep {
  double time;
  cmpcc::StateEstimate estimate;
};

std::vector<Eigen::Vector3d> clutterAround(const cmpcc::Trajectory& reference, int count) {
  std::vector<Eigen::Vector3d> track;
  Eigen::Vector3d lower = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d upper = -lower;
  for (double t = reference.startTime(); t <= reference.endTime(); t += 0.05) {
    track.push_back(reference.position(t));
    lower = lower.cwiseMin(track.back());
    upper = upper.cwiseMax(track.back());
  }
  lower -= Eigen::Vector3d(3.0, 3.0, 1.0);
  upper += Eigen::Vector3d(3.0, 3.0, 1.0);
  struct Shape {
    bool box;
    Eigen::Vector3d center, half;
  };
  std::mt19937 random(2026);
  std::uniform_real_distribution<double> x(lower.x(), upper.x()), y(lower.y(), upper.y()),
      z(lower.z(), upper.z()), size(0.2, 1.0), unit(0.0, 1.0), side(-1.0, 1.0);
  std::vector<Shape> shapes;
  std::vector<double> areas;
  double area = 0.0;
  for (int tries = 0; shapes.size() < 120 && tries < 100000; ++tries) {
    Shape shape{unit(random) < 0.5, Eigen::Vector3d(x(random), y(random), z(random)),
                Eigen::Vector3d(size(random), size(random), size(random))};
    if (!shape.box) shape.half = Eigen::Vector3d(0.5 * shape.half(0), 0.5 * shape.half(0), 1.5);
    bool clear = true;
    for (const Eigen::Vector3d& p : track) {
      // Conservative: the shape's bounding sphere.
      clear = clear && (p - shape.center).norm() > shape.half.norm() + 0.8;
    }
    if (!clear) continue;
    const Eigen::Vector3d& h = shape.half;
    const double shape_area = shape.box ? 8.0 * (h(0) * h(1) + h(1) * h(2) + h(0) * h(2))
                                        : 2.0 * M_PI * h(0) * 2.0 * h(2);
    shapes.push_back(shape);
    areas.push_back(shape_area);
    area += shape_area;
  }
  std::vector<Eigen::Vector3d> points;
  points.reserve(static_cast<std::size_t>(count) + shapes.size());
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    const Shape& shape = shapes[s];
    const Eigen::Vector3d& h = shape.half;
    const int n = static_cast<int>(std::lround(count * areas[s] / area));
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d p;
      if (shape.box) {
        p = Eigen::Vector3d(side(random), side(random), side(random));
        const int axis = static_cast<int>(unit(random) * 3.0) % 3;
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
  return points;
}

void BM_ControllerLocalStep(benchmark::State& state) {
  const cmpcc::Trajectory reference = cmpcc::scenario::figureEightReference();
  const cmpcc::Corridor corridor = cmpcc::scenario::figureEightCorridor();
  const std::vector<Eigen::Vector3d> cloud =
      clutterAround(reference, static_cast<int>(state.range(0)));
  cmpcc::ControllerSettings settings;
  settings.mpc.horizon = static_cast<int>(state.range(1));
  settings.corridor_source = static_cast<int>(cmpcc::CorridorSource::local);

  std::vector<RecordedStep> lap;
  {
    const int count = static_cast<int>(reference.duration() / settings.mpc.dt);
    cmpcc::StateEstimate estimate{reference.position(0.0), reference.velocity(0.0)};
    cmpcc::CmpccController controller(reference, corridor, settings);
    controller.setPointCloud(cloud, 0.0);
    for (int step = 0; step < count; ++step) {
      const double time = step * settings.mpc.dt;
      lap.push_back({time, estimate});
      const cmpcc::PlanSample next = controller.step(time, estimate).sample(time + settings.mpc.dt);
      estimate = {next.position, next.velocity};
    }
  }
  cmpcc::CmpccController controller(reference, corridor, settings);
  controller.setPointCloud(cloud, 0.0);
  cmpcc::StepProfile profile;
  controller.setProfile(&profile);
  std::size_t index = 0;
  double iterations = 0.0, cut_us = 0.0, tubes_us = 0.0, solve_us = 0.0, detoured = 0.0;
  for (auto _ : state) {
    if (index == lap.size()) {
      state.PauseTiming();
      controller.reset();
      index = 0;
      state.ResumeTiming();
    }
    const cmpcc::TrajectoryPlan& plan = controller.step(lap[index].time, lap[index].estimate);
    benchmark::DoNotOptimize(plan.state(1)(0));
    iterations += controller.lastStep().solver.iterations;
    cut_us += profile.local_corridor_us;
    tubes_us += profile.tubes_us;
    solve_us += profile.solve_us;
    detoured += controller.lastStep().local.status == cmpcc::local::LocalCorridorStatus::ok ? 0 : 1;
    ++index;
  }
  using Counter = benchmark::Counter;
  state.counters["iterations"] = Counter(iterations, Counter::kAvgIterations);
  state.counters["cut_us"] = Counter(cut_us, Counter::kAvgIterations);
  state.counters["tubes_us"] = Counter(tubes_us, Counter::kAvgIterations);
  state.counters["solve_us"] = Counter(solve_us, Counter::kAvgIterations);
  state.counters["not_free"] = Counter(detoured, Counter::kAvgIterations);
  state.counters["fallbacks"] = static_cast<double>(controller.statistics().fallbacks);
}

BENCHMARK(BM_ControllerLocalStep)
    ->ArgNames({"points", "stages"})
    ->Args({100000, 20})
    ->Args({10000, 20})
    ->Args({100000, 40})
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(400);

}  // namespace
