// The separate time profile (piecewise-constant d2s/dt2 along the reference's path): limits at
// the grid nodes, rest to rest or periodic, and at least as fast as the reference's own timing
// (which is feasible for the same limits, so a time-optimal profile cannot be slower).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "cmpcc/geometry/corridor_validation.hpp"
#include "cmpcc/planning/global_planner.hpp"
#include "cmpcc/planning/random_world.hpp"
#include "cmpcc/planning/retimed_reference.hpp"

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

// The re-timed reference p(t) = r(s(t)) as one trajectory: the profile's duration and ends, the
// exact motion at the sample times, the path between them, C2 at the knots, inside the corridor.
void expectRetimedFollowsProfile(const PlannedTrack& track, const std::string& name) {
  ASSERT_TRUE(track.time_profile.has_value()) << name;
  const TimeProfile& profile = *track.time_profile;
  const double step = 0.01;
  const Trajectory retimed = retimedReference(track.reference, profile, step);
  EXPECT_EQ(retimed.isClosed(), track.reference.isClosed()) << name;
  EXPECT_DOUBLE_EQ(retimed.startTime(), profile.time.front()) << name;
  EXPECT_NEAR(retimed.endTime(), profile.time.back(), 1e-9) << name;
  const auto exact = [&](double t) {
    double s = 0.0, rate = 0.0, acceleration = 0.0;
    profile.evaluate(t, s, rate, acceleration);
    const TrajectorySample r = track.reference.evaluate(s);
    return TrajectorySample{r.position, r.velocity * rate,
                            r.acceleration * rate * rate + r.velocity * acceleration};
  };
  // At the samples (the breakpoints) the fit interpolates p, v and a: round-off only. One in
  // 25 is checked.
  const std::vector<double>& knots = retimed.breakpoints();
  for (std::size_t i = 0; i + 1 < knots.size(); i += 25) {
    const TrajectorySample want = exact(knots[i]);
    const TrajectorySample got = retimed.evaluate(knots[i]);
    EXPECT_LT((got.position - want.position).norm(), 1e-9) << name << " t " << knots[i];
    EXPECT_LT((got.velocity - want.velocity).norm(), 1e-7) << name << " t " << knots[i];
  }
  // Between the samples (every 1 ms) the fit stays on the path: a quintic Hermite piece matching
  // p, v, a at both ends of h = 10 ms is off by O(J h^2) when the acceleration jumps by J inside
  // it, and the profile's jumps are small per piece (cells of 0.01 s of path time). Measured at
  // most 4.1 um on these tracks; the bound is 5x that (the header's J h^2 / 8 ~ 0.1 mm is the
  // worst case of a jump of 10 m/s^2).
  double worst = 0.0;
  for (double t = retimed.startTime(); t <= retimed.endTime(); t += 1e-3) {
    worst = std::max(worst, (retimed.position(t) - exact(t).position).norm());
  }
  EXPECT_LT(worst, 2e-5) << name;
  std::cout << "[ measured ] " << name << ": fit off the path by at most " << worst << " m\n";
  // C2 across the knots (quintic Hermite pieces meet in p, v, a by construction): the left
  // piece 1 ns before the knot against the right one at it, so the jerk (up to ~1e3 m/s^3
  // where the profile's d2s/dt2 jumps) moves the acceleration by ~1e-6.
  for (std::size_t i = 1; i + 1 < knots.size(); i += 7) {
    const TrajectorySample before = retimed.evaluate(knots[i] - 1e-9);
    const TrajectorySample after = retimed.evaluate(knots[i]);
    EXPECT_LT((before.position - after.position).norm(), 1e-8) << name << " knot " << i;
    EXPECT_LT((before.velocity - after.velocity).norm(), 1e-6) << name << " knot " << i;
    EXPECT_LT((before.acceleration - after.acceleration).norm(), 1e-4) << name << " knot " << i;
  }
  if (!track.reference.isClosed()) {
    EXPECT_LT(retimed.velocity(retimed.startTime()).norm(), 1e-9) << name;
    EXPECT_LT(retimed.velocity(retimed.endTime()).norm(), 1e-9) << name;
  }
  EXPECT_TRUE(validateCorridor(track.corridor, retimed).covered()) << name;
}

TEST(RetimedReference, FollowsTheProfileAlongThePathOpenAndClosed) {
  PlannerSettings settings;
  settings.separate_time_profile = true;
  for (WorldKind kind : {WorldKind::room, WorldKind::lap, WorldKind::window}) {
    const RandomWorld random = randomWorld(3, kind);
    const PlannedTrack track = planTrack(random.world, random.path, settings);
    expectRetimedFollowsProfile(track, toString(kind));
  }
}

TEST(RetimedReference, BadStepsAndEmptyProfilesAreErrors) {
  PlannerSettings settings;
  settings.separate_time_profile = true;
  const RandomWorld random = randomWorld(1, WorldKind::window);
  const PlannedTrack track = planTrack(random.world, random.path, settings);
  for (const double step : {0.0, -0.01, std::nan("")}) {
    EXPECT_THROW(retimedReference(track.reference, *track.time_profile, step),
                 std::invalid_argument);
  }
  EXPECT_THROW(retimedReference(track.reference, TimeProfile{}), std::invalid_argument);
  // A step longer than the profile: one piece, still the profile's two ends.
  const Trajectory one = retimedReference(track.reference, *track.time_profile, 1e3);
  EXPECT_EQ(one.segmentCount(), 1u);
  EXPECT_LT(
      (one.position(one.endTime()) - track.reference.position(track.reference.endTime())).norm(),
      1e-12);
}

}  // namespace
}  // namespace cmpcc::planning
