// Wall time of simulated flight through the full closed loop below the trajectory controller
// (SO(3) controller, RK4 rigid body, disturbances, odometry) at the default 1 kHz.
#include <benchmark/benchmark.h>

#include <cmath>

#include "cmpcc/sim/simulator.hpp"

namespace {

using cmpcc::sim::PositionCommand;
using cmpcc::sim::Simulator;
using cmpcc::sim::SimulatorSettings;

SimulatorSettings disturbed() {
  SimulatorSettings settings;
  settings.odometry.position_noise_std = 0.01;
  settings.odometry.velocity_noise_std = 0.02;
  settings.odometry.delay = 0.01;
  settings.disturbances.gusts.push_back({1.0, 0.5});
  settings.disturbances.constant_wind = Eigen::Vector3d(2.0, 0.0, 0.0);
  cmpcc::sim::Region region;
  region.box_min = Eigen::Vector3d(-1.0, -1.0, 0.0);
  region.box_max = Eigen::Vector3d(1.0, 1.0, 3.0);
  settings.disturbances.fans.push_back({region, Eigen::Vector3d(0.0, 3.0, 0.0)});
  return settings;
}

// One iteration = 1 s of flight (1000 steps) on a 2 m circle at 2 m/s, command updated at 100 Hz
// as the authors' command timer does.
void flySecond(benchmark::State& state, const SimulatorSettings& settings) {
  Simulator sim(settings, Eigen::Vector3d(2.0, 0.0, 1.0));
  PositionCommand command;
  for (auto _ : state) {
    for (int i = 0; i < 1000; ++i) {
      if (i % 10 == 0) {
        const double t = sim.time();
        command.position = Eigen::Vector3d(2.0 * std::cos(t), 2.0 * std::sin(t), 1.0);
        command.velocity = Eigen::Vector3d(-2.0 * std::sin(t), 2.0 * std::cos(t), 0.0);
        command.acceleration = -Eigen::Vector3d(command.position.x(), command.position.y(), 0.0);
        sim.setCommand(command);
      }
      sim.step();
    }
    benchmark::DoNotOptimize(sim.state().position.data());
  }
  // Simulated seconds per wall second.
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_SimulatedSecond(benchmark::State& state) { flySecond(state, SimulatorSettings()); }
void BM_SimulatedSecondDisturbed(benchmark::State& state) { flySecond(state, disturbed()); }

}  // namespace

BENCHMARK(BM_SimulatedSecond)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimulatedSecondDisturbed)->Unit(benchmark::kMicrosecond);
