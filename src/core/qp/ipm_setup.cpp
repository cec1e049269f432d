// Kernel memory and the per-solve problem load (docs/solver.md, "Sides", "Integrator-chain
// path"). The constructor sizes every buffer for the dims, once: solve() never allocates (the
// lists have a fixed capacity). loadProblem copies the stage data, permuted to the chain order
// when that path is on, lists the nonzeros of A, B and of the general rows (S = 0 and padding
// rows are skipped, their products would add exact zeros) and the finite bound sides, hard ones
// first; writeSolution maps the sides back to the user's fields. The row Hessian products
// d a_j a_l are formed where they are used (assembleBarrierHessian): listing them here cost
// more than the multiplication they saved, and their lists were the largest per-stage memory.

#include "ipm_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace cmpcc::detail {

namespace {

/// Resizes dynamic-size storage; fixed-size storage keeps its compile-time size (the terminal
/// stage of the fixed kernel has nu = 0 and simply leaves its input blocks unused).
template <typename M>
void sizeMatrix(M& m, Eigen::Index rows, Eigen::Index cols) {
  if constexpr (M::SizeAtCompileTime == Eigen::Dynamic) m.resize(rows, cols);
  m.setZero();
}

/// True when every bit of the n doubles is 0, i.e. every entry is +0.
bool allBitsClear(const double* values, Eigen::Index n) {
  std::uint64_t bits = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    std::uint64_t word;
    std::memcpy(&word, values + i, sizeof word);
    bits |= word;
  }
  return bits == 0;
}

}  // namespace

