#include "cmpcc/trajectory/interpolation.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cmpcc/core/number_text.hpp"

namespace cmpcc {

namespace {

using Knots = Eigen::Matrix<double, Eigen::Dynamic, 3>;

/// Solves the sparse square system A X = B, one column of X per axis.
Knots solveSparse(Eigen::Index size, const std::vector<Eigen::Triplet<double>>& entries,
                  const Knots& rhs) {
  Eigen::SparseMatrix<double> matrix(size, size);
  matrix.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> solver;
  solver.compute(matrix);
  if (solver.info() != Eigen::Success) {
    throw std::invalid_argument("trajectory fit: the spline system is singular");
  }
  Knots solution = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !solution.allFinite()) {
    throw std::invalid_argument("trajectory fit: the spline system could not be solved");
  }
  return solution;
}

bool matches(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double scale = std::max({1.0, a.lpNorm<Eigen::Infinity>(), b.lpNorm<Eigen::Infinity>()});
  return (a - b).lpNorm<Eigen::Infinity>() <= 1e-6 * scale;
}

/// p'' at `times[anchor]` of the one quintic that takes the given (p, p') at three consecutive
/// knots; local time is scaled by the span so the 6x6 system stays well conditioned.
Eigen::Vector3d endAcceleration(const TrajectorySamples& samples, std::size_t first,
                                std::size_t anchor) {
  const double t_ref = samples.times[anchor];
  const double span = samples.times[first + 2] - samples.times[first];
  const Eigen::Vector3d p_ref = samples.positions[anchor];
  Eigen::Matrix<double, 6, 6> system = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 3> rhs;
  for (int j = 0; j < 3; ++j) {
    const std::size_t index = first + static_cast<std::size_t>(j);
    const double u = (samples.times[index] - t_ref) / span;
    double power = 1.0;
    for (int k = 0; k < 6; ++k) {
      system(2 * j, k) = power;
      if (k + 1 < 6) system(2 * j + 1, k + 1) = (k + 1) * power;
      power *= u;
    }
    rhs.row(2 * j) = (samples.positions[index] - p_ref).transpose();
    rhs.row(2 * j + 1) = span * samples.velocities[index].transpose();
  }
  const Eigen::Matrix<double, 6, 3> q = system.fullPivLu().solve(rhs);
  return 2.0 * q.row(2).transpose() / (span * span);
}

std::vector<PolynomialSegment> cubicSpline(const TrajectorySamples& samples, bool closed) {
  const auto& t = samples.times;
  const auto& p = samples.positions;
  const Eigen::Index n = static_cast<Eigen::Index>(t.size());
  // Unknowns: second derivatives M_i at the knots (the last knot of a lap is the first).
  const Eigen::Index unknowns = closed ? n - 1 : n;
  auto h = [&](Eigen::Index i) { return t[i + 1] - t[i]; };
  auto point = [&](Eigen::Index i) -> const Eigen::Vector3d& {
    return p[closed && i == n - 1 ? 0 : i];
  };
  std::vector<Eigen::Triplet<double>> entries;
  Knots rhs = Knots::Zero(unknowns, 3);
  auto continuityRow = [&](Eigen::Index row, Eigen::Index prev, Eigen::Index next, double h_left,
                           double h_right, const Eigen::Vector3d& p_prev,
                           const Eigen::Vector3d& p_here, const Eigen::Vector3d& p_next) {
    entries.emplace_back(row, prev, h_left);
    entries.emplace_back(row, row, 2.0 * (h_left + h_right));
    entries.emplace_back(row, next, h_right);
    rhs.row(row) = (6.0 * ((p_next - p_here) / h_right - (p_here - p_prev) / h_left)).transpose();
  };
  if (closed) {
    const Eigen::Index m = unknowns;
    for (Eigen::Index i = 0; i < m; ++i) {
      const Eigen::Index prev = (i + m - 1) % m;
      const Eigen::Index next = (i + 1) % m;
      continuityRow(i, prev, next, h(prev), h(i), point(prev), point(i), point(i + 1));
    }
  } else {
    // Not-a-knot: the third derivative does not jump at knots 1 and n-2.
    entries.emplace_back(0, 0, h(1));
    entries.emplace_back(0, 1, -(h(0) + h(1)));
    entries.emplace_back(0, 2, h(0));
    for (Eigen::Index i = 1; i + 1 < n; ++i) {
      continuityRow(i, i - 1, i + 1, h(i - 1), h(i), p[i - 1], p[i], p[i + 1]);
    }
    entries.emplace_back(n - 1, n - 3, h(n - 2));
    entries.emplace_back(n - 1, n - 2, -(h(n - 3) + h(n - 2)));
    entries.emplace_back(n - 1, n - 1, h(n - 3));
  }
  const Knots m = solveSparse(unknowns, entries, rhs);
  auto second = [&](Eigen::Index i) -> Eigen::Vector3d {
    return m.row(closed && i == n - 1 ? 0 : i).transpose();
  };
  std::vector<PolynomialSegment> segments(static_cast<std::size_t>(n - 1));
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    const double hi = h(i);
    const Eigen::Vector3d m0 = second(i);
    const Eigen::Vector3d m1 = second(i + 1);
    PolynomialSegment& piece = segments[static_cast<std::size_t>(i)];
    piece.duration = hi;
    piece.coefficients.resize(3, 4);
    piece.coefficients.col(0) = point(i);
    piece.coefficients.col(1) = (point(i + 1) - point(i)) / hi - hi * (2.0 * m0 + m1) / 6.0;
    piece.coefficients.col(2) = 0.5 * m0;
    piece.coefficients.col(3) = (m1 - m0) / (6.0 * hi);
  }
  return segments;
}

