// The interior-point iteration (docs/solver.md, "Algorithm"): Mehrotra predictor-corrector
// with an infeasible start. Each iteration: residuals and termination, one factorisation, an
// affine (predictor) solve, the centring sigma = (mu_aff / mu)^3 with the target floored at a
// tenth of the complementarity tolerance, a corrector solve with the same factors, and one
// primal-dual step with the fraction-to-the-boundary rule. The step length tests 8 pairs at a
// time and divides only for a pair that limits the current alpha. A corrector that follows a
// blocked affine step and would raise mu is replaced by the centring step (see solve()).

#include "ipm_kernel.hpp"

#include <algorithm>
#include <cmath>

namespace cmpcc::detail {

namespace {

/// An affine step blocked below this fraction of its length: the corrector that follows is
/// checked before it is taken (see solve()).
constexpr double kBlockedAffineStep = 0.1;

/// Such a corrector is replaced by the centring step when its step would raise mu by more than
/// this factor.
constexpr double kMaxComplementarityRise = 1.05;

}  // namespace

template <int NX, int NU>
void IpmKernel<NX, NU>::solve(const OcpQp& qp, const IpmSettings& settings, OcpQpSolution& sol,
                              IpmInfo& info) {
  info = IpmInfo();
  // The chain path needs the fixed-size kernel (12 x 4) and the QP's declaration.
  integrator_chain_ = NX == 12 && NU == 4 && N_ >= 1 && settings.use_integrator_chain &&
                      qp.dynamics == DynamicsKind::integrator_chain;
  if (integrator_chain_) loadChainCoefficients(qp);
  info.integrator_chain = integrator_chain_;
  if (!loadProblem(qp)) {
    info.status = IpmStatus::primal_infeasible;
    info.iterations = 0;
    initialize(qp, settings, sol, false);
    computeResiduals(true);
    fillInfo(info);
    info.objective = objective();
    writeSolution(sol);
    return;
  }
  initialize(qp, settings, sol, settings.warm_start);

  const int h = mh_, ms = m_ - mh_;
  for (int iter = 0;; ++iter) {
    // The first residuals are at the starting point, whose side values initialize() gathered.
    computeResiduals(iter == 0);
    fillInfo(info);
    info.iterations = iter;
    if (terminated(settings, iter, info.status)) break;
    if (!factorise()) {
      info.status = IpmStatus::numerical_failure;
      break;
    }
    // Predictor (affine scaling): target zero complementarity. Sides [0, mh) are hard
    // (no soft slack), [mh, m) soft.
    complementarity_rhs_.head(m_) = lam_.head(m_).cwiseProduct(t_.head(m_));
    soft_complementarity_rhs_.segment(h, ms) = nu_.segment(h, ms).cwiseProduct(s_.segment(h, ms));
    solveNewton(false);
    const double alphaAff = maxStep(1.0);
    const double muAff = complementarityAfterStep(alphaAff);
    const double ratio = mu_ > 0.0 ? muAff / std::max(pairs_, 1) / mu_ : 0.0;
    const double sigma = std::min(1.0, ratio * ratio * ratio);
    // Never aim below a tenth of the complementarity tolerance: pushing mu further only
    // inflates the barrier weights lam / t (to 1e15 and more), the Riccati factors lose
    // accuracy and the stationarity residual grows instead of shrinking.
    const double target = std::max(sigma * mu_, 0.1 * settings.tol_complementarity);
    // Corrector: centring plus the second-order term of the affine step.
    complementarity_rhs_.head(m_).array() = lam_.head(m_).array() * t_.head(m_).array() +
                                            dlam_.head(m_).array() * dt_.head(m_).array() - target;
    soft_complementarity_rhs_.segment(h, ms).array() =
        nu_.segment(h, ms).array() * s_.segment(h, ms).array() +
        dnu_.segment(h, ms).array() * ds_.segment(h, ms).array() - target;
    solveNewton(true);
    // alpha = min(1, tau * alpha_max) = tau * min(1 / tau, alpha_max).
    const double tau = settings.fraction_to_boundary;
    double alpha = tau * maxStep(1.0 / tau);
    // After a blocked affine step, the second-order term (the complementarity error of the full
    // affine step) can dominate the corrector's right-hand side, and its step then raises mu.
    // Alternating with ordinary steps that lower it again, mu stalls: 67 iterations from cold on
    // the first QP of `room` at N = 80, mu between 3e-4 and 6e-4 from the 14th on
    // (docs/solver.md, "Algorithm"). Such a step is replaced by the centring step.
    if (alphaAff < kBlockedAffineStep &&
        complementarityAfterStep(alpha) > kMaxComplementarityRise * mu_ * std::max(pairs_, 1)) {
      complementarity_rhs_.head(m_).array() = lam_.head(m_).array() * t_.head(m_).array() - target;
      soft_complementarity_rhs_.segment(h, ms).array() =
          nu_.segment(h, ms).array() * s_.segment(h, ms).array() - target;
      solveNewton(true);
      alpha = tau * maxStep(1.0 / tau);
    }
    takeStep(alpha);
  }
  info.objective = objective();
  writeSolution(sol);
}

template <int NX, int NU>
double IpmKernel<NX, NU>::complementarityAfterStep(double alpha) const {
  const int h = mh_, ms = m_ - mh_;
  return ((lam_.head(m_) + alpha * dlam_.head(m_)).array() *
          (t_.head(m_) + alpha * dt_.head(m_)).array())
             .sum() +
         ((nu_.segment(h, ms) + alpha * dnu_.segment(h, ms)).array() *
          (s_.segment(h, ms) + alpha * ds_.segment(h, ms)).array())
             .sum();
}

template <int NX, int NU>
double IpmKernel<NX, NU>::maxStep(double cap) const {
  double alpha = cap;
  auto limit = [&alpha](const Eigen::VectorXd& value, const Eigen::VectorXd& step, int b, int e) {
    const double* v = value.data();
    const double* s = step.data();
    using Block = Eigen::Array<double, 8, 1>;
    int i = b;
    // Blocks of 8: one vectorised test whether any entry limits the current alpha.
    for (; i + 8 <= e; i += 8) {
      const Eigen::Map<const Block> vb(v + i), sb(s + i);
      if ((vb + alpha * sb).minCoeff() >= 0.0) continue;
      for (int j = i; j < i + 8; ++j) {
        if (v[j] + alpha * s[j] < 0.0) alpha = -v[j] / s[j];
      }
    }
    for (; i < e; ++i) {
      if (v[i] + alpha * s[i] < 0.0) alpha = -v[i] / s[i];
    }
  };
  limit(t_, dt_, 0, m_);
  limit(lam_, dlam_, 0, m_);
  limit(s_, ds_, mh_, m_);
  limit(nu_, dnu_, mh_, m_);
  return alpha;
}

template <int NX, int NU>
void IpmKernel<NX, NU>::takeStep(double alpha) {
  for (int k = 0; k <= N_; ++k) {
    if (k > 0) x_[k] += alpha * dx_[k];
    if (dims_.nu[k] > 0) u_[k] += alpha * du_[k];
    if (k < N_) pi_[k] += alpha * dpi_[k];
  }
  double* t = t_.data();
  double* lam = lam_.data();
  double* s = s_.data();
  double* nu = nu_.data();
  const double* dt = dt_.data();
  const double* dlam = dlam_.data();
  const double* ds = ds_.data();
  const double* dnu = dnu_.data();
  for (int i = 0; i < mh_; ++i) {
    t[i] += alpha * dt[i];
    lam[i] += alpha * dlam[i];
  }
  for (int i = mh_; i < m_; ++i) {
    t[i] += alpha * dt[i];
    lam[i] += alpha * dlam[i];
    s[i] += alpha * ds[i];
    nu[i] += alpha * dnu[i];
  }
}

// The two kernels IpmWorkspace instantiates.
template void IpmKernel<12, 4>::solve(const OcpQp& qp, const IpmSettings& settings,
                                      OcpQpSolution& sol, IpmInfo& info);
template double IpmKernel<12, 4>::complementarityAfterStep(double alpha) const;
template double IpmKernel<12, 4>::maxStep(double cap) const;
template void IpmKernel<12, 4>::takeStep(double alpha);
template void IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::solve(const OcpQp& qp,
                                                               const IpmSettings& settings,
                                                               OcpQpSolution& sol, IpmInfo& info);
template double IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::complementarityAfterStep(
    double alpha) const;
template double IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::maxStep(double cap) const;
template void IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::takeStep(double alpha);

}  // namespace cmpcc::detail
