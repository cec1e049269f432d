#include "cmpcc/trajectory/interpolation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "trajectory/test_curves.hpp"

namespace cmpcc {
namespace {

using test::FigureEight;

constexpr double kEps = std::numeric_limits<double>::epsilon();

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// A polynomial of given degree per axis with its derivatives, coefficients of size <= 2.
struct Polynomial {
  Eigen::Matrix<double, 3, Eigen::Dynamic> c;
  Polynomial(int degree, std::uint64_t seed) : c(3, degree + 1) {
    std::mt19937_64 rng(seed);
    for (int i = 0; i < c.size(); ++i) c.data()[i] = uniform(rng, -2.0, 2.0);
  }
  Eigen::Vector3d derivative(double t, int order) const {
    Eigen::Vector3d value = Eigen::Vector3d::Zero();
    for (int k = order; k < c.cols(); ++k) {
      double factor = 1.0;
      for (int j = 0; j < order; ++j) factor *= (k - j);
      value += c.col(k) * factor * std::pow(t, k - order);
    }
    return value;
  }
};

TrajectorySamples sample(const Polynomial& poly, const std::vector<double>& times, int orders) {
  TrajectorySamples s;
  s.times = times;
  for (double t : times) {
    s.positions.push_back(poly.derivative(t, 0));
    if (orders >= 2) s.velocities.push_back(poly.derivative(t, 1));
    if (orders >= 3) s.accelerations.push_back(poly.derivative(t, 2));
  }
  return s;
}

// Non-uniform knots on [0, 1.6] with spacings in [0.05, 0.15].
std::vector<double> irregularTimes(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> times{0.0};
  while (times.back() < 1.5) times.push_back(times.back() + uniform(rng, 0.05, 0.15));
  return times;
}

// Largest deviation of derivative `order` from the polynomial over 25 points per interval.
double worstError(const Trajectory& fit, const Polynomial& poly, int order) {
  double worst = 0.0;
  const auto& b = fit.breakpoints();
  for (std::size_t k = 0; k + 1 < b.size(); ++k) {
    for (int j = 0; j <= 24; ++j) {
      const double t = b[k] + (b[k + 1] - b[k]) * j / 24.0;
      const TrajectorySample s = fit.evaluate(t);
      const Eigen::Vector3d got = order == 0   ? s.position
                                  : order == 1 ? s.velocity
                                               : s.acceleration;
      worst = std::max(worst, (got - poly.derivative(t, order)).lpNorm<Eigen::Infinity>());
    }
  }
  return worst;
}

TEST(Interpolation, QuinticHermiteSegmentMeetsItsEndConditions) {
  const Eigen::Vector3d p0(1, 2, 3), v0(-1, 0.5, 2), a0(3, -4, 0.25);
  const Eigen::Vector3d p1(0, -1, 4), v1(2, 2, -1), a1(-1, 1, 5);
  const double h = 0.7;
  const Trajectory piece(0.0, {quinticHermiteSegment(h, p0, v0, a0, p1, v1, a1)});
  const TrajectorySample start = piece.evaluate(0.0);
  const TrajectorySample end = piece.evaluate(h);
  EXPECT_EQ(start.position, p0);
  EXPECT_EQ(start.velocity, v0);
  EXPECT_EQ(start.acceleration, a0);
  // End values come out of sums of terms up to ~30 |p| / h^2 ~ 250: rounding ~1e-13.
  EXPECT_LT((end.position - p1).norm(), 1e-13);
  EXPECT_LT((end.velocity - v1).norm(), 1e-12);
  EXPECT_LT((end.acceleration - a1).norm(), 1e-12);
  EXPECT_THROW(quinticHermiteSegment(0.0, p0, v0, a0, p1, v1, a1), std::invalid_argument);
}

// Each fit reproduces polynomials of the degree it is exact for: the interpolation error term
// (h^4 f'''' for the cubic spline, h^6 f^(6) for the quintic fits) vanishes, so only rounding
// is left. With |p| <= 20 and h >= 0.05, rounding in derivative k stays below
// 1e3 * eps * 20 / h^k (1e3 covers the formula constants, up to 60, and the solve).
TEST(Interpolation, FitsReproducePolynomialsOfTheirDegreeOnIrregularKnots) {
  const std::vector<double> times = irregularTimes(3);
  const double h = 0.05;
  const double scale = 1e3 * kEps * 20.0;
  struct Case {
    int degree;
    int orders;
    SampleFit fit;
  };
  for (const Case& c : {Case{3, 1, SampleFit::cubic_spline}, Case{5, 2, SampleFit::quintic_spline},
                        Case{5, 3, SampleFit::quintic_hermite}}) {
    const Polynomial poly(c.degree, 11 + c.orders);
    const TrajectorySamples samples = sample(poly, times, c.orders);
    ASSERT_EQ(sampleFitFor(samples), c.fit);
    const Trajectory fit = fitSamples(samples, TrajectoryTopology::open);
    ASSERT_EQ(fit.segmentCount(), times.size() - 1);
    EXPECT_LT(worstError(fit, poly, 0), scale) << c.orders;
    EXPECT_LT(worstError(fit, poly, 1), scale / h) << c.orders;
    EXPECT_LT(worstError(fit, poly, 2), scale / (h * h)) << c.orders;
  }
}

TEST(Interpolation, CubicSplineIsNotExactForAQuinticSoTheCheckAboveHasTeeth) {
  const Polynomial poly(5, 13);
  const Trajectory fit = fitSamples(sample(poly, irregularTimes(3), 1), TrajectoryTopology::open);
  EXPECT_GT(worstError(fit, poly, 0), 1e-7);
}

// Jerk of the left and right piece at every interior knot: the quintic spline is C3.
TEST(Interpolation, QuinticSplineThroughPositionsAndVelocitiesIsC3) {
  TrajectorySamples samples;
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.3 * k + 0.05 * std::sin(k);  // irregular spacing
    const TrajectorySample s = FigureEight::at(t);
    samples.times.push_back(t);
    samples.positions.push_back(s.position);
    samples.velocities.push_back(s.velocity);
  }
  const Trajectory fit = fitSamples(samples, TrajectoryTopology::open);
  for (std::size_t k = 1; k + 1 < samples.times.size(); ++k) {
    const PolynomialSegment& left = fit.segment(k - 1);
    const double h = left.duration;
    // p''' at the end of the left piece: 6 c3 + 24 c4 h + 60 c5 h^2.
    const Eigen::Vector3d jerk_left = 6 * left.coefficients.col(3) +
                                      24 * h * left.coefficients.col(4) +
                                      60 * h * h * left.coefficients.col(5);
    const Eigen::Vector3d jerk_right = 6 * fit.segment(k).coefficients.col(3);
    // Terms are up to 60 |p| / h^3 ~ 1e4: rounding ~1e-11.
    EXPECT_LT((jerk_left - jerk_right).norm(), 1e-9) << k;
    EXPECT_EQ(fit.position(samples.times[k]), samples.positions[k]);
    EXPECT_EQ(fit.velocity(samples.times[k]), samples.velocities[k]);
  }
}

// Periodic fits of the lap: C2 across the seam (the Trajectory constructor checks it) and the
// error orders the methods promise. The periodic cubic spline of a periodic function obeys the
// complete-spline bounds of Hall and Meyer (1976): |e| <= 5/384 M4 h^4, |e'| <= M4 h^3 / 24,
// |e''| <= 3/8 M4 h^2, with M4 = max|f''''| = 2 (2w)^4 (the y axis).
TEST(Interpolation, PeriodicCubicSplineOfTheLapMeetsTheHallMeyerBounds) {
  const double h = 0.1;
  TrajectorySamples samples;
  for (int k = 0; k <= 200; ++k) {
    samples.times.push_back(h * k);
    samples.positions.push_back(FigureEight::at(k == 200 ? 0.0 : h * k).position);
  }
  const Trajectory fit = fitSamples(samples, TrajectoryTopology::closed);
  ASSERT_TRUE(fit.isClosed());
  const double m4 = 2 * std::pow(2 * FigureEight::kW, 4);
  double e0 = 0, e1 = 0, e2 = 0;
  for (int i = 0; i <= 40000; ++i) {
    const double t = 0.0005 * i;
    const TrajectorySample got = fit.evaluate(t);
    const TrajectorySample want = FigureEight::at(t);
    e0 = std::max(e0, (got.position - want.position).lpNorm<Eigen::Infinity>());
    e1 = std::max(e1, (got.velocity - want.velocity).lpNorm<Eigen::Infinity>());
    e2 = std::max(e2, (got.acceleration - want.acceleration).lpNorm<Eigen::Infinity>());
  }
  EXPECT_LT(e0, 5.0 / 384.0 * m4 * std::pow(h, 4));
  EXPECT_LT(e1, m4 * std::pow(h, 3) / 24.0);
  EXPECT_LT(e2, 3.0 / 8.0 * m4 * h * h);
}

// The quintic spline through (p, p') converges at order 6 in position (it is exact for
// quintics): halving h divides the error by about 64; require at least 40.
TEST(Interpolation, PeriodicQuinticSplineConvergesAtOrderSix) {
  auto error = [](int count) {
    const double h = FigureEight::kLap / count;
    TrajectorySamples samples;
    for (int k = 0; k <= count; ++k) {
      const TrajectorySample s = FigureEight::at(k == count ? 0.0 : h * k);
      samples.times.push_back(h * k);
      samples.positions.push_back(s.position);
      samples.velocities.push_back(s.velocity);
    }
    const Trajectory fit = fitSamples(samples, TrajectoryTopology::closed);
    double worst = 0.0;
    for (int i = 0; i <= 20000; ++i) {
      const double t = 0.001 * i;
      worst = std::max(worst, (fit.position(t) - FigureEight::at(t).position).norm());
    }
    return worst;
  };
  const double coarse = error(20);
  const double fine = error(40);
  EXPECT_GT(coarse / fine, 40.0) << coarse << " " << fine;
  EXPECT_LT(coarse / fine, 100.0) << coarse << " " << fine;
}

TEST(Interpolation, InvalidSamplesThrow) {
  const Polynomial poly(3, 1);
  const std::vector<double> times{0.0, 0.1, 0.2, 0.3, 0.4};
  const TrajectorySamples good = sample(poly, times, 3);
  EXPECT_NO_THROW(fitSamples(good, TrajectoryTopology::open));

  TrajectorySamples s = good;
  s.times[2] = s.times[1];
  EXPECT_THROW(fitSamples(s, TrajectoryTopology::open), std::invalid_argument);
  s = good;
  s.times[3] = 0.05;
  EXPECT_THROW(fitSamples(s, TrajectoryTopology::open), std::invalid_argument);
  s = good;
  s.positions[1].y() = std::nan("");
  EXPECT_THROW(fitSamples(s, TrajectoryTopology::open), std::invalid_argument);
  s = good;
  s.velocities.pop_back();
  EXPECT_THROW(fitSamples(s, TrajectoryTopology::open), std::invalid_argument);
  s = good;
  s.velocities.clear();
  EXPECT_THROW(fitSamples(s, TrajectoryTopology::open), std::invalid_argument);  // a without v
  s = good;
  s.velocities.clear();
  s.accelerations.clear();
  s.times.resize(3);
  s.positions.resize(3);
  EXPECT_THROW(fitSamples(s, TrajectoryTopology::open), std::invalid_argument);  // cubic needs 4
  EXPECT_THROW(fitSamples(good, TrajectoryTopology::closed), std::invalid_argument);  // no repeat
  EXPECT_EQ(minimumSampleCount(SampleFit::cubic_spline), 4);
  EXPECT_EQ(minimumSampleCount(SampleFit::quintic_spline), 3);
  EXPECT_EQ(minimumSampleCount(SampleFit::quintic_hermite), 2);
}

TEST(Interpolation, SmallestSampleSetsWork) {
  const Polynomial poly(5, 21);
  // Two samples with p, v, a: one quintic, the polynomial itself.
  const Trajectory two = fitSamples(sample(poly, {0.0, 0.5}, 3), TrajectoryTopology::open);
  EXPECT_LT(worstError(two, poly, 0), 1e-12);
  // Three samples with p, v: both ends take the one quintic through them, which is the polynomial.
  const Trajectory three = fitSamples(sample(poly, {0.0, 0.3, 0.5}, 2), TrajectoryTopology::open);
  EXPECT_LT(worstError(three, poly, 2), 1e-9);
}

}  // namespace
}  // namespace cmpcc
