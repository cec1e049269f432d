#pragma once
/// @file
/// The interior-point kernel (private to src/core/qp): all solver memory for one set of dims and
/// the declarations of its parts, each defined in its own file (docs/solver.md, "Map"):
///   ipm_setup.cpp           memory (sized once), per-solve problem load, solution output
///   ipm_sides.cpp           the flat list of finite bound sides: gather a'w, scatter sum c a
///   ipm_starting_point.cpp  cold and warm starting points
///   ipm_residuals.cpp       KKT residuals, objective, termination and infeasibility tests
///   ipm_riccati.cpp         barrier Hessians, general Riccati factorisation, Newton solves
///   ipm_chain.cpp           the integrator-chain path: detection and its Riccati stage
///   ipm_iteration.cpp       Mehrotra predictor-corrector loop, step length, step
/// One class template (fixed 12 x 4 sizes for CMPCC, dynamic otherwise) rather than a class per
/// concept: every part works on the same per-stage arrays, and splitting the state would cost
/// indirections in the per-iteration loops. The members are explicitly instantiated for the
/// two kernels IpmWorkspace makes, in the file that defines them.

#include <Eigen/Core>
#include <cassert>
#include <cstddef>
#include <vector>

#include "cmpcc/qp/ipm_info.hpp"
#include "cmpcc/qp/ipm_settings.hpp"
#include "cmpcc/qp/ocp_qp.hpp"
#include "cmpcc/qp/ocp_qp_dims.hpp"
#include "cmpcc/qp/ocp_qp_solution.hpp"

namespace cmpcc::detail {

class IpmKernelBase {
 public:
  virtual ~IpmKernelBase() = default;
  virtual void solve(const OcpQp& qp, const IpmSettings& settings, OcpQpSolution& sol,
                     IpmInfo& info) = 0;
};

/// A nonzero of a sparse stage matrix: M(row, col) = value.
struct Nonzero {
  int row;
  int col;
  double value;
};

/// A list with a fixed capacity (allocated by reserve(), outside the solve): pushBack is a
/// plain store, without std::vector's growth path that the compiler does not inline.
template <typename T>
class List {
 public:
  void reserve(std::size_t capacity) { data_.resize(capacity); }
  void clear() { size_ = 0; }
  void pushBack(const T& value) {
    assert(size_ < data_.size());
    data_[size_++] = value;
  }
  std::size_t size() const { return size_; }
  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  const T& operator[](std::size_t i) const { return data_[i]; }

 private:
  std::vector<T> data_;
  std::size_t size_ = 0;
};

/// One list per stage, all stored back to back in one buffer and filled in stage order (k = 0
/// first). The stage loops then read them as one stream in either direction, which the hardware
/// prefetchers follow; with a buffer per stage every stage's few entries sat on a page of its
/// own, and at long horizons (beyond the L2 cache) each stage's first access waited for memory.
template <typename T>
class StageLists {
 public:
  /// Capacity for all stages together (allocated here, outside the solve).
  void reserve(std::size_t capacity, std::size_t stages) {
    data_.resize(capacity);
    begin_.assign(stages + 1, 0);
  }
  /// Starts stage k's list, empty; stage 0 empties every list.
  void startStage(int k) {
    if (k == 0) size_ = 0;
    stage_ = static_cast<std::size_t>(k);
    begin_[stage_] = size_;
    begin_[stage_ + 1] = size_;
  }
  void pushBack(const T& value) {
    assert(size_ < data_.size());
    data_[size_++] = value;
    begin_[stage_ + 1] = size_;
  }
  /// Appends `count` entries to the current stage, to be written through the pointer returned.
  T* grow(std::size_t count) {
    assert(size_ + count <= data_.size());
    T* first = data_.data() + size_;
    size_ += count;
    begin_[stage_ + 1] = size_;
    return first;
  }
  /// Entries of stage k so far (while it is filled) or in all.
  int size(int k) const {
    const auto stage = static_cast<std::size_t>(k);
    return static_cast<int>(begin_[stage + 1] - begin_[stage]);
  }
  const T* data(int k) const { return data_.data() + begin_[static_cast<std::size_t>(k)]; }
  const T* begin(int k) const { return data(k); }
  const T* end(int k) const { return data(k) + size(k); }
  /// Stage k's entries, for a range-for.
  struct Range {
    const T* first;
    const T* last;
    const T* begin() const { return first; }
    const T* end() const { return last; }
  };
  Range stage(int k) const { return {begin(k), end(k)}; }