/// Knot accelerations of the C3 quintic spline through (p, p').
std::vector<Eigen::Vector3d> quinticSplineAccelerations(const TrajectorySamples& samples,
                                                        bool closed) {
  const auto& t = samples.times;
  const auto& p = samples.positions;
  const auto& v = samples.velocities;
  const Eigen::Index n = static_cast<Eigen::Index>(t.size());
  const Eigen::Index unknowns = closed ? n - 1 : n;
  auto h = [&](Eigen::Index i) { return t[i + 1] - t[i]; };
  auto wrap = [&](Eigen::Index i) { return closed && i == n - 1 ? Eigen::Index{0} : i; };
  std::vector<Eigen::Triplet<double>> entries;
  Knots rhs = Knots::Zero(unknowns, 3);
  // Equal p''' from the left piece (knots prev -> i, length hl) and the right piece
  // (i -> next, length hr) of quintic Hermite pieces, written as a row in the accelerations.
  auto jerkRow = [&](Eigen::Index row, Eigen::Index prev, Eigen::Index next_index,
                     Eigen::Index next_sample, double hl, double hr) {
    const Eigen::Index i = row;
    entries.emplace_back(row, prev, -3.0 / hl);
    entries.emplace_back(row, row, 9.0 / hl + 9.0 / hr);
    entries.emplace_back(row, next_index, -3.0 / hr);
    const Eigen::Vector3d rest = (36.0 * v[i] + 24.0 * v[wrap(next_sample)]) / (hr * hr) -
                                 60.0 * (p[wrap(next_sample)] - p[i]) / (hr * hr * hr) -
                                 (24.0 * v[prev] + 36.0 * v[i]) / (hl * hl) +
                                 60.0 * (p[i] - p[prev]) / (hl * hl * hl);
    rhs.row(row) = -rest.transpose();
  };
  if (closed) {
    const Eigen::Index m = unknowns;
    for (Eigen::Index i = 0; i < m; ++i) {
      const Eigen::Index prev = (i + m - 1) % m;
      jerkRow(i, prev, (i + 1) % m, i + 1, h(prev), h(i));
    }
  } else {
    entries.emplace_back(0, 0, 1.0);
    rhs.row(0) = endAcceleration(samples, 0, 0).transpose();
    for (Eigen::Index i = 1; i + 1 < n; ++i) jerkRow(i, i - 1, i + 1, i + 1, h(i - 1), h(i));
    entries.emplace_back(n - 1, n - 1, 1.0);
    rhs.row(n - 1) =
        endAcceleration(samples, static_cast<std::size_t>(n - 3), static_cast<std::size_t>(n - 1))
            .transpose();
  }
  const Knots a = solveSparse(unknowns, entries, rhs);
  std::vector<Eigen::Vector3d> accelerations(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    accelerations[static_cast<std::size_t>(i)] = a.row(wrap(i)).transpose();
  }
  return accelerations;
}

std::vector<PolynomialSegment> hermitePieces(const TrajectorySamples& samples,
                                             const std::vector<Eigen::Vector3d>& accelerations,
                                             bool closed) {
  const std::size_t n = samples.times.size();
  auto wrap = [&](std::size_t i) { return closed && i == n - 1 ? std::size_t{0} : i; };
  std::vector<PolynomialSegment> segments;
  segments.reserve(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const std::size_t j = wrap(i + 1);
    segments.push_back(quinticHermiteSegment(
        samples.times[i + 1] - samples.times[i], samples.positions[i], samples.velocities[i],
        accelerations[i], samples.positions[j], samples.velocities[j], accelerations[j]));
  }
  return segments;
}

