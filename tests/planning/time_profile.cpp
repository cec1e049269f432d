// The separate time profile (piecewise-constant d2s/dt2 along the reference's path): limits at
// the grid nodes, rest to rest or periodic, and at least as fast as the reference's own timing
// (which is feasible for the same limits, so a time-optimal profile cannot be slower).

#include <gtest/gtest.h>

#include "cmpcc/planning/global_planner.hpp"
#include "cmpcc/planning/random_world.hpp"

namespace cmpcc::planning {
namespace {

void expectProfileValid(const PlannedTrack& track, const PlannerSettings& settings,
                        const std::string& name) {
  ASSERT_TRUE(track.time_profile.has_value()) << name;
  const TimeProfile& profile = *track.time_profile;
  const Trajectory& reference = track.reference;
  ASSERT_EQ(profile.time.size(), profile.parameter.size());
  ASSERT_EQ(profile.acceleration.size() + 1, profile.time.size());
  EXPECT_DOUBLE_EQ(profile.parameter.front(), reference.startTime());
  EXPECT_NEAR(profile.parameter.back(), reference.endTime(), 1e-9);
  double worst_speed = 0.0, worst_acceleration = 0.0;
  for (std::size_t k = 0; k + 1 < profile.time.size(); ++k) {
    EXPECT_GT(profile.time[k + 1], profile.time[k]) << name << " node " << k;
    EXPECT_GE(profile.rate[k], 0.0) << name;
    const TrajectorySample sample = reference.evaluate(profile.parameter[k]);
    const double rate = profile.rate[k];
    worst_speed = std::max(worst_speed, (sample.velocity * rate).cwiseAbs().maxCoeff());
    // The acceleration limit is enforced at both nodes of each cell; checked here at its start.
    const Eigen::Vector3d acceleration =
        sample.acceleration * rate * rate + sample.velocity * profile.acceleration[k];
    worst_acceleration = std::max(worst_acceleration, acceleration.cwiseAbs().maxCoeff());
  }
  // Bisections on x = rate^2 to 2^-60 relative: rounding only.
  EXPECT_LE(worst_speed, settings.max_speed * (1.0 + 1e-9)) << name;
  EXPECT_LE(worst_acceleration, settings.max_acceleration * (1.0 + 1e-6)) << name;
  // Not slower than the reference's own timing (feasible for the same limits), up to the grid.
  EXPECT_LE(profile.duration(), reference.duration() * 1.01) << name;
  if (reference.isClosed()) {
    EXPECT_NEAR(profile.rate.front(), profile.rate.back(), 1e-12) << name;
    EXPECT_GT(profile.rate.front(), 0.0) << name;
  } else {
    EXPECT_EQ(profile.rate.front(), 0.0) << name;
    EXPECT_EQ(profile.rate.back(), 0.0) << name;
  }
}

TEST(TimeProfile, RandomTracksWithinLimits) {
  PlannerSettings settings;
  settings.separate_time_profile = true;
  for (WorldKind kind : {WorldKind::room, WorldKind::lap}) {
    const RandomWorld random = randomWorld(2, kind);
    const PlannedTrack track = planTrack(random.world, random.path, settings);
    expectProfileValid(track, settings, toString(kind));
  }
}

TEST(TimeProfile, OffByDefault) {
  const RandomWorld random = randomWorld(1, WorldKind::window);
  EXPECT_FALSE(planTrack(random.world, random.path, {}).time_profile.has_value());
}

TEST(TimeProfile, SettingsNameTheField) {
  TimeProfileSettings settings;
  settings.parameter_step = 0.0;
  try {
    settings.validate();
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("TimeProfileSettings.parameter_step = 0"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace cmpcc::planning
