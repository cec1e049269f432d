// solve() must not touch the heap once the workspace exists: global operator new/delete are
// replaced by counting versions in this test executable.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "cmpcc/qp/ipm_solver.hpp"
#include "qp_test_utils.hpp"

// GCC flags malloc/free inside replacement operators as mismatched once they are inlined into
// std::allocator; the pairing is correct here (every replaced new uses malloc).
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace cmpcc {
namespace {

/// `must_solve`: the guesses here come from other problems, so only cold starts are required
/// to converge; every run must be allocation-free whatever its status.
void expectNoAllocation(const std::vector<OcpQp>& problems, IpmSettings settings, bool must_solve) {
  IpmSolver solver(problems[0].dims, settings);
  OcpQpSolution sol(problems[0].dims);
  solver.solve(problems[0], sol);  // warm-up
  const long before = g_allocations.load();
  int solved = 0;
  for (int round = 0; round < 3; ++round) {
    for (const OcpQp& qp : problems) {
      sol.shift();
      solved += solver.solve(qp, sol).status == IpmStatus::solved ? 1 : 0;
    }
  }
  const long after = g_allocations.load();
  EXPECT_EQ(after - before, 0);
  if (must_solve) {
    EXPECT_EQ(solved, 3 * static_cast<int>(problems.size()));
  }
}

TEST(IpmAllocation, FixedSizeKernelSolvesWithoutHeap) {
  test::Rng rng(3);
  std::vector<OcpQp> problems;
  for (int i = 0; i < 4; ++i) {
    test::CmpccOptions opt;
    opt.N = 20;
    opt.min_rows = opt.max_rows = 8;
    problems.push_back(test::randomCmpccQp(rng, opt));
  }
  ASSERT_TRUE(IpmWorkspace(problems[0].dims).usesFixedSizeKernel());
  IpmSettings cold = IpmSettings::robust();
  {
    IpmSolver solver(problems[0].dims, cold);
    OcpQpSolution sol(problems[0].dims);
    ASSERT_TRUE(solver.solve(problems[0], sol).structured);  // the integrator-chain path
  }
  expectNoAllocation(problems, cold, true);
  expectNoAllocation(problems, IpmSettings::speed(), false);
  IpmSettings general = cold;
  general.exploit_structure = false;  // the general fixed-size path
  expectNoAllocation(problems, general, true);
}

TEST(IpmAllocation, DynamicKernelSolvesWithoutHeap) {
  test::Rng rng(4);
  std::vector<OcpQp> problems;
  const OcpQp first = test::randomGeneralQp(rng, 12, false);
  problems.push_back(first);
  for (int i = 0; i < 3; ++i) {
    OcpQp next = first;
    for (int k = 0; k <= first.dims.N; ++k) next.q[k] *= 1.0 + 0.1 * i;
    problems.push_back(next);
  }
  ASSERT_FALSE(IpmWorkspace(problems[0].dims).usesFixedSizeKernel());
  expectNoAllocation(problems, IpmSettings::robust(), true);
}

}  // namespace
}  // namespace cmpcc