void checkSamples(const TrajectorySamples& samples, TrajectoryTopology topology) {
  const std::size_t n = samples.times.size();
  if (samples.positions.size() != n) {
    throw std::invalid_argument("trajectory fit: " + std::to_string(n) + " times but " +
                                std::to_string(samples.positions.size()) + " positions");
  }
  if (!samples.velocities.empty() && samples.velocities.size() != n) {
    throw std::invalid_argument("trajectory fit: " + std::to_string(n) + " times but " +
                                std::to_string(samples.velocities.size()) + " velocities");
  }
  if (!samples.accelerations.empty() &&
      (samples.accelerations.size() != n || samples.velocities.empty())) {
    throw std::invalid_argument(
        "trajectory fit: accelerations need velocities and one value per time");
  }
  const SampleFit fit = sampleFitFor(samples);
  const int needed = minimumSampleCount(fit);
  if (n < static_cast<std::size_t>(needed)) {
    throw std::invalid_argument("trajectory fit: " + std::to_string(n) +
                                " samples, this fit needs at least " + std::to_string(needed));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::string at = "trajectory fit: sample " + std::to_string(i);
    if (!std::isfinite(samples.times[i]) || !samples.positions[i].allFinite() ||
        (!samples.velocities.empty() && !samples.velocities[i].allFinite()) ||
        (!samples.accelerations.empty() && !samples.accelerations[i].allFinite())) {
      throw std::invalid_argument(at + " has a non-finite value");
    }
    if (i > 0 && !(samples.times[i] > samples.times[i - 1])) {
      throw std::invalid_argument(at + ": time " + shortestNumberText(samples.times[i]) +
                                  " does not increase");
    }
  }
  if (topology == TrajectoryTopology::closed) {
    const bool repeats =
        matches(samples.positions[n - 1], samples.positions[0]) &&
        (samples.velocities.empty() || matches(samples.velocities[n - 1], samples.velocities[0])) &&
        (samples.accelerations.empty() ||
         matches(samples.accelerations[n - 1], samples.accelerations[0]));
    if (!repeats) {
      throw std::invalid_argument(
          "trajectory fit: closed lap, but the last sample does not repeat the first");
    }
  }
}

}  // namespace

PolynomialSegment quinticHermiteSegment(double duration, const Eigen::Vector3d& p0,
                                        const Eigen::Vector3d& v0, const Eigen::Vector3d& a0,
                                        const Eigen::Vector3d& p1, const Eigen::Vector3d& v1,
                                        const Eigen::Vector3d& a1) {
  if (!(duration > 0.0) || !std::isfinite(duration)) {
    throw std::invalid_argument("quintic Hermite segment: duration must be positive and finite");
  }
  const double h = duration;
  const double h2 = h * h;
  const Eigen::Vector3d dp = p1 - p0;
  PolynomialSegment piece;
  piece.duration = h;
  piece.coefficients.resize(3, 6);
  piece.coefficients.col(0) = p0;
  piece.coefficients.col(1) = v0;
  piece.coefficients.col(2) = 0.5 * a0;
  piece.coefficients.col(3) =
      (20.0 * dp - (12.0 * v0 + 8.0 * v1) * h - (3.0 * a0 - a1) * h2) / (2.0 * h2 * h);
  piece.coefficients.col(4) =
      (-30.0 * dp + (16.0 * v0 + 14.0 * v1) * h + (3.0 * a0 - 2.0 * a1) * h2) / (2.0 * h2 * h2);
  piece.coefficients.col(5) =
      (12.0 * dp - 6.0 * (v0 + v1) * h - (a0 - a1) * h2) / (2.0 * h2 * h2 * h);
  return piece;
}

SampleFit sampleFitFor(const TrajectorySamples& samples) {
  if (samples.velocities.empty()) return SampleFit::cubic_spline;
  if (samples.accelerations.empty()) return SampleFit::quintic_spline;
  return SampleFit::quintic_hermite;
}

int minimumSampleCount(SampleFit fit) {
  switch (fit) {
    case SampleFit::cubic_spline:
      return 4;
    case SampleFit::quintic_spline:
      return 3;
    case SampleFit::quintic_hermite:
      return 2;
  }
  return 2;
}

Trajectory fitSamples(const TrajectorySamples& samples, TrajectoryTopology topology) {
  checkSamples(samples, topology);
  const bool closed = topology == TrajectoryTopology::closed;
  std::vector<PolynomialSegment> segments;
  switch (sampleFitFor(samples)) {
    case SampleFit::cubic_spline:
      segments = cubicSpline(samples, closed);
      break;
    case SampleFit::quintic_spline:
      segments = hermitePieces(samples, quinticSplineAccelerations(samples, closed), closed);
      break;
    case SampleFit::quintic_hermite:
      segments = hermitePieces(samples, samples.accelerations, closed);
      break;
  }
  return Trajectory(samples.times.front(), std::move(segments), topology);
}

}  // namespace cmpcc
