#include "cmpcc/geometry/corridor_validation.hpp"

#include <gtest/gtest.h>

#include "cmpcc/geometry/corridor_builder.hpp"
#include "cmpcc/geometry/union_clearance.hpp"
#include "geometry/test_shapes.hpp"
#include "geometry/test_trajectories.hpp"

namespace {

using cmpcc::Corridor;
using cmpcc::CorridorValidationSettings;
using cmpcc::Polyhedron;
using cmpcc::Trajectory;
using cmpcc::validateCorridor;
using cmpcc::test::box;

// p(t) = (t, 0, 0) on [0, 10].
Trajectory straightLine() {
  cmpcc::PolynomialSegment segment;
  segment.duration = 10.0;
  segment.coefficients = Eigen::Matrix<double, 3, 2>::Zero();
  segment.coefficients(0, 1) = 1.0;
  return Trajectory(0.0, {segment});
}

TEST(CorridorValidation, StraightLineWithAGap) {
  const Corridor corridor({box({-1, -1, -1}, {4, 1, 1}), box({3.5, -1, -1}, {7, 1, 1}),
                           box({7.5, -1, -1}, {11, 1, 1})});
  CorridorValidationSettings settings;
  settings.sample_step = 0.013;  // no sample lands on a crossing or on the worst point
  const auto result = validateCorridor(corridor, straightLine(), settings);
  ASSERT_EQ(result.coverage.size(), 3u);
  ASSERT_EQ(result.coverage[0].size(), 1u);
  ASSERT_EQ(result.coverage[1].size(), 1u);
  ASSERT_EQ(result.coverage[2].size(), 1u);
  // Ends bisected to 1e-9 s; the 1e-6 m tolerance moves a crossing by 1e-6 s at 1 m/s.
  EXPECT_DOUBLE_EQ(result.coverage[0][0].begin, 0.0);
  EXPECT_NEAR(result.coverage[0][0].end, 4.0 + 1e-6, 2e-9);
  EXPECT_NEAR(result.coverage[1][0].begin, 3.5 - 1e-6, 2e-9);
  EXPECT_NEAR(result.coverage[1][0].end, 7.0 + 1e-6, 2e-9);
  EXPECT_NEAR(result.coverage[2][0].begin, 7.5 - 1e-6, 2e-9);
  EXPECT_DOUBLE_EQ(result.coverage[2][0].end, 10.0);
  ASSERT_EQ(result.gaps.size(), 1u);
  EXPECT_NEAR(result.gaps[0].begin, 7.0 + 1e-6, 2e-9);
  EXPECT_NEAR(result.gaps[0].end, 7.5 - 1e-6, 2e-9);
  EXPECT_FALSE(result.covered());
  ASSERT_EQ(result.non_overlapping.size(), 1u);
  EXPECT_EQ(result.non_overlapping[0].first, 1u);
  EXPECT_EQ(result.non_overlapping[0].second, 2u);
  EXPECT_NEAR(result.non_overlapping[0].intersection_radius, -0.25, 1e-12);
  // Worst point: the middle of the gap, 0.25 m outside both neighbours.
  EXPECT_NEAR(result.min_clearance, -0.25, 1e-9);
  EXPECT_NEAR(result.min_clearance_time, 7.25, 1e-8);
}

TEST(CorridorValidation, ClearanceOfACoveredLineIsTheNarrowestPoint) {
  // The second box is narrow (0.2 m half-height); its overlap with the first is at x in [3, 4].
  const Corridor corridor({box({-1, -1, -1}, {4, 1, 1}), box({3, -1, -0.2}, {11, 1, 0.2})});
  const auto result = validateCorridor(corridor, straightLine());
  EXPECT_TRUE(result.covered());
  EXPECT_TRUE(result.non_overlapping.empty());
  // Box 0 gives min(t + 1, 4 - t, 1), box 1 min(t - 3, 11 - t, 0.2). Their max is >= 1 on
  // [0, 3], >= 0.2 on [3, 3.8] and exactly 0.2 on [3.8, 10].
  EXPECT_NEAR(result.min_clearance, 0.2, 1e-12);
  EXPECT_EQ(result.min_clearance_polyhedron, 1u);
  EXPECT_GE(result.min_clearance_time, 3.8 - 1e-9);
  EXPECT_LE(result.min_clearance_time, 10.0);
}

class CircleCorridor : public ::testing::Test {
 protected:
  static constexpr int kBoxes = 16;
  static constexpr double kPeriod = 8.0;
  // Points at angles (k + 1/2) * 2 pi / 16, so that chord 15 straddles the seam at angle 0.
  static std::vector<Eigen::Vector3d> points() {
    std::vector<Eigen::Vector3d> result;
    for (int k = 0; k < kBoxes; ++k) {
      const double angle = (k + 0.5) * 2.0 * M_PI / kBoxes;
      result.emplace_back(3.0 * std::cos(angle), 3.0 * std::sin(angle), 1.0);
    }
    return result;
  }
  Trajectory lap_ = cmpcc::test::circleLap(3.0, 1.0, kPeriod, 12);
  cmpcc::ChordBoxShape shape_;
};

TEST_F(CircleCorridor, ClosedChainCoversAndEachBoxHoldsOneStretch) {
  const Corridor corridor = cmpcc::corridorAroundPath(points(), shape_, true);
  const auto result = validateCorridor(corridor, lap_);
  EXPECT_TRUE(result.covered());
  EXPECT_TRUE(result.non_overlapping.empty());
  for (int i = 0; i < kBoxes; ++i) {
    ASSERT_EQ(result.coverage[i].size(), 1u) << "box " << i;
    const auto& interval = result.coverage[i][0];
    EXPECT_GE(interval.begin, 0.0);
    EXPECT_LT(interval.begin, kPeriod);
    // Box i holds chord i, from angle (i + 1/2) to (i + 3/2) steps: its stretch contains it.
    const double chord_mid = (i + 1.0) * kPeriod / kBoxes;
    EXPECT_LT(interval.begin, chord_mid);
    EXPECT_GT(interval.end, chord_mid);
  }
  // Chord 15 straddles the seam: its interval runs across the end of the lap.
  EXPECT_GT(result.coverage[15][0].end, kPeriod);
  // The clearance is positive and at most the half-height of the boxes.
  EXPECT_GT(result.min_clearance, 0.0);
  EXPECT_LE(result.min_clearance, shape_.half_height);
}

TEST_F(CircleCorridor, MinimumClearanceMatchesDenseSampling) {
  const Corridor corridor = cmpcc::corridorAroundPath(points(), shape_, true);
  const auto result = validateCorridor(corridor, lap_);
  double brute = std::numeric_limits<double>::infinity();
  double single = std::numeric_limits<double>::infinity();
  const double step = 1e-3;
  for (double t = 0.0; t < kPeriod; t += step) {
    brute = std::min(brute, cmpcc::unionClearance(corridor, lap_.position(t)).clearance);
    double best = -std::numeric_limits<double>::infinity();
    for (const auto& p : corridor.polyhedra())
      best = std::max(best, -p.signedDistance(lap_.position(t)));
    single = std::min(single, best);
  }
  // The reported value is attained at a real time, so it cannot be below the true minimum;
  // dense sampling overestimates the true minimum by at most speed * step / 2 (~1.2e-3 m: the
  // clearance is 1-Lipschitz in the position).
  const double speed = 3.0 * 2.0 * M_PI / kPeriod;
  EXPECT_LE(result.min_clearance, brute + 1e-12);
  EXPECT_GE(result.min_clearance, brute - speed * step / 2.0);
  // The union's clearance is never below the best single box's.
  EXPECT_GE(result.min_clearance, single - speed * step / 2.0);
  EXPECT_TRUE(result.clearance_exact);
  // The minima are sorted, times normalised into the lap.
  ASSERT_FALSE(result.clearance_minima.empty());
  EXPECT_EQ(result.clearance_minima.front().clearance, result.min_clearance);
  for (std::size_t k = 0; k < result.clearance_minima.size(); ++k) {
    EXPECT_GE(result.clearance_minima[k].time, 0.0);
    EXPECT_LT(result.clearance_minima[k].time, kPeriod);
    if (k > 0) {
      EXPECT_LE(result.clearance_minima[k - 1].clearance, result.clearance_minima[k].clearance);
    }
  }
  EXPECT_EQ(result.clearance_profile.size(), 800u);  // 8 s at 0.01 s, the seam once
}

TEST_F(CircleCorridor, MissingBoxAcrossTheSeamLeavesAWrappedGap) {
  auto boxes = cmpcc::corridorAroundPath(points(), shape_, true).polyhedra();
  boxes.pop_back();  // chord 15, across the seam
  const Corridor corridor(boxes);
  const auto result = validateCorridor(corridor, lap_);
  ASSERT_EQ(result.gaps.size(), 1u);
  const auto& gap = result.gaps[0];
  EXPECT_LT(gap.begin, kPeriod);
  EXPECT_GT(gap.end, kPeriod);
  // The gap is shorter than the chord's time, by the margins of the neighbours.
  EXPECT_GT(gap.length(), 0.0);
  EXPECT_LT(gap.length(), kPeriod / kBoxes);
  // The ends are crossings of the neighbours' boundaries, to the bisection accuracy: the
  // reference moves at 2.36 m/s, so 1e-9 s is 2.4e-9 m past the 1e-6 m tolerance.
  const double speed = 3.0 * 2.0 * M_PI / kPeriod;
  const double tolerance = 1e-6;
  EXPECT_NEAR(boxes[14].signedDistance(lap_.position(gap.begin)), tolerance, speed * 1e-9 + 1e-12);
  EXPECT_NEAR(boxes[0].signedDistance(lap_.position(lap_.normalizeTime(gap.end))), tolerance,
              speed * 1e-9 + 1e-12);
  // 15 boxes in a closed chain: pair (14, 0) now closes the loop and does not overlap.
  ASSERT_EQ(result.non_overlapping.size(), 1u);
  EXPECT_EQ(result.non_overlapping[0].first, 14u);
  EXPECT_EQ(result.non_overlapping[0].second, 0u);
  EXPECT_LT(result.min_clearance, 0.0);
  // Coverage and gaps agree at random times.
  std::mt19937_64 rng(5);
  for (int k = 0; k < 2000; ++k) {
    const double t = 0.5 * (cmpcc::test::uniform(rng) + 1.0) * kPeriod;
    bool in_gap = false;
    for (double shift : {0.0, kPeriod}) {
      in_gap = in_gap || (t + shift > gap.begin && t + shift < gap.end);
    }
    bool inside = false;
    for (const auto& p : boxes) inside = inside || p.contains(lap_.position(t), tolerance);
    EXPECT_NE(in_gap, inside) << "t = " << t;
  }
}

TEST(CorridorValidation, AStretchAcrossTheSeamOfAClosedLapEndsAfterTheLap) {
  // The circle of radius 3 at z = 1 (one lap in 8 s, angle 0 at t = 0) in a box whose +x wall is
  // 2 cm beyond the circle's point (3, 0, 1): the clearance 3.02 - x(t) is below 5 cm where
  // cos(w t) > 0.99, |t| < acos(0.99) / w, around the seam.
  const double period = 8.0;
  const double w = 2.0 * M_PI / period;
  // 48 quintic Hermite pieces: |fit - circle| <= h^6 / (64 * 720) * r w^6 = 3.3e-10 m (h = 1/6).
  const Trajectory lap = cmpcc::test::circleLap(3.0, 1.0, period, 48);
  const auto result = validateCorridor(Corridor({box({-4, -4, 0}, {3.02, 4, 2})}), lap);
  EXPECT_TRUE(result.covered());
  // At t = 0, a knot of the fit, p is the circle's point exactly.
  EXPECT_NEAR(result.min_clearance, 0.02, 1e-9);
  const double wrapped = std::min(result.min_clearance_time, period - result.min_clearance_time);
  // Near t = 0 the clearance is 0.02 + 1.5 w^2 t^2: rounding of x (4e-16 m) hides |t| below
  // sqrt(4e-16 / (1.5 w^2)) = 2e-8 s, and the fit error vanishes at the knot to third order.
  EXPECT_LT(wrapped, 1e-6);
  ASSERT_EQ(result.below_margin.size(), 1u);
  const auto& stretch = result.below_margin[0];
  const double half = std::acos(0.99) / w;
  // Ends: bisection (1e-9 s) plus the fit error over dx/dt = 3 w sin(w half) = 0.33 m/s (1e-9 s).
  EXPECT_NEAR(stretch.interval.begin, period - half, 3e-9);
  EXPECT_NEAR(stretch.interval.end, period + half, 3e-9);
  EXPECT_NEAR(stretch.minimum.clearance, 0.02, 1e-9);
}

TEST_F(CircleCorridor, AnOpenLineOutsideEveryBoxIsOneGap) {
  const Corridor corridor({box({100, 100, 100}, {101, 101, 101})});
  const auto result = validateCorridor(corridor, straightLine());
  ASSERT_EQ(result.gaps.size(), 1u);
  EXPECT_DOUBLE_EQ(result.gaps[0].begin, 0.0);
  EXPECT_DOUBLE_EQ(result.gaps[0].end, 10.0);
  EXPECT_TRUE(result.coverage[0].empty());
}

TEST(CorridorValidation, ALineAlongASharedFaceIsDeepInside) {
  // Two boxes meeting face to face at x = 5; the line crosses the shared face at t = 5.
  const Corridor corridor({box({-1, -1, -1}, {5, 1, 1}), box({5, -1, -1}, {11, 1, 1})});
  const auto result = validateCorridor(corridor, straightLine());
  EXPECT_TRUE(result.covered());
  // The union is [-1, 11] x [-1, 1]^2: clearance 1 (the y and z faces) all along, where the
  // best single box gives 0 at the shared face. Exact up to rounding.
  EXPECT_NEAR(result.min_clearance, 1.0, 1e-12);
  for (const auto& point : result.clearance_profile) EXPECT_NEAR(point.clearance, 1.0, 1e-12);
  EXPECT_TRUE(result.below_margin.empty());
}

// The wide box [-1, 4] x [-1, 1]^2 hands over to a box whose floor is 3 cm under the line.
Corridor narrowing() {
  return Corridor({box({-1, -1, -1}, {4, 1, 1}), box({3, -1, -0.03}, {11, 1, 1})});
}

TEST(CorridorValidation, StretchCloserThanTheMarginStartsAtTheNotch) {
  CorridorValidationSettings settings;
  settings.clearance_margin = 0.05;
  const auto result = validateCorridor(narrowing(), straightLine(), settings);
  EXPECT_TRUE(result.covered());
  // Before x = 4 the nearest boundary is the notch's edge (x = 4, z = -0.03):
  // sqrt((4 - t)^2 + 0.03^2), below 0.05 for t > 4 - 0.04; from x = 4 on the floor, 0.03.
  ASSERT_EQ(result.below_margin.size(), 1u);
  const auto& stretch = result.below_margin[0];
  // Bisection to 1e-9 s; the clearance changes at 0.8 m/s there: 1e-9 s is all the error.
  EXPECT_NEAR(stretch.interval.begin, 3.96, 2e-9);
  EXPECT_DOUBLE_EQ(stretch.interval.end, 10.0);  // to the end of the open reference
  EXPECT_NEAR(stretch.minimum.clearance, 0.03, 1e-12);
  EXPECT_GE(stretch.minimum.time, 4.0 - 1e-9);
  EXPECT_EQ(stretch.minimum.polyhedron, 1u);
  EXPECT_EQ(stretch.minimum.face, 5);  // box(): row 5 is -z
  EXPECT_NEAR(result.min_clearance, 0.03, 1e-12);
  EXPECT_EQ(result.min_clearance_polyhedron, 1u);

  // A margin under the floor's 3 cm: nothing to report.
  settings.clearance_margin = 0.02;
  EXPECT_TRUE(validateCorridor(narrowing(), straightLine(), settings).below_margin.empty());
  settings.clearance_margin = 0.0;
  EXPECT_TRUE(validateCorridor(narrowing(), straightLine(), settings).below_margin.empty());
}

TEST(CorridorValidation, AMinimumBetweenSamplesIsRefinedAndItsStretchBisected) {
  // p(t) = (t, 0, 0.99 - 0.05 (t - t*)^2) in the box [-1, 11] x [-1, 1]^2: the clearance is the
  // distance to the ceiling, 0.01 + 0.05 (t - t*)^2, smallest at t* = 5.00371 (between samples).
  const double t_star = 5.00371;
  cmpcc::PolynomialSegment segment;
  segment.duration = 10.0;
  segment.coefficients = Eigen::Matrix<double, 3, 3>::Zero();
  segment.coefficients(0, 1) = 1.0;
  segment.coefficients(2, 0) = 0.99 - 0.05 * t_star * t_star;
  segment.coefficients(2, 1) = 0.1 * t_star;
  segment.coefficients(2, 2) = -0.05;
  const Trajectory arc(0.0, {segment});
  const auto result = validateCorridor(Corridor({box({-1, -1, -1}, {11, 1, 1})}), arc);
  // The golden-section search ends within 1e-9 s; there 0.05 (1e-9)^2 is far below rounding.
  EXPECT_NEAR(result.min_clearance, 0.01, 1e-12);
  // Near t* the clearance is flat: rounding (1e-16 m) hides |t - t*| up to about 5e-8 s.
  EXPECT_NEAR(result.min_clearance_time, t_star, 1e-7);
  // Below the 0.05 m margin where 0.05 (t - t*)^2 < 0.04: |t - t*| < sqrt(0.8). The ends are
  // bisected to 1e-9 s (the clearance moves at 0.089 m/s there).
  ASSERT_EQ(result.below_margin.size(), 1u);
  EXPECT_NEAR(result.below_margin[0].interval.begin, t_star - std::sqrt(0.8), 2e-9);
  EXPECT_NEAR(result.below_margin[0].interval.end, t_star + std::sqrt(0.8), 2e-9);
  EXPECT_NEAR(result.below_margin[0].minimum.time, t_star, 1e-7);
  EXPECT_EQ(result.below_margin[0].minimum.face, 4);  // box(): row 4 is +z
  // The other two minima are the ends of the open reference, nearest the floor z = -1 there:
  // 1 + z(t) = 1.99 - 0.05 (t - t*)^2.
  ASSERT_EQ(result.clearance_minima_found, 3u);
  EXPECT_DOUBLE_EQ(result.clearance_minima[1].time, 0.0);
  EXPECT_NEAR(result.clearance_minima[1].clearance, 1.99 - 0.05 * t_star * t_star, 1e-12);
  EXPECT_DOUBLE_EQ(result.clearance_minima[2].time, 10.0);
  EXPECT_NEAR(result.clearance_minima[2].clearance, 1.99 - 0.05 * (10.0 - t_star) * (10.0 - t_star),
              1e-12);
}

TEST(CorridorValidation, AGapIsAStretchBelowEveryMargin) {
  const Corridor corridor({box({-1, -1, -1}, {4, 1, 1}), box({4.5, -1, -1}, {11, 1, 1})});
  CorridorValidationSettings settings;
  settings.clearance_margin = 0.0;
  const auto result = validateCorridor(corridor, straightLine(), settings);
  ASSERT_EQ(result.below_margin.size(), 1u);
  // Outside means clearance < 0: the stretch is the gap (within the 1e-6 m tolerance, at which
  // the clearance is 0, and the 1e-9 s bisection).
  EXPECT_NEAR(result.below_margin[0].interval.begin, 4.0, 2e-6);
  EXPECT_NEAR(result.below_margin[0].interval.end, 4.5, 2e-6);
  EXPECT_NEAR(result.below_margin[0].minimum.clearance, -0.25, 1e-9);
  EXPECT_NEAR(result.below_margin[0].minimum.time, 4.25, 1e-6);
}

TEST(CorridorValidation, RejectsBadSettingsAndEmptyCorridor) {
  CorridorValidationSettings settings;
  settings.sample_step = 0.0;
  EXPECT_THROW(settings.validate(), std::invalid_argument);
  settings = CorridorValidationSettings{};
  settings.clearance_margin = -0.01;
  EXPECT_THROW(settings.validate(), std::invalid_argument);
  settings.clearance_margin = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(settings.validate(), std::invalid_argument);
  EXPECT_THROW(validateCorridor(Corridor{}, straightLine()), std::invalid_argument);
}

}  // namespace
