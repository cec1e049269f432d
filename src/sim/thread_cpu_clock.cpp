#include "cmpcc/sim/thread_cpu_clock.hpp"

#include <ctime>
#include <limits>

namespace cmpcc::sim {

double threadCpuTimeUs() {
  timespec now{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now) != 0) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return 1e6 * static_cast<double>(now.tv_sec) + 1e-3 * static_cast<double>(now.tv_nsec);
}

}  // namespace cmpcc::sim