 private:
  std::vector<T> data_;
  std::vector<std::size_t> begin_;  ///< stage k: [begin_[k], begin_[k + 1])
  std::size_t size_ = 0;
  std::size_t stage_ = 0;
};

/// A run [begin, end) of a nonzero list that shares one row or column `index`. For a row,
/// [begin, middle) are its state entries and [middle, end) its input entries.
struct Span {
  int index;
  int begin;
  int end;
  int middle = 0;
};

/// Where one finite side of a bound comes from: sign * (a' w) - beta + s >= 0 (s only for soft
/// rows). Lower side: sign = +1, beta = lb. Upper side: sign = -1, beta = -ub. Its numbers (sign,
/// beta, z, Z) live in the kernel's per-side arrays.
struct Side {
  enum Kind : int { kStateBox = 0, kInputBox = 1, kGeneral = 2 };
  int kind;
  int stage;
  int slot;  ///< position in the box list (box) or row index (general)
  int soft;  ///< position in idxs, or -1 for a hard side
  bool lower;
};

/// Dynamics of one stage with the integrator-chain structure, in the solver's internal state
/// order [p_0..p_3, v_0..v_3, a_0..a_3] (derivative-major; the user order is axis-major
/// [p_0, v_0, a_0, p_1, ...]): A = A3 (x) I_4 with A3 = [[1, a01, a02], [0, 1, a12], [0, 0, 1]],
/// B = [b0; b1; b2] (x) I_4. Every product with A, A', B, B' is then a short combination of
/// contiguous 4-blocks.
struct Chain {
  double a01, a02, a12, b0, b1, b2;
};

/// User state index -> internal index of the chain layout: 3 * axis + order -> 4 * order + axis.
inline constexpr int kChainPerm[12] = {0, 4, 8, 1, 5, 9, 2, 6, 10, 3, 7, 11};

template <int NX, int NU>
class IpmKernel final : public IpmKernelBase {
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;
  using MatXX = Eigen::Matrix<double, NX, NX>;
  using MatUU = Eigen::Matrix<double, NU, NU>;
  using MatUX = Eigen::Matrix<double, NU, NX>;
  using MatXU = Eigen::Matrix<double, NX, NU>;

 public:
  explicit IpmKernel(const OcpQpDims& dims);

  void solve(const OcpQp& qp, const IpmSettings& settings, OcpQpSolution& sol,
             IpmInfo& info) override;

 private:
  /// Copies the stage data, builds the sparsity lists and the list of finite bound sides.
  /// Returns false when a hard bound has lower > upper (primal infeasible by inspection).
  bool loadProblem(const OcpQp& qp);

  /// Internal index of user state component i (identity unless the chain path is on).
  int px(int i) const { return integrator_chain_ ? kChainPerm[i] : i; }

  /// Reads each stage's chain coefficients (chain_) from the A, B the QP declares to be
  /// integrator chains (OcpQp::dynamics; validate() checks the declaration).
  void loadChainCoefficients(const OcpQp& qp);

  /// out += A_k x + B_k u.
  template <typename VX, typename VU, typename Out>
  void dynamicsTimes(int k, const VX& x, const VU& u, Out& out) const {
    if (integrator_chain_) {
      const Chain& c = chain_[static_cast<std::size_t>(k)];
      const auto x0 = x.template segment<4>(0);
      const auto x1 = x.template segment<4>(4);
      const auto x2 = x.template segment<4>(8);
      const auto uu = u.template head<4>();
      out.template segment<4>(0) += x0 + c.a01 * x1 + c.a02 * x2 + c.b0 * uu;
      out.template segment<4>(4) += x1 + c.a12 * x2 + c.b1 * uu;
      out.template segment<4>(8) += x2 + c.b2 * uu;
    } else {
      sparseTimes(a_nonzeros_.stage(k), x, out);
      sparseTimes(b_nonzeros_.stage(k), u, out);
    }
  }

  /// outx += A_k' y, outu += B_k' y.
  template <typename V, typename OutX, typename OutU>
  void dynamicsTransposeTimes(int k, const V& y, OutX& outx, OutU& outu) const {
    if (integrator_chain_) {
      const Chain& c = chain_[static_cast<std::size_t>(k)];
      const auto y0 = y.template segment<4>(0);
      const auto y1 = y.template segment<4>(4);
      const auto y2 = y.template segment<4>(8);
      outx.template segment<4>(0) += y0;
      outx.template segment<4>(4) += c.a01 * y0 + y1;
      outx.template segment<4>(8) += c.a02 * y0 + c.a12 * y1 + y2;
      outu.template head<4>() += c.b0 * y0 + c.b1 * y1 + c.b2 * y2;
    } else {
      sparseTransposeTimes(a_nonzeros_.stage(k), y, outx);
      sparseTransposeTimes(b_nonzeros_.stage(k), y, outu);
    }
  }

