#pragma once
/// @file
/// Data of a stage-wise optimal-control QP (OCP-QP):
///
///   min  sum_{k=0..N} 1/2 [x_k; u_k]' [[Q_k, S_k'], [S_k, R_k]] [x_k; u_k] + q_k' x_k + r_k' u_k
///        + sum over soft sides of (z s + 1/2 Z s^2)
///   s.t. x_{k+1} = A_k x_k + B_k u_k + b_k                 k = 0..N-1, x_0 given
///        lbx_k <= x_k[idxbx_k] <= ubx_k,  lbu_k <= u_k[idxbu_k] <= ubu_k
///        lg_k - s_l <= C_k x_k + D_k u_k <= ug_k + s_u,   s_l, s_u >= 0 (soft rows only)
///
/// Sign conventions: inequality multipliers are >= 0; the dynamics multiplier pi_k belongs to
/// x_{k+1} = A_k x_k + B_k u_k + b_k with Lagrangian term + pi_k' (A_k x_k + B_k u_k + b_k -
/// x_{k+1}), so stationarity in x_k (k >= 1) reads
///   Q x + S' u + q + A_k' pi_k - pi_{k-1} - (lam_lbx - lam_ubx scattered) - C'(lam_lg - lam_ug) =
///   0.
/// Infinite bounds (+-infinity) switch a side off. Soft rows: each finite side of a soft row gets
/// its own slack (s_l, s_u) with the same weights z (linear, > 0) and Z (quadratic, >= 0); with
/// z larger than the largest constraint multiplier of the hard problem the penalty is exact.
///
/// How to fill an OcpQp (CMPCC-like, nx = 12, nu = 4):
/// @code
///   cmpcc::OcpQpDims dims(N, 12, 4);
///   for (int k = 1; k <= N; ++k) { dims.nbx[k] = 7; dims.ng[k] = rows[k]; dims.ns[k] = rows[k]; }
///   for (int k = 0; k < N; ++k) dims.nbu[k] = 4;
///   cmpcc::OcpQp qp(dims);             // zero matrices, infinite bounds, z = 1, Z = 0
///   qp.x0 = current_state;
///   for (int k = 0; k < N; ++k) { qp.A[k] = A; qp.B[k] = B; }      // b[k] stays zero
///   for (int k = 1; k <= N; ++k) {
///     qp.Q[k] = contouring_hessian(k); qp.q[k] = contouring_gradient(k);
///     qp.idxbx[k] = {1, 2, 4, 5, 7, 8, 9}; qp.lbx[k] = ...; qp.ubx[k] = ...;
///     qp.C[k] = tube_rows(k);  qp.ug[k] = tube_offsets(k);   // lg[k] stays -inf
///     qp.idxs[k] = {0, 1, ...}; qp.zs[k].setConstant(1e3);   // soften every tube row
///   }
///   for (int k = 0; k < N; ++k) { qp.R[k] = 1e-4 * I4; qp.idxbu[k] = {0,1,2,3}; ... }
///   qp.validate();                     // throws std::invalid_argument naming stage and field
/// @endcode

#include <Eigen/Core>
#include <vector>

#include "cmpcc/qp/ocp_qp_dims.hpp"

namespace cmpcc {

/// What the builder of a QP knows about its dynamics A_k, B_k (declared, not re-discovered by the
/// solver at every solve).
enum class DynamicsKind {
  general,  ///< any A_k, B_k
  /// nx = 12, nu = 4 on every stage; A_k = four identical unit upper-triangular 3x3 blocks
  /// [[1, a01, a02], [0, 1, a12], [0, 0, 1]] on the axes (state order 3 * axis + derivative),
  /// B_k the matching 3x1 blocks [b0; b1; b2] (coefficients may differ between stages): the
  /// CMPCC triple integrator. The solver then takes its integrator-chain path
  /// (IpmSettings::use_integrator_chain, docs/solver.md).
  integrator_chain,
};

struct OcpQp {
  OcpQpDims dims;
  /// Declared structure of A, B; validate() checks it entry by entry.
  DynamicsKind dynamics = DynamicsKind::general;

  Eigen::VectorXd x0;  ///< given initial state (nx[0])

  // Dynamics, k = 0..N-1.
  std::vector<Eigen::MatrixXd> A;  ///< nx[k+1] x nx[k]
  std::vector<Eigen::MatrixXd> B;  ///< nx[k+1] x nu[k]
  std::vector<Eigen::VectorXd> b;  ///< nx[k+1]

  // Cost, k = 0..N (Q_0, q_0 only shift the objective; S_0 x_0 enters the input gradient).
  std::vector<Eigen::MatrixXd> Q;  ///< nx x nx, symmetric PSD
  std::vector<Eigen::MatrixXd> S;  ///< nu x nx
  std::vector<Eigen::MatrixXd> R;  ///< nu x nu, symmetric; [[Q,S'],[S,R]] PSD, R_k + B' P B PD
  std::vector<Eigen::VectorXd> q;  ///< nx
  std::vector<Eigen::VectorXd> r;  ///< nu

  // Box bounds. Indices are 0-based into x_k / u_k, distinct.
  std::vector<std::vector<int>> idxbx;  ///< nbx[k]
  std::vector<Eigen::VectorXd> lbx, ubx;
  std::vector<std::vector<int>> idxbu;  ///< nbu[k]
  std::vector<Eigen::VectorXd> lbu, ubu;

  // General rows lg <= C x + D u <= ug.
  std::vector<Eigen::MatrixXd> C;  ///< ng x nx
  std::vector<Eigen::MatrixXd> D;  ///< ng x nu
  std::vector<Eigen::VectorXd> lg, ug;

  // Soft general rows: idxs[k] lists ns[k] distinct row indices into 0..ng[k]-1.
  std::vector<std::vector<int>> idxs;
  std::vector<Eigen::VectorXd> zs;  ///< linear L1 weight per soft row (> 0), both sides
  std::vector<Eigen::VectorXd> Zs;  ///< quadratic weight per soft row (>= 0), both sides

  OcpQp() = default;
  /// Allocates every field for `dims` (validated): zero matrices and vectors, bounds at
  /// -inf / +inf, box indices 0..nb-1, soft rows 0..ns-1 with z = 1, Z = 0.
  explicit OcpQp(const OcpQpDims& dims);

  /// Throws std::invalid_argument naming the stage and field for wrong sizes, non-finite
  /// matrix entries, NaN bounds, out-of-range or repeated indices, z <= 0 or Z < 0.
  /// Does not throw for lb > ub: that is a primal infeasible problem, reported by the solver.
  /// With dynamics = integrator_chain, also throws when A_k, B_k do not have that structure
  /// exactly (naming the stage).
  void validate() const;
};

/// True when every A_k, B_k has the integrator-chain structure (DynamicsKind::integrator_chain)
/// exactly, entry by entry, and N >= 1. The check behind validate() and the tests; the solver
/// trusts the declaration.
bool hasIntegratorChainDynamics(const OcpQp& qp);

}  // namespace cmpcc
