// Starting points (docs/solver.md, "Cold start", "Warm start"). Cold: inputs at their box
// point nearest 0, states rolled out from x_0, soft sides with lam = nu = (z + Z s) / 2 so the
// soft stationarity starts at zero. Warm: the guess in the solution, pushed into the interior by
// a slack floor and a floor on each pair's product (both raised by one factor), so the start
// keeps the guess's active set and stays near the central path.

#include "ipm_kernel.hpp"

#include <algorithm>
#include <cmath>

namespace cmpcc::detail {

template <int NX, int NU>
void IpmKernel<NX, NU>::initialize(const OcpQp& qp, const IpmSettings& settings,
                                   const OcpQpSolution& sol, bool warm) {
  loadState(qp.x0, x_[0]);
  for (int k = 0; k <= N_; ++k) {
    if (warm) {
      if (k > 0) loadState(sol.x[k], x_[k]);
      if (dims_.nu[k] > 0) u_[k] = sol.u[k];
      if (k < N_) loadState(sol.pi[k], pi_[k]);
    } else {
      // Cold start: inputs at the point of their box nearest to zero, states rolled out
      // from x_0 so that the dynamics hold from the first iterate.
      u_[k].setZero();
      for (int j = 0; j < dims_.nbu[k]; ++j) {
        const int c = qp.idxbu[k][j];
        u_[k](c) = std::min(std::max(0.0, qp.lbu[k](j)), qp.ubu[k](j));
        if (!std::isfinite(u_[k](c))) u_[k](c) = 0.0;
      }
      if (k > 0) {
        x_[k] = b_[k - 1];
        dynamicsTimes(k - 1, x_[k - 1], u_[k - 1], x_[k]);
      }
      if (k < N_) pi_[k].setZero();
    }
  }
  if (!warm) {
    // An unstable A can blow the roll-out up over a long horizon: fall back to zeros.
    double worst = 0.0;
    for (int k = 1; k <= N_; ++k) worst = std::max(worst, x_[k].cwiseAbs().maxCoeff());
    if (!(worst < 1e6 * scale_primal_)) {
      for (int k = 1; k <= N_; ++k) x_[k].setZero();
    }
  }
  gatherSides(false);
  const double floor = warm ? settings.warm_start_min_slack : 1.0;
  // Warm: every pair starts with lam * t >= muw (nu * s >= muw).
  const double muw = warm ? settings.warm_start_min_complementarity : 0.0;
  // Stage by stage (the guess's multipliers of a stage in a small table by side kind and
  // lower/upper), the hard sides apart from the soft ones, which alone have soft slacks.
  for (int k = 0; k <= N_; ++k) {
    const auto stage = static_cast<std::size_t>(k);
    const double* guess[3][2] = {};
    if (warm) {
      guess[Side::kStateBox][0] = sol.lam_lbx[k].data();
      guess[Side::kStateBox][1] = sol.lam_ubx[k].data();
      guess[Side::kInputBox][0] = sol.lam_lbu[k].data();
      guess[Side::kInputBox][1] = sol.lam_ubu[k].data();
      guess[Side::kGeneral][0] = sol.lam_lg[k].data();
      guess[Side::kGeneral][1] = sol.lam_ug[k].data();
    }
    auto raiseToFloor = [muw](double& t, double& lam) {
      const double product = lam * t;
      if (product < muw) {
        // Raise slack and multiplier by the same factor: the pair reaches lam t = muw with its
        // ratio lam / t (which of the two is small, the guess's active set) kept. Raising the
        // multiplier alone gave a side that the shift left just violated (t at the floor) a
        // multiplier of muw / floor, far above its guess (docs/solver.md, "Warm start").
        const double factor = std::sqrt(muw / product);
        t *= factor;
        lam *= factor;
      }
    };
    for (int i = hard_begin_[stage]; i < hard_begin_[stage + 1]; ++i) {
      const Side& sd = sides_[static_cast<std::size_t>(i)];
      const double r0 = sign_(i) * gathered_(i) - beta_(i);
      s_(i) = 0.0;
      double t = std::max(r0 + 0.0, floor);
      if (warm) {
        double lam = std::max(guess[sd.kind][sd.lower ? 0 : 1][sd.slot], floor);
        raiseToFloor(t, lam);
        lam_(i) = lam;
      } else {
        lam_(i) = settings.mu0 / t;
      }
      t_(i) = t;
      nu_(i) = 0.0;
    }
    for (int i = soft_begin_[stage]; i < soft_begin_[stage + 1]; ++i) {
      const Side& sd = sides_[static_cast<std::size_t>(i)];
      const double r0 = sign_(i) * gathered_(i) - beta_(i);
      double lam = 0.0, nu = 0.0, s = 0.0;
      if (warm) {
        lam = guess[sd.kind][sd.lower ? 0 : 1][sd.slot];
        s = sd.lower ? sol.sl[k](sd.soft) : sol.su[k](sd.soft);
        nu = sd.lower ? sol.nu_sl[k](sd.soft) : sol.nu_su[k](sd.soft);
      }
      // Warm: an unused soft slack (nu ~ z) may start at muw / z, so that nu * s ~ muw like
      // every other pair (docs/solver.md, "Warm start"). A violated row gets s = floor - r0.
      const double sFloor = warm && muw > 0.0 ? std::min(floor, muw / z_(i)) : floor;
      s = std::max({s, sFloor, floor - r0});
      s_(i) = s;
      double t = std::max(r0 + s, floor);
      if (warm) {
        lam = std::max(lam, floor);
        raiseToFloor(t, lam);
      }
      t_(i) = t;
      // Split z + Z s evenly between lam and nu: the soft stationarity residual starts at
      // zero (docs/solver.md, "Cold start").
      const double half = 0.5 * (z_(i) + Z_(i) * s);
      lam_(i) = warm ? lam : half;
      // A warm guess with nu = 0 (e.g. a fresh solution) would leave z unbalanced.
      nu_(i) = warm ? std::max({nu, floor, z_(i) + Z_(i) * s - lam_(i), muw / s}) : half;
    }
  }
}

// The two kernels IpmWorkspace instantiates.
template void IpmKernel<12, 4>::initialize(const OcpQp& qp, const IpmSettings& settings,
                                           const OcpQpSolution& sol, bool warm);
template void IpmKernel<Eigen::Dynamic, Eigen::Dynamic>::initialize(const OcpQp& qp,
                                                                    const IpmSettings& settings,
                                                                    const OcpQpSolution& sol,
                                                                    bool warm);

}  // namespace cmpcc::detail
