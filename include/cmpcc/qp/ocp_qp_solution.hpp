#pragma once
/// @file
/// Primal-dual solution of an OCP-QP (see ocp_qp.hpp for the sign conventions).

#include <Eigen/Core>
#include <vector>

#include "cmpcc/qp/ocp_qp_dims.hpp"

namespace cmpcc {

struct OcpQpSolution {
  OcpQpDims dims;

  std::vector<Eigen::VectorXd> x;   ///< k = 0..N (x[0] = the given x0)
  std::vector<Eigen::VectorXd> u;   ///< k = 0..N (u[N] is empty)
  std::vector<Eigen::VectorXd> pi;  ///< k = 0..N-1, multiplier of x_{k+1} = A x_k + B u_k + b
  /// Box multipliers (>= 0), one per bounded component; zero for an infinite side.
  std::vector<Eigen::VectorXd> lam_lbx, lam_ubx, lam_lbu, lam_ubu;
  /// General-row multipliers (>= 0), ng[k] each; zero for an infinite side.
  std::vector<Eigen::VectorXd> lam_lg, lam_ug;
  /// Soft slacks (>= 0), ns[k] each, in the order of OcpQp::idxs; zero for an infinite side.
  std::vector<Eigen::VectorXd> sl, su;
  /// Multipliers of s >= 0 (z + Z s - lam - nu = 0 at the optimum).
  std::vector<Eigen::VectorXd> nu_sl, nu_su;

  OcpQpSolution() = default;
  /// Zero-filled, sized for `dims`.
  explicit OcpQpSolution(const OcpQpDims& dims);

  /// Largest soft slack over all stages and sides (0 when there are none): how far (in the
  /// units of C x + D u) the plan violates its softened rows.
  double maxSlack() const;

  /// Shift by one stage for warm starting a receding-horizon problem: stage k takes stage k+1
  /// where the two have the same size, every other stage keeps its value (so the last stage,
  /// and the last of every run of equal sizes, repeats). Storage is swapped down each run: one
  /// copy per run, no allocation.
  void shift();
};

}  // namespace cmpcc
