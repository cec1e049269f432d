// Wall time of a whole closed-loop flight: 60 s (three laps) of the default scenario with CMPCC
// planning at 20 Hz (tube, QP, solve) over the 1 kHz simulator, the log kept as `cmpcc fly` keeps
// it. The goal: under 1 s of wall time, i.e. a real-time factor above 60.
#include <benchmark/benchmark.h>

#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/scenario/scenario_flight.hpp"
#include "cmpcc/sim/flight_run.hpp"

namespace {

using cmpcc::sim::ControllerKind;

void flyMinute(benchmark::State& state, ControllerKind kind) {
  const cmpcc::scenario::Scenario scenario = cmpcc::scenario::builtinScenario("figure-eight");
  cmpcc::sim::FlightSettings settings = cmpcc::scenario::flightSettings(scenario, kind);
  settings.duration = 60.0;
  double simulated = 0.0;
  for (auto _ : state) {
    const cmpcc::sim::FlightLog log =
        cmpcc::sim::runFlight(scenario.reference, scenario.corridor, settings);
    simulated += log.ticks.back().time;
    benchmark::DoNotOptimize(log.ticks.back().position.data());
  }
  // Simulated seconds per wall second.
  state.counters["real_time_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

void BM_CmpccFlight60s(benchmark::State& state) { flyMinute(state, ControllerKind::cmpcc); }
void BM_TrackingFlight60s(benchmark::State& state) { flyMinute(state, ControllerKind::tracking); }

}  // namespace

BENCHMARK(BM_CmpccFlight60s)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TrackingFlight60s)->Unit(benchmark::kMillisecond)->UseRealTime();
