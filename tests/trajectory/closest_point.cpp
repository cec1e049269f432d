#include "cmpcc/trajectory/closest_point.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <stdexcept>

#include "trajectory/test_curves.hpp"

namespace cmpcc {
namespace {

using test::FigureEight;
using test::Hairpin;

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// Difference of two lap times on the circle, in [-lap/2, lap/2).
double lapDifference(double a, double b, double lap) {
  double d = std::fmod(a - b, lap);
  if (d < -0.5 * lap) d += lap;
  if (d >= 0.5 * lap) d -= lap;
  return d;
}

/// Nearest point by brute force: the whole trajectory sampled every `step` seconds.
struct BruteForce {
  double t;
  double distance;
};
BruteForce bruteForce(const Trajectory& trajectory, const Eigen::Vector3d& x, double step) {
  BruteForce best{trajectory.startTime(), INFINITY};
  const int count = static_cast<int>(std::ceil(trajectory.duration() / step));
  for (int i = 0; i <= count; ++i) {
    const double t = std::min(trajectory.startTime() + step * i, trajectory.endTime());
    const double d = (trajectory.position(t) - x).norm();
    if (d < best.distance) best = {t, d};
  }
  return best;
}

/// A unit vector normal to the lap's tangent at t, rotating with `phase`.
Eigen::Vector3d normalAt(const Trajectory& trajectory, double t, double phase) {
  const Eigen::Vector3d tangent = trajectory.velocity(t).normalized();
  Eigen::Vector3d a = tangent.cross(Eigen::Vector3d::UnitZ());
  if (a.norm() < 1e-6) a = tangent.cross(Eigen::Vector3d::UnitX());
  a.normalize();
  const Eigen::Vector3d b = tangent.cross(a);
  return std::cos(phase) * a + std::sin(phase) * b;
}

TEST(ProjectionSettings, DefaultsAreValidAndEachFieldIsChecked) {
  EXPECT_NO_THROW(ProjectionSettings{}.validate());
  auto expectInvalid = [](auto change) {
    ProjectionSettings s;
    change(s);
    EXPECT_THROW(s.validate(), std::invalid_argument);
  };
  expectInvalid([](ProjectionSettings& s) { s.window_half_width = 0.0; });
  expectInvalid([](ProjectionSettings& s) { s.window_half_width = NAN; });
  expectInvalid([](ProjectionSettings& s) { s.window_samples = 2; });
  expectInvalid([](ProjectionSettings& s) { s.time_tolerance = -1e-9; });
  expectInvalid([](ProjectionSettings& s) { s.ridge_tolerance = -0.01; });
  expectInvalid([](ProjectionSettings& s) { s.ridge_tolerance = INFINITY; });
  expectInvalid([](ProjectionSettings& s) { s.max_refinement_iterations = 0; });
  expectInvalid([](ProjectionSettings& s) { s.lost_distance = 0.0; });
  expectInvalid([](ProjectionSettings& s) { s.global_acceptance_ratio = 1.5; });
  expectInvalid([](ProjectionSettings& s) { s.global_sample_spacing = 0.0; });
  expectInvalid([](ProjectionSettings& s) { s.global_samples_per_segment = 0; });
  ProjectionSettings bad;
  bad.window_samples = 1;
  EXPECT_THROW(ClosestPointProjector(test::figureEightTrajectory(), bad), std::invalid_argument);
}

// Off-track positions on the normal plane at t: t is a critical point of the distance and, for
// offsets below the radius of curvature (> 2.5 m on this lap), its local minimum.
// A vehicle that has moved a few centimetres off the start of such a path is ahead of the start,
// yet the start is a local minimum of the distance (the path first moves away from it): the
// forward ridge crossing finds its foot; without it the projection stays at t = 0, and so does
// the controller's progress (found flying from rest on this path).
TEST(ClosestPoint, AFalseMinimumBehindTheVehicleIsCrossedForward) {
  const Trajectory path = test::backingStartTrajectory();
  ASSERT_LT(path.velocity(0.0).x(), -0.05);
  ASSERT_LT(path.position(0.12).x(), -0.004);
  ProjectionSettings off;
  off.ridge_tolerance = 0.0;
  const ClosestPointProjector without(path, off);
  const ClosestPointProjector with(path);
  // Feet within the window (t <= 0.5 s: x <= 0.064 m).
  for (const double x : {0.01, 0.03, 0.055}) {
    const Eigen::Vector3d position(x, 0.0, 1.0);
    const BruteForce truth = bruteForce(path, position, 1e-5);
    const Projection found = with.project(position, 0.0);
    // On the path (distance 0): Newton to 1e-9 s; the brute force's step bounds its t.
    EXPECT_NEAR(found.t, truth.t, 2e-5) << x;
    EXPECT_LT(found.distance, 1e-6) << x;
    EXPECT_EQ(without.project(position, 0.0).t, 0.0) << x;
  }
  // A ridge higher than the tolerance is not crossed: 3 cm behind the start the backing-up
  // stretch is the nearest, and a point 5 cm to the side of t = 0 keeps t = 0 as before.
  const Projection side = with.project(Eigen::Vector3d(0.0, 0.05, 1.0), 0.0);
  EXPECT_NEAR(side.t, 0.0, 1e-9);
}

TEST(ClosestPoint, PointsOffTheLapProjectToTheirFoot) {
  const Trajectory lap = test::figureEightTrajectory();
  const ClosestPointProjector projector(lap);
  std::mt19937_64 rng(5);
  for (int i = 0; i < 300; ++i) {
    const double t = uniform(rng, 0.0, 20.0);
    const double offset = uniform(rng, 0.0, 0.45);
    const Eigen::Vector3d x = lap.position(t) + offset * normalAt(lap, t, uniform(rng, 0, 6.3));
    const double previous = t + uniform(rng, -0.3, 0.3);
    const Projection p = projector.project(x, previous);
    // Newton converges quadratically; 1e-9 s is the stopping step.
    EXPECT_LT(std::abs(lapDifference(p.t, t, 20.0)), 1e-8) << t << " " << offset;
    EXPECT_NEAR(p.distance, offset, 1e-9);
    EXPECT_FALSE(p.used_global_search);
    EXPECT_FALSE(p.at_window_edge);
  }
}

// Against brute force over the whole lap every 1e-4 s. With f = d^2, the nearest sample is
// within step/2 of the minimiser, so the sampled f exceeds the true one by at most
// f''/2 (step/2)^2 with f'' = 2(|p'|^2 + d |p''|) < 8 here (|p'| < 1.8 m/s, |p''| < 0.8 m/s^2),
// i.e. the sampled distance by at most 4 (step/2)^2 / (2 d).
TEST(ClosestPoint, AgreesWithBruteForceSampling) {
  const Trajectory lap = test::figureEightTrajectory();
  const ClosestPointProjector projector(lap);
  std::mt19937_64 rng(9);
  for (int i = 0; i < 60; ++i) {
    const double t = uniform(rng, 0.0, 20.0);
    const Eigen::Vector3d x =
        lap.position(t) +
        Eigen::Vector3d(uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3));
    const BruteForce reference = bruteForce(lap, x, 1e-4);
    if (reference.distance < 0.05) continue;
    const Projection p = projector.project(x, t);
    const double sampling_error = 4.0 * 0.25e-8 / (2.0 * reference.distance);
    EXPECT_LE(p.distance, reference.distance + 1e-12);
    EXPECT_GE(p.distance, reference.distance - sampling_error);
    EXPECT_LT(std::abs(lapDifference(p.t, reference.t, 20.0)), 2e-4);
    const Projection g = projector.projectGlobal(x);
    EXPECT_LE(g.distance, reference.distance + 1e-12);
    EXPECT_LT(std::abs(lapDifference(g.t, reference.t, 20.0)), 2e-4);
  }
}

// The lap crosses itself over (0, 0) at heights 2.0 (t = 0) and 1.0 (t = 10). A drone that
// sags 0.6 m below the upper branch at the crossing is nearer the lower branch (0.4 m), yet it is
// flying the upper one: walking with the previous t, the projection must not jump 10 s.
TEST(ClosestPoint, WalkingThroughTheSelfCrossingKeepsTheBranch) {
  const Trajectory lap = test::figureEightTrajectory();
  const ClosestPointProjector projector(lap);
  double previous = 18.0;
  for (int step = 0; step <= 160; ++step) {
    const double t = 18.0 + 0.05 * step;  // through the seam and the upper crossing, to t = 26
    const Eigen::Vector3d x = lap.position(t) - 0.6 * Eigen::Vector3d::UnitZ();
    const Projection p = projector.project(x, previous);
    // The vertical offset is not on the normal plane (the lap climbs), so the foot is not at t:
    // find it by brute force over this branch only (t +- 1 s, every 1e-4 s).
    double foot = t;
    double best = INFINITY;
    for (int i = -10000; i <= 10000; ++i) {
      const double d = (lap.position(t + 1e-4 * i) - x).norm();
      if (d < best) {
        best = d;
        foot = t + 1e-4 * i;
      }
    }
    ASSERT_LT(std::abs(lapDifference(p.t, foot, 20.0)), 2e-4) << "t " << t << " got " << p.t;
    ASSERT_LE(p.distance, best + 1e-12);
    ASSERT_FALSE(p.used_global_search);
    previous = p.t;
  }
  // The same point without history: the nearest point overall is on the lower branch.
  const Eigen::Vector3d sag = lap.position(0.0) - 0.6 * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(projector.projectGlobal(sag).t, 10.0, 1e-6);
  EXPECT_NEAR(projector.project(sag, 0.0).t, 0.0, 1e-9);
  EXPECT_NEAR(projector.project(sag, 10.0).t, 10.0, 1e-6);
}

// Hairpin: legs 0.3 m apart. The drone is pushed 0.2 m towards the other leg (0.1 m from it)
// along leg A, holds 0.1 m inside the U-turn, and 0.2 m towards leg A along leg B. The window
// is widened to 3 s so the other leg is inside it for most of the walk.
TEST(ClosestPoint, HairpinWalkNeverJumpsToTheOtherLeg) {
  const Trajectory hairpin = Hairpin::trajectory();
  for (double half_width : {0.5, 3.0}) {
    ProjectionSettings settings;
    settings.window_half_width = half_width;
    settings.window_samples = half_width > 1.0 ? 241 : 41;  // the same 0.025 s spacing
    const ClosestPointProjector projector(hairpin, settings);
    double previous = 0.0;
    int steps = 0;
    for (double t = 0.0; t <= Hairpin::kEnd; t += 0.05, ++steps) {
      const Eigen::Vector3d on = hairpin.position(t);
      Eigen::Vector3d x = on;
      double expected_distance;
      if (t < Hairpin::kLeg) {
        x.y() += 0.2;
        expected_distance = 0.2;
      } else if (t <= Hairpin::kLeg + Hairpin::kTurn) {
        x += 0.1 * (Eigen::Vector3d(Hairpin::kLeg, Hairpin::kRadius, 1.0) - on).normalized();
        expected_distance = 0.1;
      } else {
        x.y() -= 0.2;
        expected_distance = 0.2;
      }
      const Projection p = projector.project(x, previous);
      // The U-turn is a quintic fit of the arc, off by < 2e-8 m; the legs are exact lines.
      ASSERT_NEAR(p.t, t, 1e-6) << "half width " << half_width << " t " << t;
      ASSERT_NEAR(p.distance, expected_distance, 1e-7);
      previous = p.t;
    }
    EXPECT_GT(steps, 80);
  }
  // Not vacuous: without history, the nearest point to a displaced leg-A position is on leg B.
  const ClosestPointProjector projector(hairpin);
  const Eigen::Vector3d x(1.0, 0.2, 1.0);
  EXPECT_NEAR(projector.projectGlobal(x).distance, 0.1, 1e-12);
  EXPECT_GT(projector.projectGlobal(x).t, Hairpin::kLeg + Hairpin::kTurn);
}

TEST(ClosestPoint, LostPositionRecoversThroughGlobalSearch) {
  const Trajectory lap = test::figureEightTrajectory();
  const ClosestPointProjector projector(lap);
  // History says t = 5 (near (4, 0, 1.5)); the drone is actually near p(15) = (-4, 0, 1.5).
  const Eigen::Vector3d x = lap.position(15.0) + Eigen::Vector3d(0.0, 0.0, 0.2);
  const Projection window = projector.projectWindow(x, 5.0);
  EXPECT_GT(window.distance, 5.0);
  const Projection p = projector.project(x, 5.0);
  EXPECT_TRUE(p.used_global_search);
  EXPECT_LT(std::abs(p.t - 15.0), 0.05);
  EXPECT_LT(p.distance, 0.2 + 1e-12);
  // Far from everything: the global result is not clearly better, the window result stands.
  const Eigen::Vector3d far(0.0, 0.0, 30.0);
  const Projection stay = projector.project(far, 5.0);
  EXPECT_FALSE(stay.used_global_search);
  EXPECT_EQ(stay.t, projector.projectWindow(far, 5.0).t);
  // No usable history at all.
  EXPECT_TRUE(projector.project(x, std::nan("")).used_global_search);
}

TEST(ClosestPoint, WindowWrapsAcrossTheSeam) {
  const Trajectory lap = test::figureEightTrajectory();
  const ClosestPointProjector projector(lap);
  const Eigen::Vector3d ahead = lap.position(0.3) + 0.1 * normalAt(lap, 0.3, 1.0);
  EXPECT_NEAR(projector.project(ahead, 19.9).t, 0.3, 1e-8);
  EXPECT_NEAR(projector.project(ahead, 39.9).t, 0.3, 1e-8);  // a previous t laps later
  EXPECT_NEAR(projector.project(ahead, -0.1).t, 0.3, 1e-8);
  const Eigen::Vector3d behind = lap.position(19.7) + 0.1 * normalAt(lap, 19.7, 2.0);
  EXPECT_NEAR(projector.project(behind, 0.05).t, 19.7, 1e-8);
  // Walking over the seam, t advances by the step every time.
  double previous = 19.0;
  for (int k = 1; k <= 40; ++k) {
    const double t = 19.0 + 0.05 * k;
    const Projection p = projector.project(lap.position(t), previous);
    EXPECT_NEAR(lapDifference(p.t, previous, 20.0), 0.05, 1e-8);
    EXPECT_GE(p.t, 0.0);
    EXPECT_LT(p.t, 20.0);
    previous = p.t;
  }
}

TEST(ClosestPoint, RunningAheadOfTheWindowIsReportedAndCaughtUp) {
  const Trajectory lap = test::figureEightTrajectory();
  const ClosestPointProjector projector(lap);
  // 1.2 s ahead of the history, but within 1 m: the window result is trusted and sits on the
  // window edge; two more calls catch up.
  const Eigen::Vector3d x = lap.position(6.2);
  Projection p = projector.project(x, 5.0);
  EXPECT_TRUE(p.at_window_edge);
  EXPECT_NEAR(p.t, 5.5, 1e-12);
  p = projector.project(x, p.t);
  EXPECT_TRUE(p.at_window_edge);
  p = projector.project(x, p.t);
  EXPECT_FALSE(p.at_window_edge);
  EXPECT_NEAR(p.t, 6.2, 1e-8);
}

TEST(ClosestPoint, OpenEndsClampWithoutWindowEdge) {
  const Trajectory hairpin = Hairpin::trajectory();
  const ClosestPointProjector projector(hairpin);
  const Projection before = projector.project(Eigen::Vector3d(-1.0, 0.0, 1.0), 0.2);
  EXPECT_EQ(before.t, 0.0);
  EXPECT_NEAR(before.distance, 1.0, 1e-12);
  EXPECT_FALSE(before.at_window_edge);
  const Projection after = projector.project(Eigen::Vector3d(-0.5, 0.3, 1.0), Hairpin::kEnd);
  EXPECT_NEAR(after.t, Hairpin::kEnd, 1e-12);
  EXPECT_FALSE(after.at_window_edge);
}

// A line p(t) = (t, 0, 0) cut into pieces, some of them 1e-7 s long: the projection of
// (s, d, 0) is t = s exactly, whatever piece it lands in.
TEST(ClosestPoint, TinySegmentsAreHandled) {
  std::vector<PolynomialSegment> pieces;
  const std::vector<double> cuts{0.0,        1.0, 1.0 + 1e-7, 1.0 + 2e-7,
                                 1.0 + 3e-7, 2.0, 2.0 + 1e-9, 3.0};
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    PolynomialSegment piece;
    piece.duration = cuts[k + 1] - cuts[k];
    piece.coefficients.resize(3, 2);
    piece.coefficients << cuts[k], 1.0, 0.0, 0.0, 0.0, 0.0;
    pieces.push_back(piece);
  }
  const Trajectory line(0.0, std::move(pieces));
  const ClosestPointProjector projector(line);
  EXPECT_GE(projector.globalSampleCount(), 4u * (cuts.size() - 1));
  for (double s : {0.5, 1.0, 1.0 + 5e-8, 1.0 + 1.5e-7, 1.0 + 2.9e-7, 2.0 + 5e-10, 2.7}) {
    const Eigen::Vector3d x(s, 0.1, -0.05);
    EXPECT_NEAR(projector.project(x, s + 0.2).t, s, 1e-12) << s;
    // Several table candidates may tie in distance to rounding; the distance pins t down only
    // to about sqrt(eps) d / |p'| = 2e-9 s, so the global result is held to that.
    EXPECT_NEAR(projector.projectGlobal(x).t, s, 2e-9) << s;
    EXPECT_NEAR(projector.project(x, s).distance, std::hypot(0.1, 0.05), 1e-15);
  }
}

}  // namespace
}  // namespace cmpcc