  template <typename Mat>
  static void buildNonzeros(const Mat& m, StageLists<Nonzero>& nz) {
    for (int j = 0; j < m.cols(); ++j) {
      for (int i = 0; i < m.rows(); ++i) {
        if (m(i, j) != 0.0) nz.pushBack({i, j, m(i, j)});
      }
    }
  }

  /// gathered_(i) = a_i' w for every side, at the iterate (x, u) or the step (dx, du).
  void gatherSides(bool step);

  /// gathered_(i) = a_i' w for the sides of stage k alone (its [x; u; g] in stage_values_).
  void gatherStage(int k, bool step);

  /// sum over the sides of stage k of scatter_coefficient_(i) e_{flat(i)} in stage_sums_ (its
  /// [x; u; g]), then, with `rows`, the row entries pushed onto the [x; u] entries through C, D
  /// (only over the rows' nonzeros). Returns stage_sums_: valid until the next call. Each
  /// consumer scatters a stage just before it uses it, so the sums never leave the cache.
  const double* scatterStage(int k, bool rows);

  template <typename VX, typename VU>
  void subtractSums(int k, const double* sums, VX& outx, VU& outu) const {
    const int nx = dims_.nx[k], nu = dims_.nu[k];
    outx -= Eigen::Map<const VecX>(sums, nx);
    if (nu > 0) outu -= Eigen::Map<const VecU>(sums + nx, nu);
  }

  /// P_k = Q~_k (Q plus the box and row barrier terms), S~_k and R~_k, from the barrier weights
  /// in scatter_coefficient_.
  void assembleBarrierHessian(int k);

  void initialize(const OcpQp& qp, const IpmSettings& settings, const OcpQpSolution& sol,
                  bool warm);

  /// Internal <- user state order.
  template <typename V>
  void loadState(const Eigen::VectorXd& user, V& internal) const {
    if (integrator_chain_) {
      for (int i = 0; i < 12; ++i) internal(kChainPerm[i]) = user(i);
    } else {
      internal = user;
    }
  }

  /// User <- internal state order.
  template <typename V>
  void storeState(const V& internal, Eigen::VectorXd& user) const {
    if (integrator_chain_) {
      for (int i = 0; i < 12; ++i) user(i) = internal(kChainPerm[i]);
    } else {
      user = internal;
    }
  }

  /// `sides_gathered`: gathered_ already holds a_i'w for the current w (initialize() leaves
  /// it so), and the gather is skipped.
  void computeResiduals(bool sides_gathered);

  /// out += M v for a sparse stage matrix.
  template <typename V, typename Out>
  static void sparseTimes(typename StageLists<Nonzero>::Range nz, const V& v, Out& out) {
    for (const Nonzero& n : nz) out(n.row) += n.value * v(n.col);
  }

  /// out += M' v.
  template <typename V, typename Out>
  static void sparseTransposeTimes(typename StageLists<Nonzero>::Range nz, const V& v, Out& out) {
    for (const Nonzero& n : nz) out(n.col) += n.value * v(n.row);
  }

  void fillInfo(IpmInfo& info) const;

  /// The termination tests on the current residuals (docs/solver.md, "Termination"): true with
  /// `status` set when the iteration stops here.
  bool terminated(const IpmSettings& settings, int iteration, IpmStatus& status) const;
  /// Dynamics and inequality residuals within `factor` times their scaled tolerances.
  bool primalWithin(const IpmSettings& settings, double factor) const;
  /// Stationarity (stage and soft) within `factor` times its scaled tolerance.
  bool dualWithin(const IpmSettings& settings, double factor) const;

  /// 1/2 x'Qx + q'x + u'Sx + 1/2 u'Ru + r'u + the soft terms at the current iterate. On the
  /// dynamic-size kernel a product expression such as x.dot(Q * x) evaluates into a heap
  /// temporary, so the products go through newton_rhs_x_, newton_rhs_u_ (preallocated scratch of
  /// solveNewton, free here); the fixed-size kernel's temporaries live on the stack.
  double objective();

  bool allFinite() const;

  double maxDual() const;

  double maxPrimal() const;

  /// Barrier-augmented stage Hessians and the Riccati factorisation.
  bool factorise();

  /// Cholesky of Rbar_k (in L_k) with one shifted retry.
  bool factorRbar(int k);

