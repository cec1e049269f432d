// A long flight: 30 minutes of figure-eight laps under gusts. Nothing accumulates: no memory
// growth beyond the flight log's own rows, no allocation at all after the first lap, no fallback,
// and the solver needs as many iterations in the last minute as in the first.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/scenario/scenario_flight.hpp"
#include "cmpcc/sim/flight_metrics.hpp"
#include "cmpcc/sim/flight_run.hpp"
#include "support/allocation_counter.hpp"
#include "support/build_kind.hpp"
#include "support/measured.hpp"

namespace cmpcc::sim {
namespace {

// Resident set size (bytes) from /proc/self/statm (second field, in pages); read into a stack
// buffer so that measuring allocates nothing.
double residentBytes() {
  char text[128] = {};
  const int file = open("/proc/self/statm", O_RDONLY);
  if (file < 0) return -1.0;
  const ssize_t length = read(file, text, sizeof text - 1);
  close(file);
  if (length <= 0) return -1.0;
  long size = 0;
  long resident = 0;
  if (std::sscanf(text, "%ld %ld", &size, &resident) != 2) return -1.0;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

TEST(LongFlight, ThirtyMinutesOfGustyLapsKeepMemoryAndSolverEffortFlat) {
  // Where transparent huge pages are `always`, a heap that grows by a few pages can become
  // resident 2 MiB at a time, far beyond the 32 KiB bound below: this process asks for none
  // (Linux 3.15 and later; a setting of this process alone), so the bound measures the flight's own
  // pages on every machine.
  ASSERT_EQ(prctl(PR_SET_THP_DISABLE, 1, 0, 0, 0), 0);
  ASSERT_EQ(prctl(PR_GET_THP_DISABLE, 0, 0, 0, 0), 1);
  // Sanitizer builds (about 10x slower) fly 2.5 minutes: a first and a last minute apart.
  const double duration = test::kSanitizedBuild ? 150.0 : 1800.0;
  scenario::Scenario scenario = scenario::builtinScenario("figure-eight-calm");
  GustDisturbance gust;
  gust.intensity = 1.5;
  scenario.disturbances.gusts.push_back(gust);
  scenario.disturbances.seed = 3;
  FlightSettings settings = scenario::flightSettings(scenario, ControllerKind::cmpcc);
  settings.duration = duration;
  settings.plan_snapshot_every = 0;  // the log's ticks and timings are its only growing parts

  // Sampled in the progress callback (once per simulated second, before that second's step):
  // after the first lap (20 s) and at the last call.
  const double first_lap = 20.0;
  double start_rss = 0.0;
  double end_rss = 0.0;
  double start_time = 0.0;
  double end_time = 0.0;
  long start_allocations = 0;
  long end_allocations = 0;
  const FlightProgress progress = [&](double time, double) {
    if (start_time == 0.0 && time >= first_lap) {
      start_time = time;
      start_rss = residentBytes();
      start_allocations = gAllocations.load();
    }
    end_time = time;
    end_rss = residentBytes();
    end_allocations = gAllocations.load();
  };
  const FlightLog log = runFlight(scenario.reference, scenario.corridor, settings, progress);
  const FlightMetrics metrics = computeMetrics(log);
  ASSERT_GT(start_time, 0.0);
  EXPECT_NEAR(end_time, duration, 1e-6);

  EXPECT_EQ(metrics.fallbacks, 0);
  EXPECT_EQ(metrics.failed_solves, 0);
  EXPECT_EQ(metrics.corridor_exits, 0);
  CMPCC_EXPECT_MEASURED_GT("long flight: min clearance (m)", metrics.min_clearance_m, 0.1);

  // Every buffer of the flight is sized before it starts (the log's vectors are reserved for the
  // whole duration): nothing is allocated from the first lap to the end.
  EXPECT_EQ(end_allocations - start_allocations, 0);

  // The log's reserved vectors become resident as their rows are written: 100 ticks and 20
  // timings per simulated second; the test subtracts those bytes. What remains is the page
  // rounding at the two vectors' ends (at most 2 x 4 KiB; 1.5 KiB measured) and any other growth:
  // 32 KiB is four times the rounding, and a leak of a single byte per planner step over the
  // 29 minutes (34,800 steps) would exceed it.
  const double log_bytes =
      (end_time - start_time) * (100.0 * sizeof(FlightTick) + 20.0 * sizeof(PlannerTiming));
  const double growth = end_rss - start_rss;
  std::printf("rss %.1f MiB -> %.1f MiB, the log's rows %.1f MiB of it\n", start_rss / 1048576.0,
              end_rss / 1048576.0, log_bytes / 1048576.0);
  if (!test::kSanitizedBuild) {  // the sanitizers' shadow memory and quarantine grow by design
    CMPCC_EXPECT_MEASURED_LT("long flight: rss growth beyond the log (bytes)", growth - log_bytes,
                             32.0 * 1024.0);
  }

  // Iterations: the same in the last minute as in the first (the gusts are stationary and the
  // laps repeat; the re-timing t grows to 1800 s without changing the problem). Measured: mean
  // 3.01 and 3.02, p99 5 and 5. A minute's mean over 1200 steps of about 1 iteration spread
  // varies by about 0.03, a difference of two by 0.04: 0.15 is almost four of those. The p99
  // is an integer: at most one iteration apart.
  ASSERT_TRUE(metrics.has_minutes);
  std::printf(
      "first minute: mean %.3f, p99 %.0f iterations, solve median %.1f us p99 %.1f us max %.1f "
      "us\nlast minute:  mean %.3f, p99 %.0f iterations, solve median %.1f us p99 %.1f us max "
      "%.1f us\n",
      metrics.first_minute_mean_iterations, metrics.first_minute_iterations.p99,
      metrics.first_minute_solve_us.median, metrics.first_minute_solve_us.p99,
      metrics.first_minute_solve_us.max, metrics.last_minute_mean_iterations,
      metrics.last_minute_iterations.p99, metrics.last_minute_solve_us.median,
      metrics.last_minute_solve_us.p99, metrics.last_minute_solve_us.max);
  CMPCC_EXPECT_MEASURED_LT(
      "long flight: |mean iterations last - first minute|",
      std::abs(metrics.last_minute_mean_iterations - metrics.first_minute_mean_iterations), 0.15);
  CMPCC_EXPECT_MEASURED_LT(
      "long flight: |p99 iterations last - first minute|",
      std::abs(metrics.last_minute_iterations.p99 - metrics.first_minute_iterations.p99), 1.5);
}

}  // namespace
}  // namespace cmpcc::sim
