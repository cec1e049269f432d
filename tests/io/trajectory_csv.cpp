#include "cmpcc/io/trajectory_csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "cmpcc/io/load_error.hpp"
#include "io/trajectory_error_check.hpp"
#include "io/trajectory_test_files.hpp"
#include "trajectory/test_curves.hpp"

namespace cmpcc {
namespace {

using test::expectLoadError;

class TrajectoryCsv : public test::TrajectoryFiles {};

constexpr double kEps = std::numeric_limits<double>::epsilon();

/// A quintic per axis on [0, 2]: the "known polynomial trajectory".
struct Quintic {
  double c[3][6] = {{1.0, 2.0, -0.5, 0.3, -0.2, 0.05},
                    {0.0, -1.0, 0.8, 0.1, 0.15, -0.04},
                    {2.0, 0.5, 0.0, -0.3, 0.05, 0.01}};
  Eigen::Vector3d derivative(double t, int order) const {
    Eigen::Vector3d value = Eigen::Vector3d::Zero();
    for (int axis = 0; axis < 3; ++axis) {
      for (int k = order; k < 6; ++k) {
        double factor = 1.0;
        for (int j = 0; j < order; ++j) factor *= (k - j);
        value(axis) += c[axis][k] * factor * std::pow(t, k - order);
      }
    }
    return value;
  }
  /// max over [0, 2] and the axes of |p''''| = |24 c4 + 120 c5 t| (linear: check both ends).
  double maxFourth() const {
    double m = 0.0;
    for (const auto& a : c) {
      m = std::max({m, std::abs(24 * a[4]), std::abs(24 * a[4] + 240 * a[5])});
    }
    return m;
  }
};

/// The quintic sampled every `h` on [0, 2], with `orders` of p, p', p'' written.
std::string sampledCsv(const Quintic& q, double h, int orders) {
  TrajectorySamples s;
  const int n = static_cast<int>(std::lround(2.0 / h));
  for (int i = 0; i <= n; ++i) {
    const double t = i * h;
    s.times.push_back(t);
    s.positions.push_back(q.derivative(t, 0));
    if (orders >= 2) s.velocities.push_back(q.derivative(t, 1));
    if (orders >= 3) s.accelerations.push_back(q.derivative(t, 2));
  }
  std::ostringstream out;
  io::saveTrajectoryCsv(out, s);
  return out.str();
}

struct Errors {
  double p = 0, v = 0, a = 0;
};
Errors errors(const Trajectory& fit, const Quintic& q) {
  Errors e;
  for (int i = 0; i <= 40000; ++i) {
    const double t = 5e-5 * i;
    const TrajectorySample s = fit.evaluate(t);
    e.p = std::max(e.p, (s.position - q.derivative(t, 0)).lpNorm<Eigen::Infinity>());
    e.v = std::max(e.v, (s.velocity - q.derivative(t, 1)).lpNorm<Eigen::Infinity>());
    e.a = std::max(e.a, (s.acceleration - q.derivative(t, 2)).lpNorm<Eigen::Infinity>());
  }
  return e;
}

// With velocities (and accelerations), the fit is exact for quintics: the error terms of the
// quintic spline and of quintic Hermite interpolation are multiples of p^(6) = 0. What is left is
// rounding: values |p| <= 5 carry eps |p| and the formulas divide differences by up to 60 h^k
// for derivative k, so with a margin for the solve: 1e3 eps * 5 / h^k at h = 0.01 s:
// p 1.1e-12 m, p' 1.1e-10 m/s, p'' 1.1e-8 m/s^2.
TEST_F(TrajectoryCsv, QuinticSampledEvery10msWithDerivativesIsReproducedToRounding) {
  const Quintic q;
  const double h = 0.01;
  const double r = 1e3 * kEps * 5.0;
  for (int orders : {2, 3}) {
    SCOPED_TRACE(orders);
    const Trajectory fit = io::loadTrajectoryCsv(write("q.csv", sampledCsv(q, h, orders)));
    EXPECT_FALSE(fit.isClosed());
    EXPECT_EQ(fit.segmentCount(), 200u);
    const Errors e = errors(fit, q);
    EXPECT_LT(e.p, r);
    EXPECT_LT(e.v, r / h);
    EXPECT_LT(e.a, r / (h * h));
  }
}

// Positions only: a cubic spline. The complete cubic spline obeys Hall and Meyer's bounds
// |e| <= 5/384 M4 h^4, |e'| <= M4 h^3 / 24, |e''| <= 3/8 M4 h^2; the not-a-knot ends used here
// change the constants near the ends (their error also carries an h^5 p^(5) part), so we allow
// 8 times these bounds, and check the h^4, h^3, h^2 orders by halving h.
// At h = 0.01 s, M4 = 6.0: p 6.3e-9 m, p' 2.0e-6 m/s, p'' 1.8e-3 m/s^2 (times 8).
TEST_F(TrajectoryCsv, QuinticSampledEvery10msPositionsOnlyMeetsTheSplineBounds) {
  const Quintic q;
  const double m4 = q.maxFourth();
  auto fitted = [&](double h) {
    return errors(io::loadTrajectoryCsv(write("p.csv", sampledCsv(q, h, 1))), q);
  };
  const double h = 0.01;
  const Errors e = fitted(h);
  EXPECT_LT(e.p, 8 * 5.0 / 384.0 * m4 * std::pow(h, 4));
  EXPECT_LT(e.v, 8 * m4 * std::pow(h, 3) / 24.0);
  EXPECT_LT(e.a, 8 * 3.0 / 8.0 * m4 * h * h);
  const Errors coarse = fitted(2 * h);
  EXPECT_NEAR(coarse.p / e.p, 16.0, 3.0);
  EXPECT_NEAR(coarse.v / e.v, 8.0, 1.5);
  EXPECT_NEAR(coarse.a / e.a, 4.0, 0.8);
}

TEST_F(TrajectoryCsv, LapIsClosedWhenTheLastRowRepeatsTheFirst) {
  // The example lap sampled every 0.1 s with p only: 201 rows, the last repeats the first.
  TrajectorySamples s;
  for (int k = 0; k <= 200; ++k) {
    s.times.push_back(0.1 * k);
    s.positions.push_back(test::FigureEight::at(k == 200 ? 0.0 : 0.1 * k).position);
  }
  std::ostringstream out;
  io::saveTrajectoryCsv(out, s);
  const std::string lap = write("lap.csv", out.str());
  const Trajectory closed = io::loadTrajectoryCsv(lap);
  EXPECT_TRUE(closed.isClosed());
  EXPECT_NEAR(closed.duration(), 20.0, 1e-12);
  io::TrajectoryCsvOptions open_option;
  open_option.closure = io::CsvClosure::open;
  EXPECT_FALSE(io::loadTrajectoryCsv(lap, open_option).isClosed());

  // Off by 1e-8 m (above the 1e-9 default): open unless the tolerance is widened.
  s.positions.back().x() += 1e-8;
  out.str("");
  io::saveTrajectoryCsv(out, s);
  const std::string almost = write("almost.csv", out.str());
  EXPECT_FALSE(io::loadTrajectoryCsv(almost).isClosed());
  io::TrajectoryCsvOptions forced;
  forced.closure = io::CsvClosure::closed;
  expectLoadError([&] { io::loadTrajectoryCsv(almost, forced); }, almost, "line 202",
                  "closed lap requested", "1e-08,0,2");
  forced.closure_tolerance = 1e-6;
  const Trajectory snapped = io::loadTrajectoryCsv(almost, forced);
  EXPECT_TRUE(snapped.isClosed());
  EXPECT_EQ(snapped.position(20.0), snapped.position(0.0));
}

TEST_F(TrajectoryCsv, CommentsBlankLinesAndCrlfAreAccepted) {
  const std::string file =
      write("ok.csv",
            "# sampled by hand\r\n t , x , y , z \r\n\r\n0,0,0,1\r\n0.5,0.5,0,1\r\n# mid\r\n"
            "1.0,1,0.25,1\r\n1.5,+1.5,0.5,1e0\r\n");
  const Trajectory t = io::loadTrajectoryCsv(file);
  EXPECT_EQ(t.segmentCount(), 3u);
  EXPECT_EQ(t.position(1.0), Eigen::Vector3d(1.0, 0.25, 1.0));
}

TEST_F(TrajectoryCsv, BadFilesGiveOneClearError) {
  struct Case {
    const char* name;
    const char* text;
    const char* location;
    const char* message;
    const char* value;
  };
  const char* rows = "0,0,0,1\n0.1,0.1,0,1\n0.2,0.2,0,1\n0.3,0.3,0,1\n";
  const std::string header = "t,x,y,z\n";
  const std::string good = header + rows;
  const std::vector<Case> cases = {
      {"empty", "", "", "file is empty", ""},
      {"blank", "\n  \n# only a comment\n", "", "file is empty", ""},
      {"wrong_header", "time,x,y,z\n0,0,0,1\n", "line 1, column 1", "wrong header: expected 't'",
       "time"},
      {"wrong_velocity_header", "t,x,y,z,vy,vx,vz\n", "line 1, column 5",
       "wrong header: expected 'vx'", "vy"},
      {"missing_column", "t,x,y\n0,0,0\n", "line 1", "missing column 'z'", "y"},
      {"partial_velocity", "t,x,y,z,vx\n", "line 1", "missing column 'vy'", "vx"},
      {"extra_column", "t,x,y,z,vx,vy,vz,ax,ay,az,jx\n", "line 1, column 11", "unexpected column",
       "jx"},
      {"ragged", "t,x,y,z\n0,0,0,1\n0.1,0.1,0\n", "line 3", "ragged row: 3 fields", "0.1,0.1,0"},
      {"ragged_long", "t,x,y,z\n0,0,0,1,5\n", "line 2", "ragged row: 5 fields", "0,0,0,1,5"},
      {"not_a_number", "t,x,y,z\n0,0,0,1\n0.1,abc,0,1\n", "line 3, column x", "not a number",
       "abc"},
      {"empty_field", "t,x,y,z\n0,0,,1\n", "line 2, column y", "not a number", ""},
      {"nan", "t,x,y,z\n0,0,0,1\n0.1,0,NaN,1\n", "line 3, column y", "not finite", "NaN"},
      {"inf", "t,x,y,z\n0,0,0,inf\n", "line 2, column z", "not finite", "inf"},
      {"overflow", "t,x,y,z\n0,1e999,0,1\n", "line 2, column x", "not finite", "1e999"},
      {"repeated_time", "t,x,y,z\n0,0,0,1\n0.1,0,0,1\n0.1,1,0,1\n", "line 4, column t",
       "time does not increase (previous row, line 3, has t = 0.1)", "0.1"},
      {"decreasing_time", "t,x,y,z\n0,0,0,1\n0.2,0,0,1\n0.1,1,0,1\n", "line 4, column t",
       "time does not increase", "0.1"},
      {"too_few", "t,x,y,z\n0,0,0,1\n0.1,1,0,1\n0.2,2,0,1\n", "data rows",
       "too few samples: the cubic spline (positions only) fit needs at least 4", "3"},
      {"too_few_with_velocity", "t,x,y,z,vx,vy,vz\n0,0,0,1,1,0,0\n0.1,1,0,1,1,0,0\n", "data rows",
       "needs at least 3", "2"},
      {"header_only", "t,x,y,z,vx,vy,vz,ax,ay,az\n", "data rows", "needs at least 2", "0"},
      {"closed_velocity_mismatch",
       "t,x,y,z,vx,vy,vz\n0,0,0,1,1,0,0\n1,1,0,1,0,1,0\n2,0,1,1,-1,0,0\n3,0,0,1,0,-1,0\n",
       "line 5, columns vx,vy,vz", "velocity differs from the first row's (1,0,0)", "0,-1,0"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string file = write(std::string(c.name) + ".csv", c.text);
    expectLoadError([&] { io::loadTrajectoryCsv(file); }, file, c.location, c.message, c.value);
  }
  EXPECT_NO_THROW(io::loadTrajectoryCsv(write("good.csv", good)));
  const std::string missing = path("missing.csv");
  expectLoadError([&] { io::loadTrajectoryCsv(missing); }, missing, "",
                  "cannot open the file (no such file)", "");
}

}  // namespace
}  // namespace cmpcc
