// IPM solve time over a fixed, seeded set of CMPCC-shaped QPs (nx = 12, nu = 4, 8 soft tube
// rows per stage, boxes on v, a, t, vt, at and the jerks), N = 10 ... 160.
// Counters: iterations per solve. `Warm` solves a sequence of related QPs (the reference moves
// along its tangent) warm-started from the previous solution shifted one stage.
// ALGLIB's time on the same QPs is measured when built with -DCMPCC_BENCH_WITH_ALGLIB and
// linked with -lalglib (the CMake bench targets do not link ALGLIB), see docs/solver.md.

#include <benchmark/benchmark.h>

#include <vector>

#include "../tests/qp/qp_test_utils.hpp"
#include "cmpcc/qp/ipm_solver.hpp"

namespace {

using namespace cmpcc;

constexpr int kProblems = 16;

std::vector<OcpQp> problemSet(int N) {
  test::Rng rng(1000 + static_cast<std::uint64_t>(N));
  std::vector<OcpQp> set;
  for (int i = 0; i < kProblems; ++i) {
    test::CmpccOptions opt;
    opt.N = N;
    opt.min_rows = opt.max_rows = 8;
    set.push_back(test::randomCmpccQp(rng, opt));
  }
  return set;
}

/// Arg 1: 1 = the integrator-chain path (default settings), 0 = use_integrator_chain off.
void BM_IpmCold(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const std::vector<OcpQp> set = problemSet(N);
  IpmSolver solver(set[0].dims, IpmSettings::speed());
  IpmSettings cold = IpmSettings::speed();
  cold.warm_start = false;
  cold.use_integrator_chain = state.range(1) != 0;
  solver.setSettings(cold);
  OcpQpSolution sol(set[0].dims);
  std::size_t i = 0;
  double iterations = 0.0, solves = 0.0, failures = 0.0;
  for (auto _ : state) {
    const IpmInfo& info = solver.solve(set[i], sol);
    iterations += info.iterations;
    failures += info.status != IpmStatus::solved ? 1.0 : 0.0;
    solves += 1.0;
    i = (i + 1) % set.size();
  }
  state.counters["iterations"] = iterations / solves;
  state.counters["unsolved"] = failures / solves;
}
BENCHMARK(BM_IpmCold)->ArgsProduct({{10, 20, 40, 80, 160}, {1, 0}})->Unit(benchmark::kMicrosecond);

/// A sequence of related QPs: the reference origin moves by 2 cm per cycle (linear cost of every
/// stage changes), constraints stay; warm start from the previous solution (not shifted: the
/// stages of consecutive QPs here are aligned).
void BM_IpmWarm(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const bool warm = state.range(1) != 0;
  std::vector<OcpQp> set = problemSet(N);
  OcpQp qp = set[0];
  const OcpQp base = set[0];
  IpmSettings settings = IpmSettings::speed();
  settings.warm_start = warm;
  IpmSolver solver(qp.dims, settings);
  OcpQpSolution sol(qp.dims);
  solver.solve(qp, sol);
  int cycle = 0;
  double iterations = 0.0, solves = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    ++cycle;
    const double shift = 0.02 * (cycle % 20);
    for (int k = 1; k <= N; ++k) {
      for (int a = 0; a < 3; ++a) qp.q[k](3 * a) = base.q[k](3 * a) - 2.0 * shift;
    }
    state.ResumeTiming();
    const IpmInfo& info = solver.solve(qp, sol);
    iterations += info.iterations;
    solves += 1.0;
  }
  state.counters["iterations"] = iterations / solves;
}
BENCHMARK(BM_IpmWarm)
    ->Args({20, 0})
    ->Args({20, 1})
    ->Args({40, 0})
    ->Args({40, 1})
    ->Unit(benchmark::kMicrosecond);

#ifdef CMPCC_BENCH_WITH_ALGLIB
void BM_Alglib(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const std::vector<OcpQp> set = problemSet(N);
  std::vector<StandardFormQp> forms;
  for (const OcpQp& qp : set) forms.push_back(toStandardForm(qp));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(test::solveWithAlglib(forms[i], 1e-6));
    i = (i + 1) % forms.size();
  }
}
BENCHMARK(BM_Alglib)->Arg(10)->Arg(20)->Arg(40)->Arg(80)->Arg(160)->Unit(benchmark::kMicrosecond);
#endif

}  // namespace
