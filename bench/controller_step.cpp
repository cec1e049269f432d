// One CMPCC controller step (projection, tubes, QP construction and solve) over a closed-loop
// run of the built-in figure-eight: the states of a perfect-tracking lap are recorded once, then
// replayed step by step into a fresh controller, so every timed step is a real, warm-started
// step of a lap. Counters: mean solver iterations and fallbacks per step.

#include <benchmark/benchmark.h>

#include <vector>

#include "cmpcc/mpc/controller.hpp"
#include "cmpcc/run/perfect_tracking.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"

namespace {

struct RecordedStep {
  double time;
  cmpcc::StateEstimate estimate;
};

std::vector<RecordedStep> recordLap(const cmpcc::Trajectory& reference,
                                    const cmpcc::Corridor& corridor,
                                    const cmpcc::ControllerSettings& settings) {
  std::vector<RecordedStep> steps;
  const int count = static_cast<int>(reference.duration() / settings.mpc.dt);
  cmpcc::StateEstimate estimate{reference.position(0.0), reference.velocity(0.0)};
  cmpcc::CmpccController controller(reference, corridor, settings);
  for (int step = 0; step < count; ++step) {
    const double time = step * settings.mpc.dt;
    steps.push_back({time, estimate});
    const cmpcc::PlanSample next = controller.step(time, estimate).sample(time + settings.mpc.dt);
    estimate = {next.position, next.velocity};
  }
  return steps;
}

void BM_ControllerStep(benchmark::State& state) {
  const cmpcc::Trajectory reference = cmpcc::scenario::figureEightReference();
  const cmpcc::Corridor corridor = cmpcc::scenario::figureEightCorridor();
  cmpcc::ControllerSettings settings;
  settings.mpc.horizon = static_cast<int>(state.range(0));
  const std::vector<RecordedStep> lap = recordLap(reference, corridor, settings);
  cmpcc::CmpccController controller(reference, corridor, settings);
  std::size_t index = 0;
  double iterations = 0.0;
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
    ++index;
  }
  state.counters["iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
  state.counters["fallbacks"] = static_cast<double>(controller.statistics().fallbacks);
}

BENCHMARK(BM_ControllerStep)
    ->Arg(10)
    ->Arg(20)
    ->Arg(40)
    ->Arg(80)
    ->Arg(160)
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(400);

}  // namespace
