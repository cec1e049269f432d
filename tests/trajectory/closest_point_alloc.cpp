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
#include "trajectory/test_curves.hpp"

namespace {
std::atomic<long> g_allocations{0};

void* counted(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  void* pointer = std::malloc(size == 0 ? 1 : size);
  if (pointer == nullptr) throw std::bad_alloc();
  return pointer;
}
}  // namespace

void* operator new(std::size_t size) { return counted(size); }
void* operator new[](std::size_t size) { return counted(size); }
void operator delete(void* pointer) noexcept { std::free(pointer); }
void operator delete[](void* pointer) noexcept { std::free(pointer); }
void operator delete(void* pointer, std::size_t) noexcept { std::free(pointer); }
void operator delete[](void* pointer, std::size_t) noexcept { std::free(pointer); }

#if defined(__SANITIZE_ADDRESS__)
#define CMPCC_TRAJ_SANITIZED 1
#endif
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CMPCC_TRAJ_SANITIZED 1
#endif
#endif

#if defined(__GLIBC__) && !defined(CMPCC_TRAJ_SANITIZED)
#define CMPCC_TRAJ_COUNTS_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* pointer);

void* malloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(pointer, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  *out = __libc_memalign(alignment, size);
  return *out == nullptr ? 12 : 0;
}
void free(void* pointer) { __libc_free(pointer); }
}
#endif

namespace cmpcc {
namespace {

TEST(ClosestPointAllocation, CounterSeesAllocations) {
  const long before = g_allocations.load();
  auto* boxed = new double(1.0);
  delete boxed;
  EXPECT_GE(g_allocations.load() - before, 1);
#ifdef CMPCC_TRAJ_COUNTS_MALLOC
  const long before_eigen = g_allocations.load();
  {
    Eigen::VectorXd dynamic = Eigen::VectorXd::Ones(64);
    EXPECT_EQ(dynamic.sum(), 64.0);
  }
  EXPECT_GE(g_allocations.load() - before_eigen, 1);
#endif
}

TEST(ClosestPointAllocation, ProjectionsDoNotAllocate) {
  const Trajectory lap = test::figureEightTrajectory();
  const ClosestPointProjector projector(lap);
  const Eigen::Vector3d near = lap.position(3.0) + Eigen::Vector3d(0.1, 0.0, 0.0);
  const Eigen::Vector3d lost = lap.position(13.0);
  double sum = 0.0;
  const long before = g_allocations.load();
  for (int i = 0; i < 100; ++i) {
    sum += projector.project(near, 3.0 + 0.001 * i).t;
    sum += projector.project(lost, 3.0).t;  // distrusted window: runs the global search too
    sum += projector.projectGlobal(near).t;
    sum += lap.evaluate(0.1 * i).position.x();
  }
  const long allocations = g_allocations.load() - before;
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(sum, 0.0);
}

}  // namespace
}  // namespace cmpcc