template <int NX, int NU>
IpmKernel<NX, NU>::IpmKernel(const OcpQpDims& dims) : dims_(dims), N_(dims.N) {
  const auto stages = static_cast<std::size_t>(N_) + 1;
  auto sizeAll = [&](auto& v, auto rows, auto cols) {
    v.resize(stages);
    for (std::size_t k = 0; k < stages; ++k) sizeMatrix(v[k], rows(k), cols(k));
  };
  auto nxk = [&](std::size_t k) { return dims_.nx[k]; };
  auto nxk1 = [&](std::size_t k) { return k < stages - 1 ? dims_.nx[k + 1] : dims_.nx[k]; };
  auto nuk = [&](std::size_t k) { return dims_.nu[k]; };
  auto one = [](std::size_t) { return 1; };
  sizeAll(b_, nxk1, one);
  sizeAll(Q_, nxk, nxk);
  sizeAll(S_, nuk, nxk);
  sizeAll(R_, nuk, nuk);
  sizeAll(q_, nxk, one);
  sizeAll(r_, nuk, one);
  sizeAll(x_, nxk, one);
  sizeAll(u_, nuk, one);
  sizeAll(pi_, nxk1, one);
  sizeAll(dx_, nxk, one);
  sizeAll(du_, nuk, one);
  sizeAll(dpi_, nxk1, one);
  sizeAll(stationarity_x_, nxk, one);
  sizeAll(stationarity_u_, nuk, one);
  sizeAll(dynamics_residual_, nxk1, one);
  sizeAll(newton_rhs_x_, nxk, one);
  sizeAll(newton_rhs_u_, nuk, one);
  sizeAll(St_, nuk, nxk);
  sizeAll(Rt_, nuk, nuk);
  sizeAll(P_, nxk, nxk);
  sizeAll(p_, nxk, one);
  sizeAll(L_, nuk, nuk);
  sizeAll(rbar_backup_, nuk, nuk);
  sizeAll(Wt_, nxk, nuk);
  sizeAll(v_, nuk, one);
  sizeAll(cholesky_reciprocal_diagonal_, nuk, one);
  sizeAll(PA_, nxk, nxk);  // P_{k+1} A_k is nx[k+1] x nx[k]; resized below
  sizeAll(PB_, nxk, nuk);
  sizeAll(phat_, nxk1, one);
  sizeAll(hessian_times_residual_, nxk1, one);
  for (std::size_t k = 0; k < stages; ++k) {
    sizeMatrix(PA_[k], nxk1(k), nxk(k));
    sizeMatrix(PB_[k], nxk1(k), nuk(k));
  }
  if constexpr (NX != Eigen::Dynamic) {
    PA_.resize(1);
    PB_.resize(1);
    rbar_backup_.resize(1);
    newton_rhs_x_.resize(1);
    newton_rhs_u_.resize(1);
    phat_.resize(1);
    St_.resize(1);
    Rt_.resize(1);
  }
  chain_.assign(stages, Chain{0.0, 0.0, 0.0, 0.0, 0.0, 0.0});
  has_cross_term_.assign(stages, 1);
  zero_cross_block_.assign(stages, 0);
  row_begin_.assign(stages + 1, 0);
  stage_offset_.assign(stages + 1, 0);
  hard_begin_.assign(stages + 1, 0);
  soft_begin_.assign(stages + 1, 0);
  int maxColumns = 0;
  for (std::size_t k = 0; k < stages; ++k) {
    maxColumns = std::max(maxColumns, dims_.nx[k] + dims_.nu[k]);
  }
  column_counts_.assign(static_cast<std::size_t>(maxColumns) + 1, 0);
  std::size_t sides = 0, stateNonzeros = 0, inputNonzeros = 0, rowNonzeros = 0, rows = 0,
              columns = 0;
  for (std::size_t k = 0; k < stages; ++k) {
    const int nx = dims_.nx[k], nu = dims_.nu[k], ng = dims_.ng[k];
    stateNonzeros += static_cast<std::size_t>(nxk1(k) * nx);
    inputNonzeros += static_cast<std::size_t>(nxk1(k) * nu);
    rowNonzeros += static_cast<std::size_t>(ng * (nx + nu));
    rows += static_cast<std::size_t>(ng);
    columns += static_cast<std::size_t>(nx + nu);
    row_begin_[k + 1] = row_begin_[k] + ng;
    stage_offset_[k + 1] = stage_offset_[k] + nx + nu + ng;
    sides += 2 * static_cast<std::size_t>(dims_.nbx[k] + dims_.nbu[k] + ng);
  }
  row_soft_index_.assign(rows, -1);
  a_nonzeros_.reserve(stateNonzeros, stages);
  b_nonzeros_.reserve(inputNonzeros, stages);
  row_nonzeros_.reserve(rowNonzeros, stages);
  column_nonzeros_.reserve(rowNonzeros, stages);
  row_spans_.reserve(rows, stages);
  column_spans_.reserve(columns, stages);
  sides_.reserve(sides);
  flat_.reserve(sides);
  const auto cap = static_cast<Eigen::Index>(sides);
  for (Eigen::VectorXd* v : {&t_,
                             &lam_,
                             &s_,
                             &nu_,
                             &dt_,
                             &dlam_,
                             &ds_,
                             &dnu_,
                             &inequality_residual_,
                             &soft_stationarity_residual_,
                             &barrier_weight_,
                             &signed_barrier_weight_,
                             &eliminated_rhs_,
                             &soft_eliminated_rhs_,
                             &complementarity_rhs_,
                             &soft_complementarity_rhs_,
                             &inv_lam_,
                             &inv_s_,
                             &inv_zeta_,
                             &sign_,
                             &beta_,
                             &z_,
                             &Z_,
                             &gathered_,
                             &scatter_coefficient_}) {
    *v = Eigen::VectorXd::Zero(cap);
  }
  int longestStage = 0;
  for (std::size_t k = 0; k < stages; ++k) {
    longestStage = std::max(longestStage, stage_offset_[k + 1] - stage_offset_[k]);
  }
  stage_values_ = Eigen::VectorXd::Zero(longestStage);
  stage_sums_ = Eigen::VectorXd::Zero(longestStage);
}

