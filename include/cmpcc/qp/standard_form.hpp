#pragma once
/// @file
/// Conversion of an OCP-QP to the standard sparse QP
///   min 1/2 z' P z + q' z   s.t.  l <= A z <= u
/// used for export (cmpcc export-qp) and for cross-checking against general QP solvers.

#include <Eigen/Core>
#include <vector>

#include "cmpcc/qp/ocp_qp.hpp"
#include "cmpcc/qp/ocp_qp_solution.hpp"

namespace cmpcc {

/// One (row, col, value) entry of a sparse matrix, 0-based.
struct Triplet {
  int row = 0;
  int col = 0;
  double value = 0.0;
};

/// Variables z are stacked stage by stage: [u_0; x_1; u_1; ...; x_{N-1}; u_{N-1}; x_N;
/// s_0; ...; s_N] where s_k = [sl_k; su_k] holds the two slacks of each soft row (both present
/// even when a side is infinite; the unused one is pushed to 0 by its z weight).
/// Rows of A, in order: dynamics equalities (l = u = -b_0 - A_0 x_0 for k = 0, -b_k otherwise),
/// then per stage k = 0..N: state boxes, input boxes, general rows. A soft general row
/// lg <= g <= ug becomes two rows  g + sl >= lg  and  g - su <= ug  (one-sided); slack bounds
/// 0 <= s are extra rows at the end. Stage-0 general rows have C_0 x_0 moved into l and u.
/// Infinite bounds are stored as +-std::numeric_limits<double>::infinity().
struct StandardFormQp {
  int n = 0;               ///< variables
  int m = 0;               ///< constraint rows
  std::vector<Triplet> P;  ///< upper triangle (row <= col) of the symmetric Hessian
  Eigen::VectorXd q;
  std::vector<Triplet> A;
  Eigen::VectorXd l, u;
  double constant = 0.0;  ///< objective terms fixed by x_0 (1/2 x0'Q0 x0 + q0'x0)

  /// 1/2 z'Pz + q'z + constant.
  double objective(const Eigen::VectorXd& z) const;
};

/// Throws std::invalid_argument if qp.validate() fails.
StandardFormQp toStandardForm(const OcpQp& qp);

/// Stack a solution in the variable order of toStandardForm.
Eigen::VectorXd stackSolution(const OcpQp& qp, const OcpQpSolution& solution);

/// Inverse of stackSolution for the primal part (x, u, slacks); x[0] = qp.x0.
void unstackSolution(const OcpQp& qp, const Eigen::VectorXd& z, OcpQpSolution& solution);

}  // namespace cmpcc
