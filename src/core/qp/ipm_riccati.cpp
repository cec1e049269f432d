// The Newton system (docs/solver.md, "Algorithm" steps 2-5): barrier weights (one division per
// pair), barrier-augmented stage Hessians assembled into P_k, the backward Riccati recursion
// over the nonzero lists of A and B (general dynamics), and the two solves per iteration with
// the same factors (backward sweep of the linear term, forward roll-out, bound steps). The
// integrator-chain stage is in ipm_chain.cpp; everything else is shared by both paths.

#include "ipm_kernel.hpp"

#include <algorithm>
#include <cmath>

#include "dense_cholesky.hpp"

namespace cmpcc::detail {

template <int NX, int NU>
bool IpmKernel<NX, NU>::factorise() {
  // Barrier weights: hard d = lam / t; soft zeta = Z + nu / s, d = 1 / (1 / zeta + t / lam).
  // One division per pair (divisions bound this loop): hard 1 / (lam t) gives 1 / lam and
  // d = lam^2 / (lam t); soft 1 / (lam s) gives 1 / lam and 1 / s. One pass over each side range
  // writes every per-side factor (Eigen expressions made one pass per factor, eight in all).
  {
    const double* lam = lam_.data();
    const double* t = t_.data();
    const double* s = s_.data();
    const double* nu = nu_.data();
    const double* Z = Z_.data();
    const double* sign = sign_.data();
    double* inv_lam = inv_lam_.data();
    double* inv_s = inv_s_.data();
    double* inv_zeta = inv_zeta_.data();
    double* weight = barrier_weight_.data();
    double* signed_weight = signed_barrier_weight_.data();
    double* coefficient = scatter_coefficient_.data();
    for (int i = 0; i < mh_; ++i) {
      const double r = 1.0 / (lam[i] * t[i]);
      inv_lam[i] = t[i] * r;
      const double d = lam[i] * lam[i] * r;
      weight[i] = d;
      signed_weight[i] = sign[i] * d;
      coefficient[i] = d;
    }
    for (int i = mh_; i < m_; ++i) {
      const double r = 1.0 / (lam[i] * s[i]);
      const double il = s[i] * r;
      const double is = lam[i] * r;
      inv_lam[i] = il;
      inv_s[i] = is;
      const double iz = 1.0 / (Z[i] + nu[i] * is);
      inv_zeta[i] = iz;
      const double d = 1.0 / (iz + t[i] * il);
      weight[i] = d;
      signed_weight[i] = sign[i] * d;
      coefficient[i] = d;
    }
  }
  assembleBarrierHessian(N_);
  for (int k = N_ - 1; k >= 0; --k) {
    assembleBarrierHessian(k);
    const auto& P1 = P_[k + 1];
    // P_{k+1} e_k is the same in the predictor and the corrector solve.
    hessian_times_residual_[k].noalias() = P1.lazyProduct(dynamics_residual_[k]);
    if (integrator_chain_) {
      if (!chainRiccatiStage(k)) return false;
      continue;
    }
    auto& PA = PA_[static_cast<std::size_t>(scratchStage(k))];
    auto& PB = PB_[static_cast<std::size_t>(scratchStage(k))];
    PA.setZero();
    PB.setZero();
    for (const Nonzero& n : a_nonzeros_.stage(k)) PA.col(n.col) += n.value * P1.col(n.row);
    for (const Nonzero& n : b_nonzeros_.stage(k)) PB.col(n.col) += n.value * P1.col(n.row);
    auto& L = L_[k];
    // W is kept transposed (nx x nu, column-major): the triangular solve, W'W and the
    // products with W then run over contiguous columns.
    auto& Wt = Wt_[k];
    L = Rt_[static_cast<std::size_t>(scratchStage(k))];
    if (zero_cross_block_[static_cast<std::size_t>(k)]) {
      Wt.setZero();
    } else {
      Wt = St_[static_cast<std::size_t>(scratchStage(k))].transpose();
    }
    for (const Nonzero& n : b_nonzeros_.stage(k)) {
      L.row(n.col) += n.value * PB.row(n.row);
      Wt.col(n.col) += n.value * PA.row(n.row).transpose();
    }
    if (!factorRbar(k)) return false;
    lowerSolveColumnsInPlace(L, cholesky_reciprocal_diagonal_[k], Wt);
    if (k > 0) {
      auto& P = P_[k];
      for (const Nonzero& n : a_nonzeros_.stage(k)) P.row(n.col) += n.value * PA.row(n.row);
      P.noalias() -= Wt.lazyProduct(Wt.transpose());
    }
  }
  return true;
}

template <int NX, int NU>
void IpmKernel<NX, NU>::assembleBarrierHessian(int k) {
  const int nx = dims_.nx[k], nu = dims_.nu[k];
  // Diagonal terms d e e' of the boxes and the row weights, through the stage's sums.
  const double* acc = scatterStage(k, false);
  // The barrier-augmented Q~ is assembled straight into P_k, which the Riccati recursion
  // starts from (P_k = Q~_k + A'PA - W'W), saving a 12 x 12 copy per stage.
  P_[k] = Q_[k];
  P_[k].diagonal() += Eigen::Map<const VecX>(acc, nx);
  MatUX& cross = St_[static_cast<std::size_t>(scratchStage(k))];
  MatUU& inputs = Rt_[static_cast<std::size_t>(scratchStage(k))];
  if (nu > 0) {
    if (!zero_cross_block_[static_cast<std::size_t>(k)]) cross = S_[k];
    inputs = R_[k];
    inputs.diagonal() += Eigen::Map<const VecU>(acc + nx, nu);
  }
  // Rows: d_row * (a_j a_l) over each row's pairs of nonzeros: its state pairs into P, its
  // (state, input) pairs into S~, its input pairs into R~.
  const double* rowD = acc + nx + nu;
  const Nonzero* nz = row_nonzeros_.data(k);
  double* P = P_[k].data();
  double* St = nu > 0 ? cross.data() : nullptr;
  double* Rt = nu > 0 ? inputs.data() : nullptr;
  for (const Span& row : row_spans_.stage(k)) {
    const double d = rowD[row.index];
    for (int a = row.begin; a < row.middle; ++a) {
      const Nonzero& na = nz[a];
      for (int c = row.begin; c < row.middle; ++c) {
        P[na.col + nx * nz[c].col] += d * (na.value * nz[c].value);
      }
      for (int c = row.middle; c < row.end; ++c) {
        St[(nz[c].col - nx) + nu * na.col] += d * (na.value * nz[c].value);
      }
    }
    for (int a = row.middle; a < row.end; ++a) {
      const Nonzero& na = nz[a];
      for (int c = row.middle; c < row.end; ++c) {
        Rt[(na.col - nx) + nu * (nz[c].col - nx)] += d * (na.value * nz[c].value);
      }
    }
  }
}

template <int NX, int NU>
bool IpmKernel<NX, NU>::factorRbar(int k) {
  auto& L = L_[k];
  auto& backup = rbar_backup_[static_cast<std::size_t>(scratchStage(k))];
  backup = L;
  if (choleskyInPlace(L, cholesky_reciprocal_diagonal_[k])) return true;
  // Cancellation in P = Qbar - W'W (barrier weights of 1e12 and more late in the solve)
  // can leave Rbar numerically indefinite: retry once with a small diagonal shift.
  L = backup;
  const double shift = 1e-9 * (1.0 + backup.diagonal().cwiseAbs().maxCoeff());
  L.diagonal().array() += shift;
  return choleskyInPlace(L, cholesky_reciprocal_diagonal_[k]);
}

template <int NX, int NU>
void IpmKernel<NX, NU>::solveNewton(bool multiplier_step) {
  // Eliminated inequality terms: rho = -rp - rc1 / lam (+ (rs + rc2 / s) / zeta if soft);
  // the gradient gets - sum_i sign_i d_i rho_i a_i. One pass per side range.
  {
    const double* rp = inequality_residual_.data();
    const double* rc = complementarity_rhs_.data();
    const double* rs = soft_stationarity_residual_.data();
    const double* rcs = soft_complementarity_rhs_.data();
    const double* inv_lam = inv_lam_.data();
    const double* inv_s = inv_s_.data();
    const double* inv_zeta = inv_zeta_.data();
    const double* signed_weight = signed_barrier_weight_.data();
    double* rho = eliminated_rhs_.data();
    double* rho_soft = soft_eliminated_rhs_.data();
    double* coefficient = scatter_coefficient_.data();
    for (int i = 0; i < mh_; ++i) {
      const double e = -rp[i] - rc[i] * inv_lam[i];
      rho[i] = e;
      coefficient[i] = signed_weight[i] * e;
    }
    for (int i = mh_; i < m_; ++i) {
      const double soft = rs[i] + rcs[i] * inv_s[i];
      rho_soft[i] = soft;
      const double e = (-rp[i] - rc[i] * inv_lam[i]) + soft * inv_zeta[i];
      rho[i] = e;
      coefficient[i] = signed_weight[i] * e;
    }
  }
  // Newton right-hand sides g = stationarity - sum_i c_i a_i, each stage's formed as the backward
  // sweep reaches it, into stage scratch (one copy in the fixed-size kernel, see scratchStage).
  auto formRhs = [this](int k) {
    const double* sums = scatterStage(k, true);
    const auto scratch = static_cast<std::size_t>(scratchStage(k));
    newton_rhs_x_[scratch] = stationarity_x_[k];
    if (dims_.nu[k] > 0) newton_rhs_u_[scratch] = stationarity_u_[k];
    subtractSums(k, sums, newton_rhs_x_[scratch], newton_rhs_u_[scratch]);
  };

  // Backward sweep of the linear term.
  formRhs(N_);
  p_[N_] = newton_rhs_x_[static_cast<std::size_t>(scratchStage(N_))];
  for (int k = N_ - 1; k >= 0; --k) {
    formRhs(k);
    const auto scratch = static_cast<std::size_t>(scratchStage(k));
    const auto& rhs_x = newton_rhs_x_[scratch];
    auto& phat = phat_[scratch];
    phat = p_[k + 1] + hessian_times_residual_[k];
    auto& v = v_[k];
    v = newton_rhs_u_[scratch];
    if (integrator_chain_) {
      const Chain& c = chain_[static_cast<std::size_t>(k)];
      v += c.b0 * phat.template segment<4>(0) + c.b1 * phat.template segment<4>(4) +
           c.b2 * phat.template segment<4>(8);
      lowerSolveInPlace(L_[k], cholesky_reciprocal_diagonal_[k], v);
      if (k > 0) {
        auto& p = p_[k];
        const auto h0 = phat.template segment<4>(0);
        const auto h1 = phat.template segment<4>(4);
        const auto h2 = phat.template segment<4>(8);
        p.template segment<4>(0) = rhs_x.template segment<4>(0) + h0;
        p.template segment<4>(4) = rhs_x.template segment<4>(4) + c.a01 * h0 + h1;
        p.template segment<4>(8) = rhs_x.template segment<4>(8) + c.a02 * h0 + c.a12 * h1 + h2;
        p.noalias() -= Wt_[k].lazyProduct(v);
      }
      continue;
    }
    sparseTransposeTimes(b_nonzeros_.stage(k), phat, v);
    lowerSolveInPlace(L_[k], cholesky_reciprocal_diagonal_[k], v);
    if (k > 0) {
      p_[k] = rhs_x;
      sparseTransposeTimes(a_nonzeros_.stage(k), phat, p_[k]);
      p_[k].noalias() -= Wt_[k].lazyProduct(v);
    }
  }
  // Forward rollout.
  dx_[0].setZero();
  for (int k = 0; k < N_; ++k) {
    auto& du = du_[k];
    du = v_[k];
    if (k > 0) du.noalias() += Wt_[k].transpose().lazyProduct(dx_[k]);
    upperTransposeSolveInPlace(L_[k], cholesky_reciprocal_diagonal_[k], du);
    du = -du;
    gatherStage(k, true);
    auto& dxn = dx_[k + 1];
    dxn = dynamics_residual_[k];
    dynamicsTimes(k, dx_[k], du, dxn);
    if (multiplier_step) {
      dpi_[k] = p_[k + 1];
      dpi_[k].noalias() += P_[k + 1].lazyProduct(dxn);
    }
  }
  gatherStage(N_, true);
  // Inequality steps: dlam = d (rho - sign a'dw), dt = (-rc1 - t dlam) / lam; soft sides
  // also ds = (dlam - rhos) / zeta, dnu = (-rc2 - nu ds) / s.
  {
    const double* weight = barrier_weight_.data();
    const double* rho = eliminated_rhs_.data();
    const double* rho_soft = soft_eliminated_rhs_.data();
    const double* sign = sign_.data();
    const double* gathered = gathered_.data();
    const double* rc = complementarity_rhs_.data();
    const double* rcs = soft_complementarity_rhs_.data();
    const double* t = t_.data();
    const double* nu = nu_.data();
    const double* inv_lam = inv_lam_.data();
    const double* inv_s = inv_s_.data();
    const double* inv_zeta = inv_zeta_.data();
    double* dlam = dlam_.data();
    double* dt = dt_.data();
    double* ds = ds_.data();
    double* dnu = dnu_.data();
    for (int i = 0; i < mh_; ++i) {
      const double step = weight[i] * (rho[i] - sign[i] * gathered[i]);
      dlam[i] = step;
      dt[i] = (-rc[i] - t[i] * step) * inv_lam[i];
    }
    for (int i = mh_; i < m_; ++i) {
      const double step = weight[i] * (rho[i] - sign[i] * gathered[i]);
      dlam[i] = step;
      dt[i] = (-rc[i] - t[i] * step) * inv_lam[i];
      const double soft_step = (step - rho_soft[i]) * inv_zeta[i];
      ds[i] = soft_step;
      dnu[i] = (-rcs[i] - nu[i] * soft_step) * inv_s[i];
    }
  }
}

// The two kernels IpmWorkspace instantiates.
template bool IpmKernel<12, 4>::factorise();
template void IpmKernel<12, 4>::assembleBarrierHessian(int k);
template bool IpmKernel<12, 4>::factorRbar(int k);
template void IpmKernel<12, 4>::solveNewton(bool multiplier_step);
template bool IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::factorise();
template void IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::assembleBarrierHessian(int k);
template bool IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::factorRbar(int k);
template void IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::solveNewton(bool multiplier_step);

}  // namespace cmpcc::detail