  /// One Riccati step with the chain dynamics (internal order, 4-blocks): PA = P A is three
  /// block columns, A'(PA) three block rows, PB one block combination; Sbar' = S~' + A'(PB)
  /// (P symmetric) avoids forming B'PA.
  bool chainRiccatiStage(int k);

  /// Solves the Newton system for the current complementarity_rhs_, soft_complementarity_rhs_
  /// (complementarity targets) and recovers the inequality steps. The step of the dynamics
  /// multipliers (dpi_, a 12 x 12 product per stage) only when `multiplier_step`: the predictor
  /// needs the primal and side steps alone (step length, mu_aff, the second-order term).
  void solveNewton(bool multiplier_step);

  /// sum over the pairs of (lam + alpha dlam)(t + alpha dt) and (nu + alpha dnu)(s + alpha ds):
  /// the complementarity after a step of length alpha along the current step.
  double complementarityAfterStep(double alpha) const;

  /// min(cap, largest step keeping every slack and multiplier non-negative). A ratio -v/dv
  /// is only formed when v + alpha dv < 0 for the current alpha (rare, well predicted).
  double maxStep(double cap) const;

  void takeStep(double alpha);

  void writeSolution(OcpQpSolution& sol) const;

  OcpQpDims dims_;
  int N_;

  // Stage data (k = 0..N), in the solver's state order (the chain order on that path).
  std::vector<MatXX> Q_;
  std::vector<MatUX> S_;
  std::vector<MatUU> R_;
  std::vector<VecX> b_, q_;
  std::vector<VecU> r_;
  std::vector<char>
      has_cross_term_;  ///< per stage: S_k has a nonzero (else its products are skipped)
  /// Per stage: S~_k is +0 in every entry (S_k all +0, no row with an input entry): St_ is left
  /// unused and W starts from zero.
  std::vector<char> zero_cross_block_;
  /// Nonzeros of A_k, B_k (general path only) and of the live general rows over [x; u].
  StageLists<Nonzero> a_nonzeros_, b_nonzeros_, row_nonzeros_;
  /// Per stage: [begin, end) of each row's nonzeros in row_nonzeros_ (index = row, positions
  /// within the stage's list), and the nonzeros ordered by column in column_nonzeros_ with their
  /// spans (index = column of [x; u]).
  StageLists<Span> row_spans_, column_spans_;
  StageLists<Nonzero> column_nonzeros_;
  std::vector<int> column_counts_;  ///< counting-sort scratch, max(nx + nu) + 1
  /// Per stage and row: its position in idxs, or -1; stage k's rows start at row_begin_[k].
  std::vector<int> row_soft_index_, row_begin_;
  /// The integrator-chain path is on for this solve; chain_ holds each stage's A, B.
  bool integrator_chain_ = false;
  std::vector<Chain> chain_;

  // Primal-dual iterate and Newton step of the stage variables.
  std::vector<VecX> x_, pi_, dx_, dpi_;
  std::vector<VecU> u_, du_;

  // Residuals (computeResiduals): stationarity in x_k and u_k (the Newton right-hand side
  // before the eliminated side terms), and e_k = A x_k + B u_k + b - x_{k+1}.
  std::vector<VecX> stationarity_x_, dynamics_residual_;
  std::vector<VecU> stationarity_u_;

  // Riccati factorisation (factorise) and the two solves (solveNewton).
  /// P_k: starts as the barrier-augmented Q~_k, becomes the cost-to-go Hessian.
  std::vector<MatXX> P_;
  /// P_{k+1} A_k (general path; the chain path keeps G = P A here) and P_{k+1} B_k: used only
  /// within stage k's Riccati step. The fixed-size kernel keeps one of each (scratchStage), a
  /// fifth less memory per stage; the dynamic kernel one per stage, since its stage sizes may
  /// differ and a resize would allocate.
  std::vector<MatXX> PA_;
  std::vector<MatXU> PB_;
  /// Index of stage k's scratch in PA_, PB_, rbar_backup_, St_, Rt_, newton_rhs_x_,
  /// newton_rhs_u_, phat_.
  static int scratchStage(int k) { return NX == Eigen::Dynamic ? k : 0; }
  /// S~_k: S_k plus the row barrier terms, and R~_k: R_k plus the box and row barrier terms.
  /// Assembled just before stage k's Riccati step, which alone reads them: indexed by
  /// scratchStage(k).
  std::vector<MatUX> St_;
  std::vector<MatUU> Rt_;
  /// Cholesky factor of Rbar_k = R~ + B'PB (lower triangle), and the reciprocals of its
  /// diagonal (the triangular solves multiply by them).
  std::vector<MatUU> L_;
  std::vector<VecU> cholesky_reciprocal_diagonal_;
  /// Rbar_k as it was before its Cholesky: the retry with a diagonal shift starts from it.
  std::vector<MatUU> rbar_backup_;  ///< indexed by scratchStage(k)
  std::vector<MatXU> Wt_;  ///< W_k' = (L^{-1} Sbar_k)', kept transposed (contiguous columns)
  /// P_{k+1} e_k: the same in the predictor and the corrector solve, formed once per factorisation.
  std::vector<VecX> hessian_times_residual_;
  /// Newton right-hand sides g_x, g_u: the stationarity residual minus the eliminated side terms.
  /// Used only within one stage of the backward sweep: indexed by scratchStage(k).
  std::vector<VecX> newton_rhs_x_;
  std::vector<VecU> newton_rhs_u_;
  std::vector<VecX> p_;     ///< linear term of the cost-to-go (backward sweep)
  std::vector<VecX> phat_;  ///< p_{k+1} + P_{k+1} e_k, indexed by scratchStage(k)
  std::vector<VecU> v_;     ///< L^{-1} (g_u + B' phat): the feed-forward of the input step

