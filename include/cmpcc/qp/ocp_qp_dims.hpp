#pragma once
/// @file
/// Dimensions of a stage-wise optimal-control QP (OCP-QP), HPIPM style: sized once, then used to
/// build the problem data, the solution and the solver workspace.

#include <vector>

namespace cmpcc {

/// Per-stage sizes of an OCP-QP with stages k = 0..N.
///
/// - `nx[k]`: state size at stage k (k = 0..N). The initial state x_0 is *given data*
///   (OcpQp::x0), not a decision variable; stage 0 still has a state size so that A_0, S_0,
///   C_0 have their natural shapes.
/// - `nu[k]`: input size at stage k (k = 0..N); `nu[N]` must be 0.
/// - `nbx[k]`, `nbu[k]`: number of box-bounded state / input components. `nbx[0]` must be 0
///   (x_0 is fixed, a bound on it could only be checked, not enforced).
/// - `ng[k]`: number of general rows lg <= C x + D u <= ug at stage k.
/// - `ns[k]`: how many of those general rows are soft (L1 exact-penalty slacks), ns[k] <= ng[k].
///
/// All vectors have N + 1 entries.
struct OcpQpDims {
  int N = 0;
  std::vector<int> nx, nu, nbx, nbu, ng, ns;

  OcpQpDims() = default;
  /// Same nx, nu on every stage (nu[N] = 0), no constraints yet (set nbx, nbu, ng, ns after).
  OcpQpDims(int horizon, int state_size, int input_size);

  /// Throws std::invalid_argument naming the stage and field on any inconsistency.
  void validate() const;

  /// Number of decision variables: sum_{k>=1} nx[k] + sum_k nu[k] (x_0 excluded).
  int variableCount() const;
};

}  // namespace cmpcc
