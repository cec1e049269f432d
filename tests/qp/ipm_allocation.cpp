// solve() must not touch the heap once the workspace exists. support/allocation_counter.hpp
// counts operator new and, on glibc without sanitizers, malloc itself: Eigen's dynamic-size
// temporaries allocate through malloc, so counting operator new alone does not see them.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <vector>

#include "cmpcc/qp/ipm_solver.hpp"
#include "qp_test_utils.hpp"
#include "support/allocation_counter.hpp"

namespace cmpcc {
namespace {

TEST(IpmAllocation, TheCounterSeesVectorsAndEigenBuffers) {
  long before = test::allocationCount();
  {
    std::vector<double> values(100, 1.0);
    ASSERT_EQ(values.size(), 100u);
  }
  EXPECT_GE(test::allocationCount() - before, 1);
  if (!test::countsMalloc()) GTEST_SKIP() << "malloc is not interposed here (sanitizer build)";
  // The kind of temporary the dynamic-size kernel must not create: a matrix-vector product.
  const Eigen::MatrixXd matrix = Eigen::MatrixXd::Identity(12, 12);
  const Eigen::VectorXd vector = Eigen::VectorXd::Ones(12);
  before = test::allocationCount();
  const double quadratic = vector.dot(matrix * vector);
  EXPECT_GE(test::allocationCount() - before, 1);
  EXPECT_DOUBLE_EQ(quadratic, 12.0);
}

/// `must_solve`: the guesses here come from other problems, so only cold starts are required
/// to converge; every run must be allocation-free whatever its status.
void expectNoAllocation(const std::vector<OcpQp>& problems, IpmSettings settings, bool must_solve) {
  IpmSolver solver(problems[0].dims, settings);
  OcpQpSolution sol(problems[0].dims);
  solver.solve(problems[0], sol);  // warm-up
  const long before = test::allocationCount();
  int solved = 0;
  for (int round = 0; round < 3; ++round) {
    for (const OcpQp& qp : problems) {
      sol.shift();
      solved += solver.solve(qp, sol).status == IpmStatus::solved ? 1 : 0;
    }
  }
  const long after = test::allocationCount();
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
    ASSERT_TRUE(solver.solve(problems[0], sol).integrator_chain);  // the integrator-chain path
  }
  expectNoAllocation(problems, cold, true);
  expectNoAllocation(problems, IpmSettings::speed(), false);
  IpmSettings general = cold;
  general.use_integrator_chain = false;  // the general fixed-size path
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
