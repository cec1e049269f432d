#include <gtest/gtest.h>

#include <cmath>

#include "cmpcc/mpc/controller.hpp"
#include "cmpcc/mpc/settings_description.hpp"
#include "support/measured.hpp"
#include "test_track.hpp"

namespace cmpcc {
namespace {

using test::corridorClearance;

StateEstimate estimateFrom(const TrajectoryPlan& plan, double time) {
  const PlanSample sample = plan.sample(time);
  return {sample.position, sample.velocity};
}

// Perfect tracking: the next state is the plan's predicted state one step later.
TEST(ControllerClosedLoop, PerfectTrackingFliesTwoLapsInsideTheCorridorAtFullProgress) {
  const Trajectory reference = scenario::figureEightReference();
  const Corridor corridor = scenario::figureEightCorridor();
  CmpccController controller(reference, corridor);
  const double dt = controller.settings().mpc.dt;
  StateEstimate estimate{reference.position(0.0), Eigen::Vector3d::Zero()};
  double time = 0.0;
  double min_clearance = 1e300;
  double max_slack = 0.0;
  double progress_rate_sum = 0.0;
  int second_lap_steps = 0;
  double max_distance = 0.0;
  double squared_distance_sum = 0.0;
  const int steps = static_cast<int>(2.0 * test::kLapTime / dt);
  for (int step = 0; step < steps; ++step) {
    const TrajectoryPlan& plan = controller.step(time, estimate);
    const StepReport& report = controller.lastStep();
    ASSERT_EQ(report.source, PlanSource::solved)
        << "step " << step << ": " << toString(report.failure) << " / "
        << toString(report.solver.status);
    ASSERT_TRUE(plan.isFinite());
    max_slack = std::max(max_slack, report.max_tube_slack);
    min_clearance = std::min(min_clearance, corridorClearance(corridor, estimate.position));
    if (time > test::kLapTime) {
      progress_rate_sum += plan.sample(time).progress_rate;
      ++second_lap_steps;
      max_distance = std::max(max_distance, report.contouring_distance);
      squared_distance_sum += report.contouring_distance * report.contouring_distance;
    }
    time += dt;
    estimate = estimateFrom(plan, time);
  }
  // The hard tube is feasible all along: the exact penalty leaves the slacks at the solver's
  // tolerance (1e-6 relative) only.
  EXPECT_LT(max_slack, 1e-5);
  EXPECT_GT(min_clearance, 0.0);
  // vt <= 1 is the only brake on progress once the lap is under way: its mean is near 1.
  EXPECT_GT(progress_rate_sum / second_lap_steps, 0.95);
  // ~3x the measured 0.56 mm max and 0.36 mm rms (re-measure: run this executable, it prints
  // them); a 100x jerk weight moves the max to ~19 mm (tests/mutation).
  CMPCC_EXPECT_MEASURED_LT("second-lap max contouring distance (m)", max_distance, 1.7e-3);
  CMPCC_EXPECT_MEASURED_LT("second-lap rms contouring distance (m)",
                           std::sqrt(squared_distance_sum / second_lap_steps), 1.1e-3);
  // It completed (almost) two laps of reference time in two laps of flight time.
  EXPECT_GT(controller.lastStep().reference_time, 2.0 * test::kLapTime - 1.0);
  EXPECT_EQ(controller.statistics().fallbacks, 0);
}

// The controller derives the corridor search's wrap-around from its reference into its own state:
// the settings it returns are those it was given, for a closed reference (whose window it wraps)
// and after a new reference, whatever tube.wrap_window said.
TEST(ControllerClosedLoop, SettingsAreWhatItWasGivenForAClosedReference) {
  const Trajectory reference = scenario::figureEightReference();
  ASSERT_TRUE(reference.isClosed());
  const Corridor corridor = scenario::figureEightCorridor();
  for (const bool wrap_window : {false, true}) {
    ControllerSettings given;
    given.tube.wrap_window = wrap_window;
    given.mpc.horizon = 12;
    CmpccController controller(reference, corridor, given);
    const auto expectGiven = [&](const char* when) {
      for (const SettingDescription& setting : controllerSettingsDescription()) {
        EXPECT_EQ(settingValue(controller.settings(), setting), settingValue(given, setting))
            << setting.key << " " << when << " (given wrap_window " << wrap_window << ")";
      }
    };
    expectGiven("after construction");
    StateEstimate estimate{reference.position(0.0), reference.velocity(0.0)};
    controller.step(0.0, estimate);
    expectGiven("after a step");
    controller.replaceReference(reference);
    expectGiven("after replaceReference");
  }
}

}  // namespace
}  // namespace cmpcc