template <int NX, int NU>
bool IpmKernel<NX, NU>::loadProblem(const OcpQp& qp) {
  bool consistent = true;
  sides_.clear();
  flat_.clear();
  double maxLinear = 0.0, maxSoft = 0.0, maxEq = 0.0, maxBound = 0.0;
  for (int i = 0; i < qp.x0.size(); ++i) maxEq = std::max(maxEq, std::abs(qp.x0(i)));
  for (int k = 0; k <= N_; ++k) {
    const int nx = dims_.nx[k], nu = dims_.nu[k], ng = dims_.ng[k];
    a_nonzeros_.startStage(k);
    b_nonzeros_.startStage(k);
    if (integrator_chain_) {
      // Internal chain order: permute the state-indexed data once here.
      if (k < N_) {
        for (int i = 0; i < nx; ++i) b_[k](kChainPerm[i]) = qp.b[k](i);
      }
      for (int j = 0; j < nx; ++j) {
        const int pj = kChainPerm[j];
        for (int i = 0; i < nx; ++i) Q_[k](kChainPerm[i], pj) = qp.Q[k](i, j);
        q_[k](pj) = qp.q[k](j);
        if (nu > 0) S_[k].col(pj) = qp.S[k].col(j);
      }
    } else {
      if (k < N_) {
        b_[k] = qp.b[k];
        buildNonzeros(qp.A[k], a_nonzeros_);
        buildNonzeros(qp.B[k], b_nonzeros_);
      }
      Q_[k] = qp.Q[k];
      q_[k] = qp.q[k];
      if (nu > 0) S_[k] = qp.S[k];
    }
    if (k < N_ && b_[k].size() > 0) maxEq = std::max(maxEq, b_[k].cwiseAbs().maxCoeff());
    if (nu > 0) {
      R_[k] = qp.R[k];
      r_[k] = qp.r[k];
    }
    // S = 0 (CMPCC): its products add exact zeros, skip them. All bits clear means +0 in
    // every entry (the common case, and cheaper to test than the values).
    const bool s_all_positive_zero = allBitsClear(S_[k].data(), S_[k].size());
    has_cross_term_[static_cast<std::size_t>(k)] =
        nu > 0 && !s_all_positive_zero && !S_[k].isZero(0.0);
    if (k > 0 && nx > 0) maxLinear = std::max(maxLinear, q_[k].cwiseAbs().maxCoeff());
    if (nu > 0) maxLinear = std::max(maxLinear, r_[k].cwiseAbs().maxCoeff());

    // General rows: nonzeros over the stacked stage vector [x; u].
    auto& nz = row_nonzeros_;
    nz.startStage(k);
    int* soft = row_soft_index_.data() + row_begin_[static_cast<std::size_t>(k)];
    std::fill(soft, soft + ng, -1);
    for (int s = 0; s < dims_.ns[k]; ++s) soft[qp.idxs[k][s]] = s;
    // Each live row gets a span, an empty one when all its coefficients are zero: the gather
    // then writes every row value a side can refer to, and never clears the row part.
    row_spans_.startStage(k);
    bool inputs_in_rows = false;
    for (int i = 0; i < ng; ++i) {
      const double lo = qp.lg[k](i), hi = qp.ug[k](i);
      // Rows with both sides infinite (padding) carry no side: skip their nonzeros so the
      // per-iteration row products never touch them.
      if (!std::isfinite(lo) && !std::isfinite(hi)) continue;
      const int begin = nz.size(k);
      for (int j = 0; j < nx; ++j) {
        if (qp.C[k](i, j) != 0.0) nz.pushBack({i, px(j), qp.C[k](i, j)});
      }
      const int middle = nz.size(k);
      for (int j = 0; j < nu; ++j) {
        if (qp.D[k](i, j) != 0.0) nz.pushBack({i, nx + j, qp.D[k](i, j)});
      }
      const int end = nz.size(k);
      row_spans_.pushBack({i, begin, end, middle});
      inputs_in_rows = inputs_in_rows || middle < end;
    }
    // S~ = S + the rows' (state, input) terms is +0 everywhere when S is all +0 (bit for bit)
    // and no row touches an input (CMPCC): the factorisation then starts W from zero and never
    // reads or writes S~.
    zero_cross_block_[static_cast<std::size_t>(k)] =
        nu > 0 && s_all_positive_zero && !inputs_in_rows;
    column_nonzeros_.startStage(k);
    column_spans_.startStage(k);
    // Counting sort by column (stable: rows stay in order within a column).
    int* count = column_counts_.data();
    std::fill(count, count + nx + nu + 1, 0);
    for (const Nonzero& n : nz.stage(k)) ++count[n.col + 1];
    for (int col = 0; col < nx + nu; ++col) count[col + 1] += count[col];
    for (int col = 0; col < nx + nu; ++col) {
      if (count[col + 1] > count[col]) column_spans_.pushBack({col, count[col], count[col + 1]});
    }
    Nonzero* sorted = column_nonzeros_.grow(static_cast<std::size_t>(nz.size(k)));
    for (const Nonzero& n : nz.stage(k)) sorted[count[n.col]++] = n;
  }
  // Sides: every hard side of every stage first, then every soft side, so that the
  // per-iteration side loops are two contiguous, branch-free, vectorisable ranges. Each stage's
  // hard sides and its soft sides are contiguous runs too (hard_begin_, soft_begin_): the
  // per-stage gather and scatter walk just those two.
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) mh_ = static_cast<int>(sides_.size());
    std::vector<int>& stageBegin = pass == 0 ? hard_begin_ : soft_begin_;
    for (int k = 0; k <= N_; ++k) {
      const int nx = dims_.nx[k], nu = dims_.nu[k], ng = dims_.ng[k];
      stageBegin[static_cast<std::size_t>(k)] = static_cast<int>(sides_.size());
      auto add = [&](const Side& side, int local, double beta, double z, double Z) {
        const auto i = static_cast<Eigen::Index>(sides_.size());
        sign_(i) = side.lower ? 1.0 : -1.0;
        beta_(i) = beta;
        z_(i) = z;
        Z_(i) = Z;
        sides_.pushBack(side);
        flat_.pushBack(local);
      };
      if (pass == 0) {
        auto addBox = [&](int kind, const std::vector<int>& idx, const Eigen::VectorXd& lb,
                          const Eigen::VectorXd& ub, int offset) {
          // Lower sides, then upper sides: the two sides of one box are not adjacent, so
          // the scatter loops do not add to one entry back to back (store-to-load stalls).
          for (std::size_t j = 0; j < idx.size(); ++j) {
            const auto jj = static_cast<Eigen::Index>(j);
            if (lb(jj) > ub(jj)) consistent = false;
            if (std::isfinite(lb(jj))) {
              const int index = kind == Side::kStateBox ? px(idx[j]) : idx[j];
              add({kind, k, static_cast<int>(j), -1, true}, offset + index, lb(jj), 0.0, 0.0);
              maxBound = std::max(maxBound, std::abs(lb(jj)));
            }
          }
          for (std::size_t j = 0; j < idx.size(); ++j) {
            const auto jj = static_cast<Eigen::Index>(j);
            if (std::isfinite(ub(jj))) {
              const int index = kind == Side::kStateBox ? px(idx[j]) : idx[j];
              add({kind, k, static_cast<int>(j), -1, false}, offset + index, -ub(jj), 0.0, 0.0);
              maxBound = std::max(maxBound, std::abs(ub(jj)));
            }
          }
        };
        addBox(Side::kStateBox, qp.idxbx[k], qp.lbx[k], qp.ubx[k], 0);
        addBox(Side::kInputBox, qp.idxbu[k], qp.lbu[k], qp.ubu[k], nx);
      }
      const int* soft = row_soft_index_.data() + row_begin_[static_cast<std::size_t>(k)];
      for (int i = 0; i < ng; ++i) {
        const int sp = soft[i];
        if ((sp >= 0) != (pass == 1)) continue;
        const double z = sp >= 0 ? qp.zs[k](sp) : 0.0;
        const double Z = sp >= 0 ? qp.Zs[k](sp) : 0.0;
        if (sp >= 0) maxSoft = std::max(maxSoft, z);
        const double lo = qp.lg[k](i), hi = qp.ug[k](i);
        if (sp < 0 && lo > hi) consistent = false;
        if (std::isfinite(lo)) {
          add({Side::kGeneral, k, i, sp, true}, nx + nu + i, lo, z, Z);
          maxBound = std::max(maxBound, std::abs(lo));
        }
        if (std::isfinite(hi)) {
          add({Side::kGeneral, k, i, sp, false}, nx + nu + i, -hi, z, Z);
          maxBound = std::max(maxBound, std::abs(hi));
        }
      }
    }
    stageBegin[static_cast<std::size_t>(N_) + 1] = static_cast<int>(sides_.size());
  }
  m_ = static_cast<int>(sides_.size());
  pairs_ = mh_ + 2 * (m_ - mh_);
  scale_stat_ = 1.0 + maxLinear;
  scale_soft_ = 1.0 + maxSoft;
  scale_dual_ = 1.0 + std::max(maxLinear, maxSoft);
  scale_eq_ = 1.0 + maxEq;
  scale_ineq_ = 1.0 + maxBound;
  scale_primal_ = 1.0 + std::max(maxBound, maxEq);
  return consistent;
}

