// KKT residuals and termination (docs/solver.md, "Termination", "Infeasibility detection"):
// stationarity, dynamics, inequality and soft-stationarity residuals, the mean complementarity,
// the objective, and the bounds that declare primal or dual infeasibility. Residuals are
// unscaled here; the tests compare them with the tolerances times (1 + data norm).

#include "ipm_kernel.hpp"

#include <algorithm>
#include <cmath>

namespace cmpcc::detail {

template <int NX, int NU>
void IpmKernel<NX, NU>::computeResiduals(bool sides_gathered) {
  res_stat_w_ = res_eq_ = 0.0;
  const int h = mh_, ms = m_ - mh_;
  // Inequality residuals, soft stationarity and complementarity over the two side ranges.
  if (!sides_gathered) gatherSides(false);
  // One pass per side range for the residuals and the multiplier terms of the stationarity
  // (- sum_i sign_i lam_i a_i); the norms and the complementarity stay Eigen reductions (their
  // summation order and NaN propagation are those of the rest of the solver).
  {
    const double* sign = sign_.data();
    const double* gathered = gathered_.data();
    const double* beta = beta_.data();
    const double* t = t_.data();
    const double* s = s_.data();
    const double* z = z_.data();
    const double* Z = Z_.data();
    const double* lam = lam_.data();
    const double* nu = nu_.data();
    double* rp = inequality_residual_.data();
    double* rs = soft_stationarity_residual_.data();
    double* coefficient = scatter_coefficient_.data();
    for (int i = 0; i < h; ++i) {
      rp[i] = sign[i] * gathered[i] - beta[i] - t[i];
      coefficient[i] = sign[i] * lam[i];
    }
    for (int i = h; i < m_; ++i) {
      rp[i] = (sign[i] * gathered[i] - beta[i] - t[i]) + s[i];
      rs[i] = z[i] + Z[i] * s[i] - lam[i] - nu[i];
      coefficient[i] = sign[i] * lam[i];
    }
  }
  res_ineq_ = m_ > 0 ? inequality_residual_.head(m_).cwiseAbs().maxCoeff() : 0.0;
  res_stat_s_ = ms > 0 ? soft_stationarity_residual_.segment(h, ms).cwiseAbs().maxCoeff() : 0.0;
  const double comp = lam_.head(m_).dot(t_.head(m_)) + nu_.segment(h, ms).dot(s_.segment(h, ms));
  for (int k = 0; k <= N_; ++k) {
    const int nu = dims_.nu[k];
    const double* sums = scatterStage(k, true);
    // Stationarity: H w + g + dynamics terms - sum a_i lam_i.
    stationarity_x_[k] = q_[k];
    stationarity_x_[k].noalias() += Q_[k].lazyProduct(x_[k]);
    if (nu > 0) {
      stationarity_u_[k] = r_[k];
      if (has_cross_term_[static_cast<std::size_t>(k)]) {
        stationarity_x_[k].noalias() += S_[k].transpose().lazyProduct(u_[k]);
        stationarity_u_[k].noalias() += S_[k].lazyProduct(x_[k]);
      }
      stationarity_u_[k].noalias() += R_[k].lazyProduct(u_[k]);
    }
    if (k < N_) {
      dynamicsTransposeTimes(k, pi_[k], stationarity_x_[k], stationarity_u_[k]);
      dynamics_residual_[k] = b_[k] - x_[k + 1];
      dynamicsTimes(k, x_[k], u_[k], dynamics_residual_[k]);
      res_eq_ = std::max(res_eq_, dynamics_residual_[k].cwiseAbs().maxCoeff());
    }
    if (k > 0) stationarity_x_[k] -= pi_[k - 1];
    subtractSums(k, sums, stationarity_x_[k], stationarity_u_[k]);
    if (k > 0) res_stat_w_ = std::max(res_stat_w_, stationarity_x_[k].cwiseAbs().maxCoeff());
    if (nu > 0) res_stat_w_ = std::max(res_stat_w_, stationarity_u_[k].cwiseAbs().maxCoeff());
  }
  mu_ = pairs_ > 0 ? comp / pairs_ : 0.0;
  res_stat_ = std::max(res_stat_w_, res_stat_s_);
}

template <int NX, int NU>
void IpmKernel<NX, NU>::fillInfo(IpmInfo& info) const {
  info.res_stationarity = res_stat_;
  info.res_equality = res_eq_;
  info.res_inequality = res_ineq_;
  info.res_complementarity = mu_;
}

template <int NX, int NU>
double IpmKernel<NX, NU>::objective() {
  double f = 0.0;
  for (int k = 0; k <= N_; ++k) {
    if constexpr (NX == Eigen::Dynamic || NU == Eigen::Dynamic) {
      auto& Qx = newton_rhs_x_[k];
      Qx.noalias() = Q_[k].lazyProduct(x_[k]);
      f += 0.5 * x_[k].dot(Qx) + q_[k].dot(x_[k]);
      if (dims_.nu[k] > 0) {
        auto& Mu = newton_rhs_u_[k];
        Mu.noalias() = S_[k].lazyProduct(x_[k]);
        Mu.noalias() += 0.5 * R_[k].lazyProduct(u_[k]);
        f += u_[k].dot(Mu) + r_[k].dot(u_[k]);
      }
    } else {
      f += 0.5 * x_[k].dot(Q_[k] * x_[k]) + q_[k].dot(x_[k]);
      if (dims_.nu[k] > 0) {
        f += u_[k].dot(S_[k] * x_[k]) + 0.5 * u_[k].dot(R_[k] * u_[k]) + r_[k].dot(u_[k]);
      }
    }
  }
  for (int i = mh_; i < m_; ++i) f += z_(i) * s_(i) + 0.5 * Z_(i) * s_(i) * s_(i);
  return f;
}

template <int NX, int NU>
bool IpmKernel<NX, NU>::allFinite() const {
  if (!std::isfinite(res_stat_) || !std::isfinite(res_eq_) || !std::isfinite(res_ineq_) ||
      !std::isfinite(mu_)) {
    return false;
  }
  return true;
}

template <int NX, int NU>
double IpmKernel<NX, NU>::maxDual() const {
  // A vectorised maximum: the multipliers are finite here (terminated() tests that first), and
  // the largest of finite values does not depend on the order they are compared in.
  double v = 0.0;
  if (m_ > 0) v = std::max(v, lam_.head(m_).maxCoeff());
  for (int k = 0; k < N_; ++k) v = std::max(v, pi_[k].cwiseAbs().maxCoeff());
  return v;
}

template <int NX, int NU>
double IpmKernel<NX, NU>::maxPrimal() const {
  double v = 0.0;
  for (int k = 0; k <= N_; ++k) {
    if (k > 0) v = std::max(v, x_[k].cwiseAbs().maxCoeff());
    if (dims_.nu[k] > 0) v = std::max(v, u_[k].cwiseAbs().maxCoeff());
  }
  return v;
}

template <int NX, int NU>
bool IpmKernel<NX, NU>::primalWithin(const IpmSettings& settings, double factor) const {
  return res_eq_ <= factor * settings.tol_equality * scale_eq_ &&
         res_ineq_ <= factor * settings.tol_inequality * scale_ineq_;
}

template <int NX, int NU>
bool IpmKernel<NX, NU>::dualWithin(const IpmSettings& settings, double factor) const {
  return res_stat_w_ <= factor * settings.tol_stationarity * scale_stat_ &&
         res_stat_s_ <= factor * settings.tol_stationarity * scale_soft_;
}

template <int NX, int NU>
bool IpmKernel<NX, NU>::terminated(const IpmSettings& settings, int iteration,
                                   IpmStatus& status) const {
  if (!allFinite()) {
    status = IpmStatus::numerical_failure;
    return true;
  }
  const bool primal_ok = primalWithin(settings, 1.0);
  const bool dual_ok = dualWithin(settings, 1.0);
  if (primal_ok && dual_ok && mu_ <= settings.tol_complementarity) {
    status = IpmStatus::solved;
    return true;
  }
  if (!primal_ok && maxDual() > settings.infeasibility_dual_bound * scale_dual_) {
    status = IpmStatus::primal_infeasible;
    return true;
  }
  if (!dual_ok && maxPrimal() > settings.unboundedness_primal_bound * scale_primal_) {
    status = IpmStatus::dual_infeasible;
    return true;
  }
  if (iteration >= settings.max_iterations) {
    const double factor = settings.inaccurate_tolerance_factor;
    const bool inaccurate = factor > 1.0 && primalWithin(settings, factor) &&
                            dualWithin(settings, factor) &&
                            mu_ <= factor * settings.tol_complementarity;
    status = inaccurate ? IpmStatus::solved_inaccurate : IpmStatus::max_iterations;
    return true;
  }
  return false;
}

// The two kernels IpmWorkspace instantiates.
template void IpmKernel<12, 4>::computeResiduals(bool sides_gathered);
template void IpmKernel<12, 4>::fillInfo(IpmInfo& info) const;
template double IpmKernel<12, 4>::objective();
template bool IpmKernel<12, 4>::allFinite() const;
template double IpmKernel<12, 4>::maxDual() const;
template double IpmKernel<12, 4>::maxPrimal() const;
template void IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::computeResiduals(bool sides_gathered);
template void IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::fillInfo(IpmInfo& info) const;
template double IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::objective();
template bool IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::allFinite() const;
template double IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::maxDual() const;
template double IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::maxPrimal() const;

template bool IpmKernel<12, 4>::primalWithin(const IpmSettings& settings, double factor) const;
template bool IpmKernel<12, 4>::dualWithin(const IpmSettings& settings, double factor) const;
template bool IpmKernel<12, 4>::terminated(const IpmSettings& settings, int iteration,
                                           IpmStatus& status) const;

template bool IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::primalWithin(const IpmSettings& settings,
                                                                      double factor) const;
template bool IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::dualWithin(const IpmSettings& settings,
                                                                    double factor) const;
template bool IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::terminated(const IpmSettings& settings,
                                                                    int iteration,
                                                                    IpmStatus& status) const;

}  // namespace cmpcc::detail