  // Sides (finite bound sides, flat: [0, mh_) hard, [mh_, m_) soft; docs/solver.md "Sides").
  /// Stage k's segment [x; u; g] (g = row values) has length stage_offset_[k+1] - stage_offset_[k].
  std::vector<int> stage_offset_;
  /// Stage k's hard sides are [hard_begin_[k], hard_begin_[k+1]), its soft ones
  /// [soft_begin_[k], soft_begin_[k+1]).
  std::vector<int> hard_begin_, soft_begin_;
  Eigen::VectorXd stage_values_;  ///< one stage's [x; u; g] (gatherStage), longest stage
  Eigen::VectorXd stage_sums_;    ///< one stage's sum_i c_i a_i (scatterStage), longest stage
  List<Side> sides_;
  List<int> flat_;  ///< per side: its entry of its stage's segment [x; u; g]
  int m_ = 0;       ///< sides
  int mh_ = 0;      ///< hard sides: [0, mh_) hard, [mh_, m_) soft
  int pairs_ = 0;   ///< complementarity pairs: mh_ + 2 (m_ - mh_)
  /// Per side: slack t (sign a'w - beta + s - t = 0), multiplier lam, soft slack s and its
  /// multiplier nu, and their Newton steps.
  Eigen::VectorXd t_, lam_, s_, nu_, dt_, dlam_, ds_, dnu_;
  /// Per side: sign (+1 lower, -1 upper), beta (lb, or -ub), soft weights z, Z.
  Eigen::VectorXd sign_, beta_, z_, Z_;
  Eigen::VectorXd gathered_;  ///< a_i' w (or a_i' dw) per side, from gatherSides
  /// Per side, the coefficient c_i that scatterStage spreads as sum_i c_i a_i.
  Eigen::VectorXd scatter_coefficient_;
  Eigen::VectorXd inequality_residual_;         ///< r_p = sign a'w - beta + s - t
  Eigen::VectorXd soft_stationarity_residual_;  ///< r_s = z + Z s - lam - nu (soft sides)
  /// Barrier weight d (hard: lam / t; soft: 1 / (1 / zeta + t / lam)) and sign * d.
  Eigen::VectorXd barrier_weight_, signed_barrier_weight_;
  Eigen::VectorXd inv_lam_, inv_s_, inv_zeta_;  ///< 1 / lam, 1 / s, 1 / zeta, zeta = Z + nu / s
  /// Complementarity right-hand sides of the current solve: lam t (- target, + the
  /// second-order term in the corrector), and the same for nu s.
  Eigen::VectorXd complementarity_rhs_, soft_complementarity_rhs_;
  /// The eliminated side terms rho = -r_p - rc / lam (+ (r_s + rc_s / s) / zeta for soft sides),
  /// and the soft part (r_s + rc_s / s) alone.
  Eigen::VectorXd eliminated_rhs_, soft_eliminated_rhs_;

  // Residual norms (unscaled) and the data scales of the termination tests.
  double res_stat_ = 0.0, res_stat_w_ = 0.0, res_stat_s_ = 0.0, res_eq_ = 0.0, res_ineq_ = 0.0,
         mu_ = 0.0;
  double scale_stat_ = 1.0, scale_soft_ = 1.0, scale_dual_ = 1.0, scale_eq_ = 1.0,
         scale_ineq_ = 1.0, scale_primal_ = 1.0;
};

}  // namespace cmpcc::detail
