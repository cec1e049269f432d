#include "cmpcc/geometry/linear_program.hpp"

#include <gtest/gtest.h>

#include <random>

#include "libalglib/optimization.h"

namespace {

using cmpcc::LpStatus;
using cmpcc::maximizeLinear;

// Uniform in [-1, 1) from the raw 64-bit stream: bit-identical on every platform.
double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-52 - 1.0; }

double alglibMaximum(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& c) {
  const auto n = static_cast<alglib::ae_int_t>(A.cols());
  alglib::minlpstate state;
  alglib::minlpcreate(n, state);
  alglib::real_1d_array cost;
  cost.setlength(n);
  for (Eigen::Index j = 0; j < A.cols(); ++j) cost[j] = -c(j);
  alglib::minlpsetcost(state, cost);
  alglib::minlpsetbcall(state, alglib::fp_neginf, alglib::fp_posinf);
  alglib::real_2d_array rows;
  rows.setlength(A.rows(), n);
  alglib::real_1d_array lower;
  alglib::real_1d_array upper;
  lower.setlength(A.rows());
  upper.setlength(A.rows());
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    for (Eigen::Index j = 0; j < A.cols(); ++j) rows[i][j] = A(i, j);
    lower[i] = alglib::fp_neginf;
    upper[i] = b(i);
  }
  alglib::minlpsetlc2dense(state, rows, lower, upper);
  alglib::minlpsetalgodss(state, 1e-12);
  alglib::minlpoptimize(state);
  alglib::real_1d_array x;
  alglib::minlpreport report;
  alglib::minlpresults(state, x, report);
  EXPECT_GT(report.terminationtype, 0);
  double value = 0.0;
  for (Eigen::Index j = 0; j < A.cols(); ++j) value += c(j) * x[j];
  return value;
}

TEST(LinearProgram, AgreesWithAlglibOnRandomBoundedProblems) {
  std::mt19937_64 rng(20240611);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Index n = 2 + trial % 4;       // 2..5 variables
    const Eigen::Index m = 2 * n + trial % 60;  // up to ~65 random constraints
    Eigen::MatrixXd A(m + 2 * n, n);
    Eigen::VectorXd b(m + 2 * n);
    for (Eigen::Index i = 0; i < m; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) A(i, j) = uniform(rng);
      b(i) = 0.1 + 2.0 * (uniform(rng) + 1.0);  // the origin is strictly feasible
    }
    // A box keeps every problem bounded.
    for (Eigen::Index j = 0; j < n; ++j) {
      A.row(m + 2 * j).setZero();
      A.row(m + 2 * j + 1).setZero();
      A(m + 2 * j, j) = 1.0;
      A(m + 2 * j + 1, j) = -1.0;
      b(m + 2 * j) = 10.0;
      b(m + 2 * j + 1) = 10.0;
    }
    Eigen::VectorXd c(n);
    for (Eigen::Index j = 0; j < n; ++j) c(j) = uniform(rng);
    const auto result = maximizeLinear(A, b, c);
    ASSERT_EQ(result.status, LpStatus::optimal) << "trial " << trial;
    // Feasible to round-off of O(10) data.
    EXPECT_LE((A * result.x - b).maxCoeff(), 1e-9) << "trial " << trial;
    EXPECT_NEAR(result.value, c.dot(result.x), 1e-12);
    // ALGLIB's DSS solves to ~1e-12 relative; values of size ~10.
    EXPECT_NEAR(result.value, alglibMaximum(A, b, c), 1e-7) << "trial " << trial;
    // The active rows are tight.
    for (Eigen::Index row : result.active) {
      EXPECT_NEAR(A.row(row).dot(result.x), b(row), 1e-9);
    }
  }
}

TEST(LinearProgram, HighlyDegenerateVertexDoesNotCycle) {
  // 40 planes all through the apex (0, 0, 1) of a pyramid: the optimum vertex is massively
  // degenerate, the classic trigger of cycling without an anti-cycling rule.
  const int planes = 40;
  Eigen::MatrixXd A(planes + 1, 3);
  Eigen::VectorXd b(planes + 1);
  for (int k = 0; k < planes; ++k) {
    const double angle = 2.0 * M_PI * k / planes;
    A.row(k) << std::cos(angle), std::sin(angle), 1.0;
    b(k) = 1.0;
  }
  A.row(planes) << 0.0, 0.0, -1.0;
  b(planes) = 0.0;
  const auto result = maximizeLinear(A, b, Eigen::Vector3d(0.0, 0.0, 1.0));
  ASSERT_EQ(result.status, LpStatus::optimal);
  EXPECT_NEAR(result.value, 1.0, 1e-12);
  EXPECT_NEAR(result.x.head<2>().norm(), 0.0, 1e-12);
}

TEST(LinearProgram, DetectsUnbounded) {
  Eigen::MatrixXd A(2, 3);
  A << 1.0, 0.0, 0.0, 0.0, 1.0, 0.0;
  const auto result = maximizeLinear(A, Eigen::Vector2d(1.0, 1.0), Eigen::Vector3d(0.0, 0.0, 1.0));
  EXPECT_EQ(result.status, LpStatus::unbounded);
}

TEST(LinearProgram, DetectsInfeasible) {
  // x <= 0 and x >= 1; the objective points where the first bound is unbounded too.
  Eigen::MatrixXd A(2, 2);
  A << 1.0, 0.0, -1.0, 0.0;
  const Eigen::Vector2d b(0.0, -1.0);
  EXPECT_EQ(maximizeLinear(A, b, Eigen::Vector2d(1.0, 0.0)).status, LpStatus::infeasible);
  EXPECT_EQ(maximizeLinear(A, b, Eigen::Vector2d(0.0, 1.0)).status, LpStatus::infeasible);
}

TEST(LinearProgram, RankDeficientConstraintsStillSolve) {
  // Only x is constrained in R^3; the objective is along x, so the optimum is a plane.
  Eigen::MatrixXd A(2, 3);
  A << 1.0, 0.0, 0.0, -1.0, 0.0, 0.0;
  const auto result = maximizeLinear(A, Eigen::Vector2d(2.5, 1.0), Eigen::Vector3d(2.0, 0.0, 0.0));
  ASSERT_EQ(result.status, LpStatus::optimal);
  EXPECT_NEAR(result.value, 5.0, 1e-12);
  EXPECT_NEAR(result.x(0), 2.5, 1e-12);
}

TEST(LinearProgram, RejectsBadSizesAndNonFiniteData) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW(maximizeLinear(A, Eigen::Vector3d::Ones(), Eigen::Vector2d::Ones()),
               std::invalid_argument);
  A(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(maximizeLinear(A, Eigen::Vector2d::Ones(), Eigen::Vector2d::Ones()),
               std::invalid_argument);
}

}  // namespace
