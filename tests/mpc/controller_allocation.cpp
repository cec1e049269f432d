// The controller's per-step path does not touch the heap after set-up: global operator new is
// replaced by a counting one, and steps after the first few must not call it.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <functional>
#include <limits>
#include <new>
#include <vector>

#include "cmpcc/mpc/controller.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load()) ++g_allocations;
  if (void* pointer = std::malloc(size == 0 ? 1 : size)) return pointer;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* pointer) noexcept { std::free(pointer); }
void operator delete[](void* pointer) noexcept { std::free(pointer); }
void operator delete(void* pointer, std::size_t) noexcept { std::free(pointer); }
void operator delete[](void* pointer, std::size_t) noexcept { std::free(pointer); }

namespace cmpcc {
namespace {

long allocationsDuring(const std::function<void()>& work) {
  g_allocations = 0;
  g_counting = true;
  work();
  g_counting = false;
  return g_allocations.load();
}

TEST(ControllerAllocation, CountingOperatorNewSeesAllocations) {
  // The counter itself works: a vector allocates.
  const long count = allocationsDuring([] {
    std::vector<double> values(100, 1.0);
    ASSERT_EQ(values.size(), 100u);
  });
  EXPECT_GE(count, 1);
}

TEST(ControllerAllocation, StepsAfterSetUpDoNotAllocate) {
  const Trajectory reference = scenario::figureEightReference();
  const Corridor corridor = scenario::figureEightCorridor();
  CmpccController controller(reference, corridor);
  const double dt = controller.settings().mpc.dt;
  StateEstimate estimate{reference.position(0.0), Eigen::Vector3d::Zero()};
  double time = 0.0;
  const auto fly = [&](int steps) {
    for (int step = 0; step < steps; ++step) {
      const TrajectoryPlan& plan = controller.step(time, estimate);
      time += dt;
      const PlanSample next = plan.sample(time);
      estimate = {next.position, next.velocity};
    }
  };
  fly(5);
  EXPECT_EQ(allocationsDuring([&] { fly(200); }), 0);
  // Failure paths too: a non-finite estimate, then a reset.
  EXPECT_EQ(allocationsDuring([&] {
              StateEstimate broken = estimate;
              broken.position.x() = std::numeric_limits<double>::quiet_NaN();
              controller.step(time, broken);
              controller.reset();
              fly(3);
            }),
            0);
}

}  // namespace
}  // namespace cmpcc
