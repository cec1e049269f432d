#pragma once
/// @file
/// Small dense kernels of the Riccati recursion (private to src/core/qp): in-place Cholesky that
/// keeps the reciprocal diagonal, and the three triangular solves with it. Templates over Eigen
/// fixed- or dynamic-size matrices, written as plain loops: Eigen's LLT allocates for dynamic
/// sizes and divides where these multiply (docs/solver.md, "Where the time goes").

#include <Eigen/Core>
#include <cmath>

namespace cmpcc::detail {

/// In-place Cholesky of a small SPD matrix (lower triangle); `inv` receives the reciprocals
/// of the diagonal, so that the triangular solves multiply instead of divide. Returns false when a
/// pivot is not positive: the Riccati recursion lost definiteness.
template <typename Mat, typename Vec>
bool choleskyInPlace(Mat& m, Vec& inv) {
  const Eigen::Index n = m.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    double pivot = m(j, j);
    for (Eigen::Index k = 0; k < j; ++k) pivot -= m(j, k) * m(j, k);
    if (!(pivot > 0.0)) return false;
    const double l = std::sqrt(pivot);
    const double il = 1.0 / l;
    m(j, j) = l;
    inv(j) = il;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double v = m(i, j);
      for (Eigen::Index k = 0; k < j; ++k) v -= m(i, k) * m(j, k);
      m(i, j) = v * il;
    }
  }
  return true;
}

/// Solves L X = B in place for lower-triangular L (row-oriented: the rows of B are short
/// fixed-size vectors, which keeps it vectorised and allocation-free).
template <typename MatL, typename VecI, typename MatB>
void lowerSolveInPlace(const MatL& L, const VecI& inv, MatB& B) {
  for (Eigen::Index i = 0; i < L.rows(); ++i) {
    for (Eigen::Index j = 0; j < i; ++j) B.row(i) -= L(i, j) * B.row(j);
    B.row(i) *= inv(i);
  }
}

/// Solves X L' = B in place for lower-triangular L, i.e. the transpose of lowerSolveInPlace
/// on B' (the columns of B are contiguous).
template <typename MatL, typename VecI, typename MatB>
void lowerSolveColumnsInPlace(const MatL& L, const VecI& inv, MatB& B) {
  for (Eigen::Index i = 0; i < L.rows(); ++i) {
    for (Eigen::Index j = 0; j < i; ++j) B.col(i) -= L(i, j) * B.col(j);
    B.col(i) *= inv(i);
  }
}

/// Solves L' x = b in place.
template <typename MatL, typename VecI, typename Vec>
void upperTransposeSolveInPlace(const MatL& L, const VecI& inv, Vec& b) {
  for (Eigen::Index i = L.rows() - 1; i >= 0; --i) {
    double v = b(i);
    for (Eigen::Index j = i + 1; j < L.rows(); ++j) v -= L(j, i) * b(j);
    b(i) = v * inv(i);
  }
}

}  // namespace cmpcc::detail
