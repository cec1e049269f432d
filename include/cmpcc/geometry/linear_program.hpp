#pragma once
/// @file
/// A small dense linear-program solver for the geometry layer: maximise c . x subject to
/// A x <= b with x free. Meant for a handful of variables (3 to 5) and up to a few hundred
/// constraints: Chebyshev centres, redundant-face detection, polyhedron overlap.

#include <Eigen/Core>
#include <vector>

namespace cmpcc {

enum class LpStatus {
  optimal,         ///< x is a maximiser
  unbounded,       ///< feasible, objective grows without bound
  infeasible,      ///< no x satisfies A x <= b
  iteration_limit  ///< gave up (should not happen: Bland's rule cannot cycle)
};

/// "optimal", "unbounded", ...
const char* toString(LpStatus status);

struct LpResult {
  LpStatus status = LpStatus::infeasible;
  /// The maximiser (size = number of variables); meaningful only when status == optimal.
  Eigen::VectorXd x;
  /// c . x at the maximiser; meaningful only when status == optimal.
  double value = 0.0;
  /// Rows of A that are tight and carry the optimum (the basis of the final dual tableau),
  /// ascending. The optimum is determined by these rows alone.
  std::vector<Eigen::Index> active;
};

/// Solves max c . x s.t. A x <= b, x free, by the two-phase simplex method on the dual
/// (min b . y s.t. A^T y = c, y >= 0) with Bland's rule, so the result is deterministic and the
/// method cannot cycle. Not for the per-step path (it allocates).
/// Throws std::invalid_argument when the sizes disagree or the data is not finite.
LpResult maximizeLinear(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                        const Eigen::VectorXd& c);

}  // namespace cmpcc
