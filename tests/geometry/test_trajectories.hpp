#pragma once
// Reference trajectories for the geometry tests, built from coefficients directly so that the
// tests depend only on the Trajectory class.

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <vector>

#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::test {

/// The quintic on [0, T] matching position, velocity and acceleration at both ends.
inline PolynomialSegment quintic(double T, const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                                 const Eigen::Vector3d& a0, const Eigen::Vector3d& p1,
                                 const Eigen::Vector3d& v1, const Eigen::Vector3d& a1) {
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
  for (int k = 0; k < 6; ++k) {
    M(3, k) = std::pow(T, k);
    if (k >= 1) M(4, k) = k * std::pow(T, k - 1);
    if (k >= 2) M(5, k) = k * (k - 1) * std::pow(T, k - 2);
  }
  M(0, 0) = 1.0;
  M(1, 1) = 1.0;
  M(2, 2) = 2.0;
  PolynomialSegment segment;
  segment.duration = T;
  segment.coefficients.resize(3, 6);
  const auto lu = M.fullPivLu();
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Matrix<double, 6, 1> rhs;
    rhs << p0(axis), v0(axis), a0(axis), p1(axis), v1(axis), a1(axis);
    segment.coefficients.row(axis) = lu.solve(rhs).transpose();
  }
  return segment;
}

/// Quintic Hermite interpolation of a smooth closed curve f(t), t in [0, period), at `pieces`
/// equal steps, with f, f', f'' supplied.
inline Trajectory closedQuinticFit(double period, int pieces,
                                   const std::function<Eigen::Vector3d(double)>& f,
                                   const std::function<Eigen::Vector3d(double)>& df,
                                   const std::function<Eigen::Vector3d(double)>& ddf) {
  std::vector<PolynomialSegment> segments;
  const double h = period / pieces;
  for (int k = 0; k < pieces; ++k) {
    const double a = k * h;
    const double b = (k + 1 == pieces) ? 0.0 : (k + 1) * h;  // exact seam
    segments.push_back(quintic(h, f(a), df(a), ddf(a), f(b), df(b), ddf(b)));
  }
  return Trajectory(0.0, segments, TrajectoryTopology::closed);
}

/// Circle of radius r in the plane z = height, one lap per `period` s, counter-clockwise from
/// angle `phase` at t = 0.
inline Trajectory circleLap(double r, double height, double period, int pieces,
                            double phase = 0.0) {
  const double w = 2.0 * M_PI / period;
  return closedQuinticFit(
      period, pieces,
      [=](double t) {
        return Eigen::Vector3d(r * std::cos(w * t + phase), r * std::sin(w * t + phase), height);
      },
      [=](double t) {
        return Eigen::Vector3d(-r * w * std::sin(w * t + phase), r * w * std::cos(w * t + phase),
                               0.0);
      },
      [=](double t) {
        return Eigen::Vector3d(-r * w * w * std::cos(w * t + phase),
                               -r * w * w * std::sin(w * t + phase), 0.0);
      });
}

}  // namespace cmpcc::test
