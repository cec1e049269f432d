#pragma once
/// @file
/// Template implementation of convexDistance. convex_distance.hpp includes it at its end;
/// included first, it brings in the declarations it implements (the include guard of each stops
/// the cycle).

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "cmpcc/planning/convex_distance.hpp"

namespace cmpcc::planning {
namespace detail {

/// Closest point to the origin of the convex hull of `simplex` (1 to 4 points). Tries every
/// sub-simplex (at most 15): the affine closest point of each, kept when its barycentric
/// weights are all non-negative; the smallest of those is the answer (the true closest point
/// lies in the relative interior of one face, and every candidate lies in the hull). The simplex
/// is reduced to the support of the answer. Affinely dependent subsets are skipped.
inline Eigen::Vector3d closestPointOfSimplex(Eigen::Vector3d (&simplex)[4], int& count) {
  double best_norm = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best = simplex[0];
  int best_mask = 1;
  const int subsets = 1 << count;
  for (int mask = 1; mask < subsets; ++mask) {
    int members[4] = {0, 0, 0, 0};
    int size = 0;
    for (int i = 0; i < count; ++i) {
      if (mask & (1 << i)) members[size++] = i;
    }
    const Eigen::Vector3d& origin_point = simplex[members[0]];
    Eigen::Vector3d candidate = origin_point;
    double weights[4] = {1.0, 0.0, 0.0, 0.0};
    if (size > 1) {
      // Fixed maximum sizes: no heap allocation in the inner loop of the obstacle checks.
      using Edges = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 3>;
      using Square = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
      using Column = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
      Edges edges(3, size - 1);
      for (int i = 1; i < size; ++i) edges.col(i - 1) = simplex[members[i]] - origin_point;
      const Square gram = edges.transpose() * edges;
      const Column rhs = -edges.transpose() * origin_point;
      Eigen::FullPivLU<Square> lu(gram);
      // Relative rank test: a flat sub-simplex has no unique affine closest point.
      lu.setThreshold(1e-12);
      if (lu.rank() < size - 1) continue;
      const Column lambda = lu.solve(rhs);
      weights[0] = 1.0 - lambda.sum();
      bool inside = weights[0] >= -1e-12;
      for (int i = 1; i < size; ++i) {
        weights[i] = lambda(i - 1);
        inside = inside && weights[i] >= -1e-12;
      }
      if (!inside) continue;
      candidate = origin_point + edges * lambda;
    }
    const double norm = candidate.norm();
    if (norm < best_norm) {
      best_norm = norm;
      best = candidate;
      best_mask = mask;
    }
  }
  int kept = 0;
  for (int i = 0; i < count; ++i) {
    if (best_mask & (1 << i)) simplex[kept++] = simplex[i];
  }
  count = kept;
  return best;
}

}  // namespace detail

template <class ShapeA, class ShapeB>
DistanceBounds convexDistance(const ShapeA& a, const ShapeB& b, double threshold,
                              double tolerance) {
  constexpr int kMaxIterations = 64;
  // A finite threshold asks a yes/no question, answered as soon as the bounds settle it.
  const bool decide = std::isfinite(threshold);
  DistanceBounds bounds;
  Eigen::Vector3d simplex[4];
  int count = 0;
  Eigen::Vector3d v = a.anyPoint() - b.anyPoint();
  bounds.upper = v.norm();
  bounds.lower = 0.0;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    bounds.iterations = iteration + 1;
    bounds.closest = v;
    const double v_norm = v.norm();
    if (v_norm <= 1e-14) {  // the origin is in the Minkowski difference: the sets meet
      bounds.upper = 0.0;
      bounds.lower = 0.0;
      return bounds;
    }
    // w: the point of A - B farthest along -v. min over A - B of (v/|v|) . x = v . w / |v| is a
    // lower bound on the distance (|x| >= u . x for a unit u).
    const Eigen::Vector3d w = a.support(-v) - b.support(v);
    bounds.lower = std::max(bounds.lower, v.dot(w) / v_norm);
    if (decide && (bounds.lower >= threshold || bounds.upper < threshold)) return bounds;
    if (bounds.upper - bounds.lower <= tolerance) return bounds;
    bool repeated = false;
    for (int i = 0; i < count; ++i) repeated = repeated || (simplex[i] - w).norm() <= 1e-14;
    if (repeated || count == 4) return bounds;  // no progress possible: bounds are final
    simplex[count++] = w;
    v = detail::closestPointOfSimplex(simplex, count);
    bounds.upper = std::min(bounds.upper, v.norm());
    bounds.closest = v;
    if (decide && bounds.upper < threshold) return bounds;
  }
  return bounds;
}

}  // namespace cmpcc::planning
