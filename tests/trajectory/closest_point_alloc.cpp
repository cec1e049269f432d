// Closest-point projection: no heap allocation in project() and projectGlobal().
//
// The global operator new/delete are replaced by counting versions; on glibc without sanitizers
// malloc and friends are interposed as well, because Eigen's dynamic matrices allocate through
// malloc rather than operator new.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>
#include <cstdlib>
#include <new>

#include "cmpcc/trajectory/closest_point.hpp"
#include "support/allocation_counter.hpp"
#include "trajectory/test_curves.hpp"

namespace cmpcc {
namespace {

TEST(ClosestPointAllocation, CounterSeesAllocations) {
  const long before = test::allocationCount();
  auto* boxed = new double(1.0);
  delete boxed;
  EXPECT_GE(test::allocationCount() - before, 1);
#ifdef CMPCC_TEST_COUNTS_MALLOC
  const long before_eigen = test::allocationCount();
  {
    Eigen::VectorXd dynamic = Eigen::VectorXd::Ones(64);
    EXPECT_EQ(dynamic.sum(), 64.0);
  }
  EXPECT_GE(test::allocationCount() - before_eigen, 1);
#endif
}

TEST(ClosestPointAllocation, ProjectionsDoNotAllocate) {
  const Trajectory lap = test::figureEightTrajectory();
  const ClosestPointProjector projector(lap);
  const Eigen::Vector3d near = lap.position(3.0) + Eigen::Vector3d(0.1, 0.0, 0.0);
  const Eigen::Vector3d lost = lap.position(13.0);
  double sum = 0.0;
  const long before = test::allocationCount();
  for (int i = 0; i < 100; ++i) {
    sum += projector.project(near, 3.0 + 0.001 * i).t;
    sum += projector.project(lost, 3.0).t;  // distrusted window: runs the global search too
    sum += projector.projectGlobal(near).t;
    sum += lap.evaluate(0.1 * i).position.x();
  }
  const long allocations = test::allocationCount() - before;
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(sum, 0.0);
}

}  // namespace
}  // namespace cmpcc