template <int NX, int NU>
void IpmKernel<NX, NU>::writeSolution(OcpQpSolution& sol) const {
  for (int k = 0; k <= N_; ++k) {
    storeState(x_[k], sol.x[k]);
    if (dims_.nu[k] > 0) sol.u[k] = u_[k];
    if (k < N_) storeState(pi_[k], sol.pi[k]);
    // Entries without a finite side keep multiplier (and soft slack) 0.
    sol.lam_lbx[k].setZero();
    sol.lam_ubx[k].setZero();
    sol.lam_lbu[k].setZero();
    sol.lam_ubu[k].setZero();
    sol.lam_lg[k].setZero();
    sol.lam_ug[k].setZero();
    sol.sl[k].setZero();
    sol.su[k].setZero();
    sol.nu_sl[k].setZero();
    sol.nu_su[k].setZero();
    // The stage's multiplier fields by side kind and lower/upper, as the starting point reads them.
    double* multiplier[3][2] = {{sol.lam_lbx[k].data(), sol.lam_ubx[k].data()},
                                {sol.lam_lbu[k].data(), sol.lam_ubu[k].data()},
                                {sol.lam_lg[k].data(), sol.lam_ug[k].data()}};
    const auto stage = static_cast<std::size_t>(k);
    for (int i = hard_begin_[stage]; i < hard_begin_[stage + 1]; ++i) {
      const Side& sd = sides_[static_cast<std::size_t>(i)];
      multiplier[sd.kind][sd.lower ? 0 : 1][sd.slot] = lam_(i);
    }
    for (int i = soft_begin_[stage]; i < soft_begin_[stage + 1]; ++i) {
      const Side& sd = sides_[static_cast<std::size_t>(i)];
      multiplier[sd.kind][sd.lower ? 0 : 1][sd.slot] = lam_(i);
      (sd.lower ? sol.sl : sol.su)[k](sd.soft) = s_(i);
      (sd.lower ? sol.nu_sl : sol.nu_su)[k](sd.soft) = nu_(i);
    }
  }
}

// The two kernels IpmWorkspace instantiates.
template IpmKernel<12, 4>::IpmKernel(const OcpQpDims& dims);
template bool IpmKernel<12, 4>::loadProblem(const OcpQp& qp);
template void IpmKernel<12, 4>::writeSolution(OcpQpSolution& sol) const;
template IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::IpmKernel(const OcpQpDims& dims);
template bool IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::loadProblem(const OcpQp& qp);
template void IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::writeSolution(OcpQpSolution& sol) const;

}  // namespace cmpcc::detail
