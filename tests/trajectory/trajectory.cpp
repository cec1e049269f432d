#include "cmpcc/trajectory/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>

#include "trajectory/test_curves.hpp"

namespace cmpcc {
namespace {

using test::FigureEight;

// Uniform in [lo, hi) from the top 53 bits: bit-identical on every platform.
double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

PolynomialSegment segment(double duration, const Eigen::Matrix<double, 3, Eigen::Dynamic>& c) {
  PolynomialSegment piece;
  piece.duration = duration;
  piece.coefficients = c;
  return piece;
}

// d^order/ds^order of sum c_k s^k by explicit power sums, the independent reference for Horner.
Eigen::Vector3d powerSum(const Eigen::Matrix<double, 3, Eigen::Dynamic>& c, double s, int order) {
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
  for (int k = order; k < c.cols(); ++k) {
    double factor = 1.0;
    for (int j = 0; j < order; ++j) factor *= (k - j);
    value += c.col(k) * factor * std::pow(s, k - order);
  }
  return value;
}

TEST(Trajectory, HornerMatchesPowerSumsForAllDerivatives) {
  std::mt19937_64 rng(42);
  Eigen::Matrix<double, 3, Eigen::Dynamic> c(3, 8);
  for (int i = 0; i < c.size(); ++i) c.data()[i] = uniform(rng, -2.0, 2.0);
  const Trajectory trajectory(1.5, {segment(2.0, c)});
  for (int i = 0; i <= 20; ++i) {
    const double s = 0.1 * i;
    const TrajectorySample sample = trajectory.evaluate(1.5 + s);
    // Both sides sum at most 8 terms of size <= 2 * 7! * 2^7 ~ 1.3e6: rounding is ~1e-9.
    const double tol = 1e-8;
    EXPECT_LT((sample.position - powerSum(c, s, 0)).norm(), tol);
    EXPECT_LT((sample.velocity - powerSum(c, s, 1)).norm(), tol);
    EXPECT_LT((sample.acceleration - powerSum(c, s, 2)).norm(), tol);
    EXPECT_LT((sample.jerk - powerSum(c, s, 3)).norm(), tol);
    EXPECT_EQ(sample.position, trajectory.position(1.5 + s));
    EXPECT_EQ(sample.velocity, trajectory.velocity(1.5 + s));
    EXPECT_EQ(sample.acceleration, trajectory.acceleration(1.5 + s));
    EXPECT_EQ(sample.jerk, trajectory.jerk(1.5 + s));
  }
}

TEST(Trajectory, LowDegreePiecesHaveZeroHigherDerivatives) {
  Eigen::Matrix<double, 3, Eigen::Dynamic> c(3, 2);
  c << 1, 2, 3, 4, 5, 6;
  const Trajectory line(0.0, {segment(1.0, c)});
  EXPECT_EQ(line.position(0.5), Eigen::Vector3d(2.0, 5.0, 8.0));
  EXPECT_EQ(line.velocity(0.5), Eigen::Vector3d(2.0, 4.0, 6.0));
  EXPECT_EQ(line.acceleration(0.5), Eigen::Vector3d::Zero());
  EXPECT_EQ(line.jerk(0.5), Eigen::Vector3d::Zero());
}

TEST(Trajectory, DerivativesMatchCentralDifferences) {
  const Trajectory lap = test::figureEightTrajectory();
  // Central difference with step d: truncation d^2/6 * max|next derivative| plus rounding
  // eps * |f| / d. On this lap every derivative up to the fifth is below 1 (w = 0.314, the
  // largest amplitude is 2 (2w)^k), so d = 1e-4 gives < 2e-9 + 1e-11.
  const double d = 1e-4;
  const double tol = 3e-9;
  std::mt19937_64 rng(7);
  for (int i = 0; i < 200; ++i) {
    // Stay d away from breakpoints (every 0.25 s): the jerk of Hermite pieces may jump there.
    const double t = 0.25 * static_cast<int>(uniform(rng, 0.0, 80.0)) + uniform(rng, 2e-4, 0.2498);
    const TrajectorySample s = lap.evaluate(t);
    EXPECT_LT(((lap.position(t + d) - lap.position(t - d)) / (2 * d) - s.velocity).norm(), tol);
    EXPECT_LT(((lap.velocity(t + d) - lap.velocity(t - d)) / (2 * d) - s.acceleration).norm(), tol);
    EXPECT_LT(((lap.acceleration(t + d) - lap.acceleration(t - d)) / (2 * d) - s.jerk).norm(), tol);
  }
}

TEST(Trajectory, QuinticHermiteLapApproximatesTheAnalyticCurve) {
  const Trajectory lap = test::figureEightTrajectory(80);
  // Quintic Hermite error: |f - H| <= max|f^(6)| / 6! * max|s^3 (h - s)^3| = M6 h^6 / 46080.
  // M6 is largest for y = 2 sin(2wt): 2 (2w)^6 = 0.1225; h = 0.25 s gives 6.5e-10 m per axis.
  const double w = FigureEight::kW;
  const double bound = 2 * std::pow(2 * w, 6) * std::pow(0.25, 6) / 46080.0;
  EXPECT_LT(bound, 7e-10);
  double worst = 0.0;
  for (int i = 0; i <= 20000; ++i) {
    const double t = 0.001 * i;
    worst =
        std::max(worst, (lap.position(t) - FigureEight::at(t).position).lpNorm<Eigen::Infinity>());
  }
  EXPECT_LT(worst, bound + 1e-14);
  EXPECT_GT(worst, 1e-3 * bound);  // the bound is tight enough to mean something
}

TEST(Trajectory, BreakpointsBelongToTheFollowingPiece) {
  Eigen::Matrix<double, 3, Eigen::Dynamic> a(3, 1), b(3, 1), c(3, 1);
  a << 1, 1, 1;
  b << 2, 2, 2;
  c << 3, 3, 3;
  const Trajectory steps(10.0, {segment(1.0, a), segment(0.5, b), segment(2.0, c)});
  ASSERT_EQ(steps.breakpoints().size(), 4u);
  EXPECT_EQ(steps.breakpoints()[1], 11.0);
  EXPECT_EQ(steps.breakpoints()[2], 11.5);
  EXPECT_EQ(steps.endTime(), 13.5);
  EXPECT_EQ(steps.segmentIndex(10.0), 0u);
  EXPECT_EQ(steps.segmentIndex(std::nextafter(11.0, 0.0)), 0u);
  EXPECT_EQ(steps.segmentIndex(11.0), 1u);
  EXPECT_EQ(steps.segmentIndex(11.5), 2u);
  EXPECT_EQ(steps.segmentIndex(13.5), 2u);
  EXPECT_EQ(steps.position(11.0).x(), 2.0);
  EXPECT_EQ(steps.position(11.5).x(), 3.0);
  EXPECT_EQ(steps.position(13.5).x(), 3.0);
}

TEST(Trajectory, OpenTrajectoryClampsTime) {
  Eigen::Matrix<double, 3, Eigen::Dynamic> c(3, 3);
  c << 0, 1, 1, 0, 0, 2, 5, -1, 0;
  const Trajectory open(2.0, {segment(1.0, c), segment(1.0, c)});
  EXPECT_EQ(open.normalizeTime(-7.0), 2.0);
  EXPECT_EQ(open.normalizeTime(99.0), 4.0);
  EXPECT_EQ(open.normalizeTime(3.25), 3.25);
  // Beyond the ends the trajectory is evaluated at the end (derivatives included), not
  // extrapolated and not zeroed.
  EXPECT_EQ(open.evaluate(99.0).position, open.evaluate(4.0).position);
  EXPECT_EQ(open.evaluate(99.0).velocity, open.evaluate(4.0).velocity);
  EXPECT_EQ(open.evaluate(-1.0).acceleration, open.evaluate(2.0).acceleration);
  // End of the last piece: c0 + c1 + c2 at s = 1.
  EXPECT_EQ(open.position(4.0), Eigen::Vector3d(2.0, 2.0, 4.0));
  EXPECT_EQ(open.position(std::numeric_limits<double>::infinity()), open.position(4.0));
  EXPECT_TRUE(std::isnan(open.position(std::numeric_limits<double>::quiet_NaN()).x()));
}

TEST(Trajectory, ClosedLapWrapsAndIsContinuousAcrossTheSeam) {
  const Trajectory lap = test::figureEightTrajectory();
  ASSERT_TRUE(lap.isClosed());
  EXPECT_EQ(lap.normalizeTime(20.0), 0.0);
  EXPECT_EQ(lap.normalizeTime(-1e-20), 0.0);
  EXPECT_NEAR(lap.normalizeTime(-0.5), 19.5, 1e-14);
  EXPECT_NEAR(lap.normalizeTime(61.25), 1.25, 1e-13);
  for (double t : {0.0, 0.3, 7.77, 19.99}) {
    for (double laps : {-3.0, -1.0, 1.0, 5.0}) {
      // fmod is exact; the only error is rounding t + 20 laps (<= 1e-14 s) times |p'| < 2 m/s.
      EXPECT_LT((lap.position(t + laps * 20.0) - lap.position(t)).norm(), 1e-13);
      EXPECT_LT((lap.acceleration(t + laps * 20.0) - lap.acceleration(t)).norm(), 1e-13);
    }
  }
  // Both sides of the seam agree to rounding in p, p', p'' (the knot values are shared).
  const PolynomialSegment& last = lap.segment(lap.segmentCount() - 1);
  Eigen::Vector3d end_p = Eigen::Vector3d::Zero();
  for (Eigen::Index k = last.coefficients.cols() - 1; k >= 0; --k) {
    end_p = end_p * last.duration + last.coefficients.col(k);
  }
  EXPECT_LT((end_p - lap.position(0.0)).norm(), 1e-12);
  const double e = 1e-7;
  // Across the seam, p changes by |p'| 2e (< 4e-7 m) and p' by |p''| 2e: nothing jumps.
  EXPECT_LT((lap.position(20.0 - e) - lap.position(e)).norm(), 2 * e * 2.0);
  EXPECT_LT((lap.velocity(20.0 - e) - lap.velocity(e)).norm(), 2 * e * 1.0);
  EXPECT_LT((lap.acceleration(20.0 - e) - lap.acceleration(e)).norm(), 2 * e * 1.0);
}

TEST(Trajectory, InvalidConstructionThrows) {
  Eigen::Matrix<double, 3, Eigen::Dynamic> c(3, 2);
  c << 0, 1, 0, 1, 0, 1;
  EXPECT_THROW(Trajectory(0.0, {}), std::invalid_argument);
  EXPECT_THROW(Trajectory(0.0, {segment(0.0, c)}), std::invalid_argument);
  EXPECT_THROW(Trajectory(0.0, {segment(-1.0, c)}), std::invalid_argument);
  EXPECT_THROW(Trajectory(0.0, {segment(std::nan(""), c)}), std::invalid_argument);
  EXPECT_THROW(Trajectory(0.0, {segment(std::numeric_limits<double>::infinity(), c)}),
               std::invalid_argument);
  EXPECT_THROW(Trajectory(std::nan(""), {segment(1.0, c)}), std::invalid_argument);
  EXPECT_THROW(Trajectory(0.0, {segment(1.0, Eigen::Matrix<double, 3, Eigen::Dynamic>(3, 0))}),
               std::invalid_argument);
  Eigen::Matrix<double, 3, Eigen::Dynamic> bad = c;
  bad(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(Trajectory(0.0, {segment(1.0, bad)}), std::invalid_argument);
  // A duration that does not move the breakpoint at this time.
  EXPECT_THROW(Trajectory(1e6, {segment(1.0, c), segment(1e-12, c)}), std::invalid_argument);
  // An open line is not a lap.
  EXPECT_THROW(Trajectory(0.0, {segment(1.0, c)}, TrajectoryTopology::closed),
               std::invalid_argument);
}

// A lap of two quintic Hermite pieces whose seam mismatches by `gap` in derivative `order`.
Trajectory lapWithGap(int order, double gap, double scale = 1.0) {
  Eigen::Vector3d p0(scale, 0.0, 1.0), v0(0.0, 1.0, 0.0), a0(-1.0, 0.0, 0.0);
  Eigen::Vector3d p1(-scale, 0.0, 1.0), v1(0.0, -1.0, 0.0), a1(1.0, 0.0, 0.0);
  Eigen::Vector3d e = Eigen::Vector3d::UnitZ() * gap;
  std::vector<PolynomialSegment> pieces{
      quinticHermiteSegment(1.0, p0, v0, a0, p1, v1, a1),
      quinticHermiteSegment(1.0, p1, v1, a1, p0 + (order == 0 ? e : Eigen::Vector3d::Zero()),
                            v0 + (order == 1 ? e : Eigen::Vector3d::Zero()),
                            a0 + (order == 2 ? e : Eigen::Vector3d::Zero()))};
  return Trajectory(0.0, std::move(pieces), TrajectoryTopology::closed);
}

TEST(Trajectory, ClosedSeamCheckUsesTheStatedTolerance) {
  for (int order = 0; order < 3; ++order) {
    EXPECT_NO_THROW(lapWithGap(order, 0.0)) << order;
    EXPECT_NO_THROW(lapWithGap(order, 5e-7)) << order;
    EXPECT_THROW(lapWithGap(order, 2e-6), std::invalid_argument) << order;
  }
  // Relative for large values: positions of 1e6 m may differ by up to 1 m.
  EXPECT_NO_THROW(lapWithGap(0, 0.5, 1e6));
  EXPECT_THROW(lapWithGap(0, 2.0, 1e6), std::invalid_argument);
  try {
    lapWithGap(1, 1e-3);
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("velocity"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace cmpcc
