#include "cmpcc/qp/ipm_solver.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace cmpcc {
namespace detail {

class IpmKernelBase {
 public:
  virtual ~IpmKernelBase() = default;
  virtual void solve(const OcpQp& qp, const IpmSettings& settings, OcpQpSolution& sol,
                     IpmInfo& info) = 0;
};

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A nonzero of a sparse stage matrix: M(row, col) = value.
struct Nonzero {
  int row;
  int col;
  double value;
};

/// One finite side of a bound: sign * (a' w) - beta + s >= 0 (s only for soft rows).
/// Lower side: sign = +1, beta = lb. Upper side: sign = -1, beta = -ub.
struct Side {
  enum Kind : int { state_box = 0, input_box = 1, general = 2 };
  int kind;
  int index;  ///< component of x (state_box), of u (input_box), or the general row
  int slot;   ///< position in the box list (box) or row index (general)
  int soft;   ///< position in idxs, or -1 for a hard side
  double sign;
  double beta;
  double z;  ///< soft linear weight
  double Z;  ///< soft quadratic weight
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
constexpr int kChainPerm[12] = {0, 4, 8, 1, 5, 9, 2, 6, 10, 3, 7, 11};

/// In-place Cholesky of a small SPD matrix (lower triangle). Returns false when a pivot is
/// not positive: the Riccati recursion lost definiteness.
template <typename Mat>
bool choleskyInPlace(Mat& m) {
  const Eigen::Index n = m.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    double pivot = m(j, j);
    for (Eigen::Index k = 0; k < j; ++k) pivot -= m(j, k) * m(j, k);
    if (!(pivot > 0.0)) return false;
    const double l = std::sqrt(pivot);
    m(j, j) = l;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double v = m(i, j);
      for (Eigen::Index k = 0; k < j; ++k) v -= m(i, k) * m(j, k);
      m(i, j) = v / l;
    }
  }
  return true;
}

/// Resizes dynamic-size storage; fixed-size storage keeps its compile-time size (the terminal
/// stage of the fixed kernel has nu = 0 and simply leaves its input blocks unused).
template <typename M>
void sizeMatrix(M& m, Eigen::Index rows, Eigen::Index cols) {
  if constexpr (M::SizeAtCompileTime == Eigen::Dynamic) m.resize(rows, cols);
  m.setZero();
}

/// Solves L X = B in place for lower-triangular L (row-oriented: the rows of B are short
/// fixed-size vectors, which keeps it vectorised and allocation-free).
template <typename MatL, typename MatB>
void lowerSolveInPlace(const MatL& L, MatB& B) {
  for (Eigen::Index i = 0; i < L.rows(); ++i) {
    for (Eigen::Index j = 0; j < i; ++j) B.row(i) -= L(i, j) * B.row(j);
    B.row(i) *= 1.0 / L(i, i);
  }
}

/// Solves X L' = B in place for lower-triangular L, i.e. the transpose of lowerSolveInPlace
/// on B' (the columns of B are contiguous).
template <typename MatL, typename MatB>
void lowerSolveColumnsInPlace(const MatL& L, MatB& B) {
  for (Eigen::Index i = 0; i < L.rows(); ++i) {
    for (Eigen::Index j = 0; j < i; ++j) B.col(i) -= L(i, j) * B.col(j);
    B.col(i) *= 1.0 / L(i, i);
  }
}

/// Solves L' x = b in place.
template <typename MatL, typename Vec>
void upperTransposeSolveInPlace(const MatL& L, Vec& b) {
  for (Eigen::Index i = L.rows() - 1; i >= 0; --i) {
    double v = b(i);
    for (Eigen::Index j = i + 1; j < L.rows(); ++j) v -= L(j, i) * b(j);
    b(i) = v / L(i, i);
  }
}

template <int NX, int NU>
class IpmKernel final : public IpmKernelBase {
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;
  using MatXX = Eigen::Matrix<double, NX, NX>;
  using MatUU = Eigen::Matrix<double, NU, NU>;
  using MatUX = Eigen::Matrix<double, NU, NX>;
  using MatXU = Eigen::Matrix<double, NX, NU>;

 public:
  explicit IpmKernel(const OcpQpDims& dims) : dims_(dims), N_(dims.N) {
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
    sizeAll(rdx_, nxk, one);
    sizeAll(rdu_, nuk, one);
    sizeAll(req_, nxk1, one);
    sizeAll(gx_, nxk, one);
    sizeAll(gu_, nuk, one);
    sizeAll(St_, nuk, nxk);
    sizeAll(Rt_, nuk, nuk);
    sizeAll(P_, nxk, nxk);
    sizeAll(p_, nxk, one);
    sizeAll(L_, nuk, nuk);
    sizeAll(Rbar_, nuk, nuk);
    sizeAll(Wt_, nxk, nuk);
    sizeAll(v_, nuk, one);
    sizeAll(PA_, nxk, nxk);  // P_{k+1} A_k is nx[k+1] x nx[k]; resized below
    sizeAll(PB_, nxk, nuk);
    sizeAll(phat_, nxk1, one);
    sizeAll(Pe_, nxk1, one);
    for (std::size_t k = 0; k < stages; ++k) {
      sizeMatrix(PA_[k], nxk1(k), nxk(k));
      sizeMatrix(PB_[k], nxk1(k), nuk(k));
    }
    Anz_.resize(stages);
    Bnz_.resize(stages);
    chain_.assign(stages, Chain{0.0, 0.0, 0.0, 0.0, 0.0, 0.0});
    hasS_.assign(stages, 1);
    rowNz_.resize(stages);
    rowStart_.resize(stages);
    rowSoft_.resize(stages);
    gval_.resize(stages);
    dg_.resize(stages);
    rowLam_.resize(stages);
    rowD_.resize(stages);
    rowRho_.resize(stages);
    sideBegin_.assign(stages + 1, 0);
    seg_.assign(stages, {0, 0, 0, 0, 0});
    std::size_t sides = 0;
    for (std::size_t k = 0; k < stages; ++k) {
      const int nx = dims_.nx[k], nu = dims_.nu[k], ng = dims_.ng[k];
      Anz_[k].reserve(static_cast<std::size_t>(nxk1(k) * nx));
      Bnz_[k].reserve(static_cast<std::size_t>(nxk1(k) * nu));
      rowNz_[k].reserve(static_cast<std::size_t>(ng * (nx + nu)));
      rowStart_[k].assign(static_cast<std::size_t>(ng) + 1, 0);
      rowSoft_[k].assign(static_cast<std::size_t>(ng), -1);
      gval_[k] = Eigen::VectorXd::Zero(ng);
      dg_[k] = Eigen::VectorXd::Zero(ng);
      rowLam_[k] = Eigen::VectorXd::Zero(ng);
      rowD_[k] = Eigen::VectorXd::Zero(ng);
      rowRho_[k] = Eigen::VectorXd::Zero(ng);
      sides += 2 * static_cast<std::size_t>(dims_.nbx[k] + dims_.nbu[k] + ng);
    }
    sides_.reserve(sides);
    const auto cap = static_cast<Eigen::Index>(sides);
    for (Eigen::VectorXd* v : {&t_, &lam_, &s_, &nu_, &dt_, &dlam_, &ds_, &dnu_, &rp_, &rs_, &d_,
                               &zeta_, &rhot_, &rhos_, &rc1_, &rc2_, &invLam_, &invS_, &invZeta_}) {
      *v = Eigen::VectorXd::Zero(cap);
    }
  }

  void solve(const OcpQp& qp, const IpmSettings& settings, OcpQpSolution& sol,
             IpmInfo& info) override {
    info = IpmInfo();
    structured_ = settings.exploit_structure && detectChain(qp);
    info.structured = structured_;
    if (!loadProblem(qp)) {
      info.status = IpmStatus::primal_infeasible;
      info.iterations = 0;
      initialise(qp, settings, sol, false);
      computeResiduals();
      fillInfo(info);
      info.objective = objective();
      writeSolution(sol);
      return;
    }
    initialise(qp, settings, sol, settings.warm_start);

    for (int iter = 0;; ++iter) {
      computeResiduals();
      fillInfo(info);
      info.iterations = iter;
      if (!allFinite()) {
        info.status = IpmStatus::numerical_failure;
        break;
      }
      const bool primalOk = res_eq_ <= settings.tol_equality * scaleEq_ &&
                            res_ineq_ <= settings.tol_inequality * scaleIneq_;
      const bool dualOk = res_stat_w_ <= settings.tol_stationarity * scaleStat_ &&
                          res_stat_s_ <= settings.tol_stationarity * scaleSoft_;
      if (primalOk && dualOk && mu_ <= settings.tol_complementarity) {
        info.status = IpmStatus::solved;
        break;
      }
      if (!primalOk && maxDual() > settings.infeasibility_dual_bound * scaleDual_) {
        info.status = IpmStatus::primal_infeasible;
        break;
      }
      if (!dualOk && maxPrimal() > settings.unboundedness_primal_bound * scalePrimal_) {
        info.status = IpmStatus::dual_infeasible;
        break;
      }
      if (iter >= settings.max_iterations) {
        info.status = IpmStatus::max_iterations;
        break;
      }
      if (!factorise()) {
        info.status = IpmStatus::numerical_failure;
        break;
      }
      // Predictor (affine scaling): target zero complementarity.
      // rc2 is read for soft sides only (hard sides have s = nu = 0).
      rc1_.head(m_) = lam_.head(m_).cwiseProduct(t_.head(m_));
      rc2_.head(m_) = nu_.head(m_).cwiseProduct(s_.head(m_));
      solveNewton();
      const double alphaAff = std::min(1.0, maxStep());
      double muAff = 0.0;
      for (int i = 0; i < m_; ++i) {
        muAff += (lam_(i) + alphaAff * dlam_(i)) * (t_(i) + alphaAff * dt_(i)) +
                 (nu_(i) + alphaAff * dnu_(i)) * (s_(i) + alphaAff * ds_(i));
      }
      muAff /= static_cast<double>(std::max(pairs_, 1));
      const double ratio = mu_ > 0.0 ? muAff / mu_ : 0.0;
      const double sigma = std::min(1.0, ratio * ratio * ratio);
      // Never aim below a tenth of the complementarity tolerance: pushing mu further only
      // inflates the barrier weights lam / t (to 1e15 and more), the Riccati factors lose
      // accuracy and the stationarity residual grows instead of shrinking.
      const double target = std::max(sigma * mu_, 0.1 * settings.tol_complementarity);
      // Corrector: centring plus the second-order term of the affine step.
      rc1_.head(m_).array() = lam_.head(m_).array() * t_.head(m_).array() +
                              dlam_.head(m_).array() * dt_.head(m_).array() - target;
      rc2_.head(m_).array() = nu_.head(m_).array() * s_.head(m_).array() +
                              dnu_.head(m_).array() * ds_.head(m_).array() - target;
      solveNewton();
      const double alpha = std::min(1.0, settings.fraction_to_boundary * maxStep());
      takeStep(alpha);
    }
    info.objective = objective();
    writeSolution(sol);
  }

 private:
  // ---------------------------------------------------------------- problem set-up
  /// Copies the stage data, builds the sparsity lists and the list of finite bound sides.
  /// Returns false when a hard bound has lower > upper (primal infeasible by inspection).
  bool loadProblem(const OcpQp& qp) {
    bool consistent = true;
    sides_.clear();
    double maxLinear = 0.0, maxSoft = 0.0, maxEq = 0.0, maxBound = 0.0;
    for (int i = 0; i < qp.x0.size(); ++i) maxEq = std::max(maxEq, std::abs(qp.x0(i)));
    for (int k = 0; k <= N_; ++k) {
      const int nx = dims_.nx[k], nu = dims_.nu[k], ng = dims_.ng[k];
      if (structured_) {
        // Internal chain order: permute the state-indexed data once here.
        if (k < N_) {
          for (int i = 0; i < nx; ++i) b_[k](kChainPerm[i]) = qp.b[k](i);
          Anz_[k].clear();
          Bnz_[k].clear();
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
          buildNonzeros(qp.A[k], Anz_[k]);
          buildNonzeros(qp.B[k], Bnz_[k]);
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
      // S = 0 (CMPCC): its products add exact zeros, skip them.
      hasS_[static_cast<std::size_t>(k)] = nu > 0 && !S_[k].isZero(0.0);
      if (k > 0 && nx > 0) maxLinear = std::max(maxLinear, q_[k].cwiseAbs().maxCoeff());
      if (nu > 0) maxLinear = std::max(maxLinear, r_[k].cwiseAbs().maxCoeff());

      sideBegin_[static_cast<std::size_t>(k)] = static_cast<int>(sides_.size());
      auto addBox = [&](int kind, const std::vector<int>& idx, const Eigen::VectorXd& lb,
                        const Eigen::VectorXd& ub) {
        for (std::size_t j = 0; j < idx.size(); ++j) {
          const auto jj = static_cast<Eigen::Index>(j);
          if (lb(jj) > ub(jj)) consistent = false;
          const int index = kind == Side::state_box ? px(idx[j]) : idx[j];
          if (std::isfinite(lb(jj))) {
            sides_.push_back({kind, index, static_cast<int>(j), -1, 1.0, lb(jj), 0.0, 0.0});
            maxBound = std::max(maxBound, std::abs(lb(jj)));
          }
          if (std::isfinite(ub(jj))) {
            sides_.push_back({kind, index, static_cast<int>(j), -1, -1.0, -ub(jj), 0.0, 0.0});
            maxBound = std::max(maxBound, std::abs(ub(jj)));
          }
        }
      };
      addBox(Side::state_box, qp.idxbx[k], qp.lbx[k], qp.ubx[k]);
      seg_[static_cast<std::size_t>(k)][1] = static_cast<int>(sides_.size());
      addBox(Side::input_box, qp.idxbu[k], qp.lbu[k], qp.ubu[k]);

      // General rows: nonzeros over the stacked stage vector [x; u].
      auto& nz = rowNz_[k];
      nz.clear();
      auto& start = rowStart_[k];
      auto& soft = rowSoft_[k];
      std::fill(soft.begin(), soft.end(), -1);
      for (int s = 0; s < dims_.ns[k]; ++s) soft[static_cast<std::size_t>(qp.idxs[k][s])] = s;
      auto& seg = seg_[static_cast<std::size_t>(k)];
      seg[0] = sideBegin_[static_cast<std::size_t>(k)];
      seg[2] = static_cast<int>(sides_.size());
      for (int i = 0; i < ng; ++i) {
        start[static_cast<std::size_t>(i)] = static_cast<int>(nz.size());
        const double lo = qp.lg[k](i), hi = qp.ug[k](i);
        // Rows with both sides infinite (padding) carry no side: skip their nonzeros so the
        // per-iteration row products never touch them.
        if (!std::isfinite(lo) && !std::isfinite(hi)) continue;
        for (int j = 0; j < nx; ++j) {
          if (qp.C[k](i, j) != 0.0) nz.push_back({i, px(j), qp.C[k](i, j)});
        }
        for (int j = 0; j < nu; ++j) {
          if (qp.D[k](i, j) != 0.0) nz.push_back({i, nx + j, qp.D[k](i, j)});
        }
      }
      // Hard rows first, then soft rows: every per-iteration loop then runs over contiguous
      // segments of one kind without a per-side branch.
      for (int pass = 0; pass < 2; ++pass) {
        if (pass == 1) seg[3] = static_cast<int>(sides_.size());
        for (int i = 0; i < ng; ++i) {
          const int sp = soft[static_cast<std::size_t>(i)];
          if ((sp >= 0) != (pass == 1)) continue;
          const double z = sp >= 0 ? qp.zs[k](sp) : 0.0;
          const double Z = sp >= 0 ? qp.Zs[k](sp) : 0.0;
          if (sp >= 0) maxSoft = std::max(maxSoft, z);
          const double lo = qp.lg[k](i), hi = qp.ug[k](i);
          if (sp < 0 && lo > hi) consistent = false;
          if (std::isfinite(lo)) {
            sides_.push_back({Side::general, i, i, sp, 1.0, lo, z, Z});
            maxBound = std::max(maxBound, std::abs(lo));
          }
          if (std::isfinite(hi)) {
            sides_.push_back({Side::general, i, i, sp, -1.0, -hi, z, Z});
            maxBound = std::max(maxBound, std::abs(hi));
          }
        }
      }
      seg[4] = static_cast<int>(sides_.size());
      start[static_cast<std::size_t>(ng)] = static_cast<int>(nz.size());
    }
    sideBegin_[static_cast<std::size_t>(N_) + 1] = static_cast<int>(sides_.size());
    m_ = static_cast<int>(sides_.size());
    pairs_ = 0;
    for (const Side& s : sides_) pairs_ += s.soft >= 0 ? 2 : 1;
    scaleStat_ = 1.0 + maxLinear;
    scaleSoft_ = 1.0 + maxSoft;
    scaleDual_ = 1.0 + std::max(maxLinear, maxSoft);
    scaleEq_ = 1.0 + maxEq;
    scaleIneq_ = 1.0 + maxBound;
    scalePrimal_ = 1.0 + std::max(maxBound, maxEq);
    return consistent;
  }

  /// Internal index of user state component i (identity unless the chain path is on).
  int px(int i) const { return structured_ ? kChainPerm[i] : i; }

  /// True when every stage has the integrator-chain dynamics (see Chain); fills chain_.
  /// Entries are compared exactly, so any other A or B takes the general path.
  bool detectChain(const OcpQp& qp) {
    if constexpr (NX != 12 || NU != 4) {
      return false;
    } else {
      if (N_ < 1) return false;
      for (int k = 0; k < N_; ++k) {
        const Eigen::MatrixXd& A = qp.A[k];
        const Eigen::MatrixXd& B = qp.B[k];
        const double a3[3][3] = {{1.0, A(0, 1), A(0, 2)}, {0.0, 1.0, A(1, 2)}, {0.0, 0.0, 1.0}};
        const double b3[3] = {B(0, 0), B(1, 0), B(2, 0)};
        for (int c = 0; c < 12; ++c) {
          for (int r = 0; r < 12; ++r) {
            const double expect = r / 3 == c / 3 ? a3[r % 3][c % 3] : 0.0;
            if (A(r, c) != expect) return false;
          }
        }
        for (int c = 0; c < 4; ++c) {
          for (int r = 0; r < 12; ++r) {
            const double expect = r / 3 == c ? b3[r % 3] : 0.0;
            if (B(r, c) != expect) return false;
          }
        }
        chain_[static_cast<std::size_t>(k)] = {a3[0][1], a3[0][2], a3[1][2], b3[0], b3[1], b3[2]};
      }
      return true;
    }
  }

  /// out += A_k x + B_k u.
  template <typename VX, typename VU, typename Out>
  void dynamicsTimes(int k, const VX& x, const VU& u, Out& out) const {
    if (structured_) {
      const Chain& c = chain_[static_cast<std::size_t>(k)];
      const auto x0 = x.template segment<4>(0);
      const auto x1 = x.template segment<4>(4);
      const auto x2 = x.template segment<4>(8);
      const auto uu = u.template head<4>();
      out.template segment<4>(0) += x0 + c.a01 * x1 + c.a02 * x2 + c.b0 * uu;
      out.template segment<4>(4) += x1 + c.a12 * x2 + c.b1 * uu;
      out.template segment<4>(8) += x2 + c.b2 * uu;
    } else {
      sparseTimes(Anz_[k], x, out);
      sparseTimes(Bnz_[k], u, out);
    }
  }

  /// outx += A_k' y, outu += B_k' y.
  template <typename V, typename OutX, typename OutU>
  void dynamicsTransposeTimes(int k, const V& y, OutX& outx, OutU& outu) const {
    if (structured_) {
      const Chain& c = chain_[static_cast<std::size_t>(k)];
      const auto y0 = y.template segment<4>(0);
      const auto y1 = y.template segment<4>(4);
      const auto y2 = y.template segment<4>(8);
      outx.template segment<4>(0) += y0;
      outx.template segment<4>(4) += c.a01 * y0 + y1;
      outx.template segment<4>(8) += c.a02 * y0 + c.a12 * y1 + y2;
      outu.template head<4>() += c.b0 * y0 + c.b1 * y1 + c.b2 * y2;
    } else {
      sparseTransposeTimes(Anz_[k], y, outx);
      sparseTransposeTimes(Bnz_[k], y, outu);
    }
  }

  template <typename Mat>
  static void buildNonzeros(const Mat& m, std::vector<Nonzero>& nz) {
    nz.clear();
    for (int j = 0; j < m.cols(); ++j) {
      for (int i = 0; i < m.rows(); ++i) {
        if (m(i, j) != 0.0) nz.push_back({i, j, m(i, j)});
      }
    }
  }

  /// Value of a' w (without sign) for a side, at the stage iterate (x, u) or step (dx, du).
  double sideValue(const Side& s, int k, bool step) const {
    switch (s.kind) {
      case Side::state_box:
        return step ? dx_[k](s.index) : x_[k](s.index);
      case Side::input_box:
        return step ? du_[k](s.index) : u_[k](s.index);
      default:
        return step ? dg_[k](s.index) : gval_[k](s.index);
    }
  }

  using Hard = std::false_type;
  using Soft = std::true_type;
  template <int Kind>
  using KindTag = std::integral_constant<int, Kind>;

  /// Calls f(KindTag, soft tag, begin, end) for the four side segments of stage k.
  template <typename F>
  void forSegments(int k, F&& f) const {
    const auto& sg = seg_[static_cast<std::size_t>(k)];
    f(KindTag<Side::state_box>{}, Hard{}, sg[0], sg[1]);
    f(KindTag<Side::input_box>{}, Hard{}, sg[1], sg[2]);
    f(KindTag<Side::general>{}, Hard{}, sg[2], sg[3]);
    f(KindTag<Side::general>{}, Soft{}, sg[3], sg[4]);
  }

  /// The stage vector a side of kind Kind indexes: x, u or the general row values.
  template <int Kind, typename VX, typename VU, typename VG>
  static auto& pick(VX& vx, VU& vu, VG& vg) {
    if constexpr (Kind == Side::state_box) {
      return vx;
    } else if constexpr (Kind == Side::input_box) {
      return vu;
    } else {
      return vg;
    }
  }

  void computeRowValues(int k, bool step) {
    const int nx = dims_.nx[k];
    auto& out = step ? dg_[k] : gval_[k];
    const auto& xs = step ? dx_[k] : x_[k];
    const auto& us = step ? du_[k] : u_[k];
    const auto& nz = rowNz_[k];
    const auto& start = rowStart_[k];
    for (int i = 0; i < dims_.ng[k]; ++i) {
      double v = 0.0;
      for (int e = start[static_cast<std::size_t>(i)]; e < start[static_cast<std::size_t>(i) + 1];
           ++e) {
        const Nonzero& n = nz[static_cast<std::size_t>(e)];
        v += n.value * (n.col < nx ? xs(n.col) : us(n.col - nx));
      }
      out(i) = v;
    }
  }

  void initialise(const OcpQp& qp, const IpmSettings& settings, const OcpQpSolution& sol,
                  bool warm) {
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
      if (!(worst < 1e6 * scalePrimal_)) {
        for (int k = 1; k <= N_; ++k) x_[k].setZero();
      }
    }
    for (int k = 0; k <= N_; ++k) computeRowValues(k, false);
    // Hard sides must keep zero soft-slack steps (the side order changes between solves).
    ds_.setZero();
    dnu_.setZero();
    const double floor = warm ? settings.warm_start_min_slack : 1.0;
    for (int k = 0; k <= N_; ++k) {
      for (int i = sideBegin_[k]; i < sideBegin_[k + 1]; ++i) {
        const Side& sd = sides_[static_cast<std::size_t>(i)];
        const double r0 = sd.sign * sideValue(sd, k, false) - sd.beta;
        double lam = 0.0, nu = 0.0, s = 0.0;
        if (warm) {
          lam = warmMultiplier(sd, k, sol);
          if (sd.soft >= 0) {
            s = sd.sign > 0 ? sol.sl[k](sd.soft) : sol.su[k](sd.soft);
            nu = sd.sign > 0 ? sol.nu_sl[k](sd.soft) : sol.nu_su[k](sd.soft);
          }
        }
        if (sd.soft >= 0) {
          s = std::max({s, floor, floor - r0});
          s_(i) = s;
        } else {
          s_(i) = 0.0;
        }
        t_(i) = std::max(r0 + s_(i), floor);
        if (sd.soft >= 0) {
          // Split z + Z s evenly between lam and nu: the soft stationarity residual starts at
          // zero; starting from mu0 / t instead leaves a residual of size z that large
          // penalty weights (1e3 and more) make the iteration crawl through.
          const double half = 0.5 * (sd.z + sd.Z * s);
          lam_(i) = warm ? std::max(lam, floor) : half;
          // A warm guess with nu = 0 (e.g. a fresh solution) would leave z unbalanced.
          nu_(i) = warm ? std::max({nu, floor, sd.z + sd.Z * s - lam_(i)}) : half;
        } else {
          lam_(i) = warm ? std::max(lam, floor) : settings.mu0 / t_(i);
          nu_(i) = 0.0;
        }
      }
    }
  }

  /// Internal <- user state order.
  template <typename V>
  void loadState(const Eigen::VectorXd& user, V& internal) const {
    if (structured_) {
      for (int i = 0; i < 12; ++i) internal(kChainPerm[i]) = user(i);
    } else {
      internal = user;
    }
  }
  /// User <- internal state order.
  template <typename V>
  void storeState(const V& internal, Eigen::VectorXd& user) const {
    if (structured_) {
      for (int i = 0; i < 12; ++i) user(i) = internal(kChainPerm[i]);
    } else {
      user = internal;
    }
  }

  static double warmMultiplier(const Side& sd, int k, const OcpQpSolution& sol) {
    const bool lower = sd.sign > 0;
    switch (sd.kind) {
      case Side::state_box:
        return lower ? sol.lam_lbx[k](sd.slot) : sol.lam_ubx[k](sd.slot);
      case Side::input_box:
        return lower ? sol.lam_lbu[k](sd.slot) : sol.lam_ubu[k](sd.slot);
      default:
        return lower ? sol.lam_lg[k](sd.slot) : sol.lam_ug[k](sd.slot);
    }
  }

  // ---------------------------------------------------------------- residuals
  void computeResiduals() {
    res_stat_w_ = res_stat_s_ = res_eq_ = res_ineq_ = 0.0;
    double comp = 0.0;
    for (int k = 0; k <= N_; ++k) {
      const int nu = dims_.nu[k];
      computeRowValues(k, false);
      rowLam_[k].setZero();
      // Stationarity: H w + g + dynamics terms - sum a_i lam_i.
      rdx_[k] = q_[k];
      rdx_[k].noalias() += Q_[k].lazyProduct(x_[k]);
      if (nu > 0) {
        rdu_[k] = r_[k];
        if (hasS_[static_cast<std::size_t>(k)]) {
          rdx_[k].noalias() += S_[k].transpose().lazyProduct(u_[k]);
          rdu_[k].noalias() += S_[k].lazyProduct(x_[k]);
        }
        rdu_[k].noalias() += R_[k].lazyProduct(u_[k]);
      }
      if (k < N_) {
        dynamicsTransposeTimes(k, pi_[k], rdx_[k], rdu_[k]);
        req_[k] = b_[k] - x_[k + 1];
        dynamicsTimes(k, x_[k], u_[k], req_[k]);
        res_eq_ = std::max(res_eq_, req_[k].cwiseAbs().maxCoeff());
      }
      if (k > 0) rdx_[k] -= pi_[k - 1];
      forSegments(k, [&](auto kind, auto soft, int b, int e) {
        constexpr int K = decltype(kind)::value;
        const auto& val = pick<K>(x_[k], u_[k], gval_[k]);
        auto& out = pick<K>(rdx_[k], rdu_[k], rowLam_[k]);
        // Box multipliers enter stationarity with -sign, row multipliers are gathered first.
        const double dir = K == Side::general ? 1.0 : -1.0;
        for (int i = b; i < e; ++i) {
          const Side& sd = sides_[static_cast<std::size_t>(i)];
          double r = sd.sign * val(sd.index) - sd.beta - t_(i);
          if constexpr (decltype(soft)::value) r += s_(i);
          rp_(i) = r;
          res_ineq_ = std::max(res_ineq_, std::abs(r));
          comp += lam_(i) * t_(i);
          out(sd.index) += dir * sd.sign * lam_(i);
          if constexpr (decltype(soft)::value) {
            rs_(i) = sd.z + sd.Z * s_(i) - lam_(i) - nu_(i);
            res_stat_s_ = std::max(res_stat_s_, std::abs(rs_(i)));
            comp += nu_(i) * s_(i);
          }
        }
      });
      scatterRows(k, rowLam_[k], -1.0, rdx_[k], rdu_[k]);
      if (k > 0) res_stat_w_ = std::max(res_stat_w_, rdx_[k].cwiseAbs().maxCoeff());
      if (nu > 0) res_stat_w_ = std::max(res_stat_w_, rdu_[k].cwiseAbs().maxCoeff());
    }
    mu_ = pairs_ > 0 ? comp / pairs_ : 0.0;
    res_stat_ = std::max(res_stat_w_, res_stat_s_);
  }

  /// out += M v for a sparse stage matrix.
  template <typename V, typename Out>
  static void sparseTimes(const std::vector<Nonzero>& nz, const V& v, Out& out) {
    for (const Nonzero& n : nz) out(n.row) += n.value * v(n.col);
  }
  /// out += M' v.
  template <typename V, typename Out>
  static void sparseTransposeTimes(const std::vector<Nonzero>& nz, const V& v, Out& out) {
    for (const Nonzero& n : nz) out(n.col) += n.value * v(n.row);
  }

  /// (outx; outu) += factor * sum_rows coeff_row * [C_row, D_row]'.
  template <typename OutX, typename OutU>
  void scatterRows(int k, const Eigen::VectorXd& coeff, double factor, OutX& outx,
                   OutU& outu) const {
    const int nx = dims_.nx[k];
    for (const Nonzero& n : rowNz_[k]) {
      const double c = factor * coeff(n.row) * n.value;
      if (c == 0.0) continue;
      if (n.col < nx) {
        outx(n.col) += c;
      } else {
        outu(n.col - nx) += c;
      }
    }
  }

  void fillInfo(IpmInfo& info) const {
    info.res_stationarity = res_stat_;
    info.res_equality = res_eq_;
    info.res_inequality = res_ineq_;
    info.res_complementarity = mu_;
  }

  double objective() const {
    double f = 0.0;
    for (int k = 0; k <= N_; ++k) {
      f += 0.5 * x_[k].dot(Q_[k] * x_[k]) + q_[k].dot(x_[k]);
      if (dims_.nu[k] > 0) {
        f += u_[k].dot(S_[k] * x_[k]) + 0.5 * u_[k].dot(R_[k] * u_[k]) + r_[k].dot(u_[k]);
      }
    }
    for (int i = 0; i < m_; ++i) {
      const Side& sd = sides_[static_cast<std::size_t>(i)];
      if (sd.soft >= 0) f += sd.z * s_(i) + 0.5 * sd.Z * s_(i) * s_(i);
    }
    return f;
  }

  bool allFinite() const {
    if (!std::isfinite(res_stat_) || !std::isfinite(res_eq_) || !std::isfinite(res_ineq_) ||
        !std::isfinite(mu_)) {
      return false;
    }
    return true;
  }

  double maxDual() const {
    double v = 0.0;
    for (int i = 0; i < m_; ++i) v = std::max(v, lam_(i));
    for (int k = 0; k < N_; ++k) v = std::max(v, pi_[k].cwiseAbs().maxCoeff());
    return v;
  }

  double maxPrimal() const {
    double v = 0.0;
    for (int k = 0; k <= N_; ++k) {
      if (k > 0) v = std::max(v, x_[k].cwiseAbs().maxCoeff());
      if (dims_.nu[k] > 0) v = std::max(v, u_[k].cwiseAbs().maxCoeff());
    }
    return v;
  }

  // ---------------------------------------------------------------- Newton system
  /// Barrier-augmented stage Hessians and the Riccati factorisation.
  bool factorise() {
    for (int k = 0; k <= N_; ++k) {
      const int nx = dims_.nx[k], nu = dims_.nu[k];
      // The barrier-augmented Q~ is assembled straight into P_k, which the Riccati recursion
      // starts from (P_k = Q~_k + A'PA - W'W), saving a 12 x 12 copy per stage.
      P_[k] = Q_[k];
      if (nu > 0) {
        St_[k] = S_[k];
        Rt_[k] = R_[k];
      }
      rowD_[k].setZero();
      forSegments(k, [&](auto kind, auto soft, int b, int e) {
        constexpr int K = decltype(kind)::value;
        for (int i = b; i < e; ++i) {
          const Side& sd = sides_[static_cast<std::size_t>(i)];
          double d;
          invLam_(i) = 1.0 / lam_(i);
          if constexpr (decltype(soft)::value) {
            invS_(i) = 1.0 / s_(i);
            zeta_(i) = sd.Z + nu_(i) * invS_(i);
            invZeta_(i) = 1.0 / zeta_(i);
            d = 1.0 / (invZeta_(i) + t_(i) * invLam_(i));
          } else {
            d = lam_(i) / t_(i);
          }
          d_(i) = d;
          if constexpr (K == Side::state_box) {
            P_[k](sd.index, sd.index) += d;
          } else if constexpr (K == Side::input_box) {
            Rt_[k](sd.index, sd.index) += d;
          } else {
            rowD_[k](sd.index) += d;
          }
        }
      });
      // Rows: d_row * a a' over the row's nonzeros only.
      const auto& nz = rowNz_[k];
      const auto& start = rowStart_[k];
      for (int row = 0; row < dims_.ng[k]; ++row) {
        const double w = rowD_[k](row);
        if (w == 0.0) continue;
        const int e0 = start[static_cast<std::size_t>(row)];
        const int e1 = start[static_cast<std::size_t>(row) + 1];
        for (int a = e0; a < e1; ++a) {
          const Nonzero& na = nz[static_cast<std::size_t>(a)];
          for (int c = e0; c < e1; ++c) {
            const Nonzero& nc = nz[static_cast<std::size_t>(c)];
            const double h = w * na.value * nc.value;
            if (na.col < nx) {
              if (nc.col < nx) {
                P_[k](na.col, nc.col) += h;
              } else {
                St_[k](nc.col - nx, na.col) += h;
              }
            } else if (nc.col >= nx) {
              Rt_[k](na.col - nx, nc.col - nx) += h;
            }
          }
        }
      }
    }

    for (int k = N_ - 1; k >= 0; --k) {
      const auto& P1 = P_[k + 1];
      // P_{k+1} e_k is the same in the predictor and the corrector solve.
      Pe_[k].noalias() = P1.lazyProduct(req_[k]);
      if (structured_) {
        if (!chainRiccatiStage(k)) return false;
        continue;
      }
      auto& PA = PA_[k];
      auto& PB = PB_[k];
      PA.setZero();
      PB.setZero();
      for (const Nonzero& n : Anz_[k]) PA.col(n.col) += n.value * P1.col(n.row);
      for (const Nonzero& n : Bnz_[k]) PB.col(n.col) += n.value * P1.col(n.row);
      auto& L = L_[k];
      // W is kept transposed (nx x nu, column-major): the triangular solve, W'W and the
      // products with W then run over contiguous columns.
      auto& Wt = Wt_[k];
      L = Rt_[k];
      Wt = St_[k].transpose();
      for (const Nonzero& n : Bnz_[k]) {
        L.row(n.col) += n.value * PB.row(n.row);
        Wt.col(n.col) += n.value * PA.row(n.row).transpose();
      }
      if (!factorRbar(k)) return false;
      lowerSolveColumnsInPlace(L, Wt);
      if (k > 0) {
        auto& P = P_[k];
        for (const Nonzero& n : Anz_[k]) P.row(n.col) += n.value * PA.row(n.row);
        P.noalias() -= Wt.lazyProduct(Wt.transpose());
      }
    }
    return true;
  }

  /// Cholesky of Rbar_k (in L_k) with one shifted retry.
  bool factorRbar(int k) {
    auto& L = L_[k];
    Rbar_[k] = L;
    if (choleskyInPlace(L)) return true;
    // Cancellation in P = Qbar - W'W (barrier weights of 1e12 and more late in the solve)
    // can leave Rbar numerically indefinite: retry once with a small diagonal shift.
    L = Rbar_[k];
    const double shift = 1e-9 * (1.0 + Rbar_[k].diagonal().cwiseAbs().maxCoeff());
    L.diagonal().array() += shift;
    return choleskyInPlace(L);
  }

  /// One Riccati step with the chain dynamics (internal order, 4-blocks): PA = P A is three
  /// block columns, A'(PA) three block rows, PB one block combination; Sbar' = S~' + A'(PB)
  /// (P symmetric) avoids forming B'PA.
  bool chainRiccatiStage(int k) {
    if constexpr (NX != 12 || NU != 4) {
      return false;
    } else {
      const Chain& c = chain_[static_cast<std::size_t>(k)];
      const MatXX& P1 = P_[k + 1];
      const auto P0c = P1.template middleCols<4>(0);
      const auto P1c = P1.template middleCols<4>(4);
      const auto P2c = P1.template middleCols<4>(8);
      MatXU& PB = PB_[k];
      PB.noalias() = c.b0 * P0c + c.b1 * P1c + c.b2 * P2c;
      auto& L = L_[k];
      L.noalias() = Rt_[k] + c.b0 * PB.template middleRows<4>(0) +
                    c.b1 * PB.template middleRows<4>(4) + c.b2 * PB.template middleRows<4>(8);
      auto& Wt = Wt_[k];
      Wt = St_[k].transpose();
      const auto B0r = PB.template middleRows<4>(0);
      const auto B1r = PB.template middleRows<4>(4);
      const auto B2r = PB.template middleRows<4>(8);
      Wt.template middleRows<4>(0) += B0r;
      Wt.template middleRows<4>(4) += c.a01 * B0r + B1r;
      Wt.template middleRows<4>(8) += c.a02 * B0r + c.a12 * B1r + B2r;
      if (!factorRbar(k)) return false;
      lowerSolveColumnsInPlace(L, Wt);
      if (k == 0) return true;
      MatXX& G = PA_[k];
      G.template middleCols<4>(0) = P0c;
      G.template middleCols<4>(4) = c.a01 * P0c + P1c;
      G.template middleCols<4>(8) = c.a02 * P0c + c.a12 * P1c + P2c;
      MatXX& P = P_[k];
      const auto G0r = G.template middleRows<4>(0);
      const auto G1r = G.template middleRows<4>(4);
      const auto G2r = G.template middleRows<4>(8);
      P.template middleRows<4>(0) += G0r;
      P.template middleRows<4>(4) += c.a01 * G0r + G1r;
      P.template middleRows<4>(8) += c.a02 * G0r + c.a12 * G1r + G2r;
      P.noalias() -= Wt.lazyProduct(Wt.transpose());
      return true;
    }
  }

  /// Solves the Newton system for the current rc1_, rc2_ (complementarity targets) and
  /// recovers the inequality steps.
  void solveNewton() {
    for (int k = 0; k <= N_; ++k) {
      gx_[k] = rdx_[k];
      if (dims_.nu[k] > 0) gu_[k] = rdu_[k];
      rowRho_[k].setZero();
      forSegments(k, [&](auto kind, auto soft, int b, int e) {
        constexpr int K = decltype(kind)::value;
        auto& out = pick<K>(gx_[k], gu_[k], rowRho_[k]);
        const double dir = K == Side::general ? 1.0 : -1.0;
        for (int i = b; i < e; ++i) {
          const Side& sd = sides_[static_cast<std::size_t>(i)];
          double rho = -rp_(i) - rc1_(i) * invLam_(i);
          if constexpr (decltype(soft)::value) {
            rhos_(i) = rs_(i) + rc2_(i) * invS_(i);
            rho += rhos_(i) * invZeta_(i);
          }
          rhot_(i) = rho;
          out(sd.index) += dir * sd.sign * d_(i) * rho;
        }
      });
      scatterRows(k, rowRho_[k], -1.0, gx_[k], gu_[k]);
    }

    // Backward sweep of the linear term.
    p_[N_] = gx_[N_];
    for (int k = N_ - 1; k >= 0; --k) {
      auto& phat = phat_[k];
      phat = p_[k + 1] + Pe_[k];
      auto& v = v_[k];
      v = gu_[k];
      if (structured_) {
        const Chain& c = chain_[static_cast<std::size_t>(k)];
        v += c.b0 * phat.template segment<4>(0) + c.b1 * phat.template segment<4>(4) +
             c.b2 * phat.template segment<4>(8);
        lowerSolveInPlace(L_[k], v);
        if (k > 0) {
          auto& p = p_[k];
          const auto h0 = phat.template segment<4>(0);
          const auto h1 = phat.template segment<4>(4);
          const auto h2 = phat.template segment<4>(8);
          p.template segment<4>(0) = gx_[k].template segment<4>(0) + h0;
          p.template segment<4>(4) = gx_[k].template segment<4>(4) + c.a01 * h0 + h1;
          p.template segment<4>(8) = gx_[k].template segment<4>(8) + c.a02 * h0 + c.a12 * h1 + h2;
          p.noalias() -= Wt_[k].lazyProduct(v);
        }
        continue;
      }
      sparseTransposeTimes(Bnz_[k], phat, v);
      lowerSolveInPlace(L_[k], v);
      if (k > 0) {
        p_[k] = gx_[k];
        sparseTransposeTimes(Anz_[k], phat, p_[k]);
        p_[k].noalias() -= Wt_[k].lazyProduct(v);
      }
    }
    // Forward rollout.
    dx_[0].setZero();
    for (int k = 0; k < N_; ++k) {
      auto& du = du_[k];
      du = v_[k];
      if (k > 0) du.noalias() += Wt_[k].transpose().lazyProduct(dx_[k]);
      upperTransposeSolveInPlace(L_[k], du);
      du = -du;
      auto& dxn = dx_[k + 1];
      dxn = req_[k];
      dynamicsTimes(k, dx_[k], du, dxn);
      dpi_[k] = p_[k + 1];
      dpi_[k].noalias() += P_[k + 1].lazyProduct(dxn);
    }
    // Inequality steps.
    for (int k = 0; k <= N_; ++k) {
      computeRowValues(k, true);
      forSegments(k, [&](auto kind, auto soft, int b, int e) {
        constexpr int K = decltype(kind)::value;
        const auto& step = pick<K>(dx_[k], du_[k], dg_[k]);
        for (int i = b; i < e; ++i) {
          const Side& sd = sides_[static_cast<std::size_t>(i)];
          dlam_(i) = d_(i) * (rhot_(i) - sd.sign * step(sd.index));
          // Hard sides keep s = nu = ds = dnu = 0, so the global loops need no branch.
          if constexpr (decltype(soft)::value) {
            ds_(i) = (dlam_(i) - rhos_(i)) * invZeta_(i);
            dnu_(i) = (-rc2_(i) - nu_(i) * ds_(i)) * invS_(i);
          }
          dt_(i) = (-rc1_(i) - t_(i) * dlam_(i)) * invLam_(i);
        }
      });
    }
  }

  /// Largest step keeping every slack and multiplier non-negative (may exceed 1).
  double maxStep() const {
    double alpha = 1e30;
    auto limit = [&alpha](double value, double step) {
      if (step < 0.0) alpha = std::min(alpha, -value / step);
    };
    // Hard sides have ds = dnu = 0 and impose no limit through them.
    for (int i = 0; i < m_; ++i) {
      limit(t_(i), dt_(i));
      limit(lam_(i), dlam_(i));
      limit(s_(i), ds_(i));
      limit(nu_(i), dnu_(i));
    }
    return alpha;
  }

  void takeStep(double alpha) {
    for (int k = 0; k <= N_; ++k) {
      if (k > 0) x_[k] += alpha * dx_[k];
      if (dims_.nu[k] > 0) u_[k] += alpha * du_[k];
      if (k < N_) pi_[k] += alpha * dpi_[k];
    }
    t_.head(m_) += alpha * dt_.head(m_);
    lam_.head(m_) += alpha * dlam_.head(m_);
    s_.head(m_) += alpha * ds_.head(m_);
    nu_.head(m_) += alpha * dnu_.head(m_);
  }

  // ---------------------------------------------------------------- output
  void writeSolution(OcpQpSolution& sol) const {
    for (int k = 0; k <= N_; ++k) {
      storeState(x_[k], sol.x[k]);
      if (dims_.nu[k] > 0) sol.u[k] = u_[k];
      if (k < N_) storeState(pi_[k], sol.pi[k]);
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
      for (int i = sideBegin_[k]; i < sideBegin_[k + 1]; ++i) {
        const Side& sd = sides_[static_cast<std::size_t>(i)];
        const bool lower = sd.sign > 0;
        switch (sd.kind) {
          case Side::state_box:
            (lower ? sol.lam_lbx : sol.lam_ubx)[k](sd.slot) = lam_(i);
            break;
          case Side::input_box:
            (lower ? sol.lam_lbu : sol.lam_ubu)[k](sd.slot) = lam_(i);
            break;
          default:
            (lower ? sol.lam_lg : sol.lam_ug)[k](sd.slot) = lam_(i);
            if (sd.soft >= 0) {
              (lower ? sol.sl : sol.su)[k](sd.soft) = s_(i);
              (lower ? sol.nu_sl : sol.nu_su)[k](sd.soft) = nu_(i);
            }
        }
      }
    }
  }

  OcpQpDims dims_;
  int N_;
  std::vector<MatXX> Q_, P_, PA_;
  std::vector<MatXU> PB_;
  std::vector<MatUX> S_, St_;
  std::vector<MatXU> Wt_;
  std::vector<MatUU> R_, Rt_, L_;
  std::vector<MatUU> Rbar_;
  std::vector<VecX> b_, q_, x_, pi_, dx_, dpi_, rdx_, req_, gx_, p_, phat_, Pe_;
  std::vector<VecU> r_, u_, du_, rdu_, gu_, v_;
  std::vector<std::vector<Nonzero>> Anz_, Bnz_, rowNz_;
  /// Chain path (detected per solve): internal state order, A and B as Chain coefficients.
  bool structured_ = false;
  std::vector<Chain> chain_;
  std::vector<char> hasS_;  ///< per stage: S_k has a nonzero
  std::vector<std::vector<int>> rowStart_, rowSoft_;
  std::vector<Eigen::VectorXd> gval_, dg_, rowLam_, rowD_, rowRho_;
  std::vector<Side> sides_;
  std::vector<int> sideBegin_;
  /// Per stage, side index boundaries [state boxes | input boxes | hard rows | soft rows].
  std::vector<std::array<int, 5>> seg_;
  int m_ = 0;
  int pairs_ = 0;
  Eigen::VectorXd t_, lam_, s_, nu_, dt_, dlam_, ds_, dnu_;
  Eigen::VectorXd rp_, rs_, d_, zeta_, rhot_, rhos_, rc1_, rc2_, invLam_, invS_, invZeta_;
  double res_stat_ = 0.0, res_stat_w_ = 0.0, res_stat_s_ = 0.0, res_eq_ = 0.0, res_ineq_ = 0.0,
         mu_ = 0.0;
  double scaleStat_ = 1.0, scaleSoft_ = 1.0, scaleDual_ = 1.0, scaleEq_ = 1.0, scaleIneq_ = 1.0,
         scalePrimal_ = 1.0;
};

}  // namespace
}  // namespace detail

namespace {

bool isCmpccShape(const OcpQpDims& dims) {
  for (int k = 0; k <= dims.N; ++k) {
    if (dims.nx[k] != 12) return false;
    if (dims.nu[k] != (k < dims.N ? 4 : 0)) return false;
  }
  return true;
}

bool sameDims(const OcpQpDims& a, const OcpQpDims& b) {
  return a.N == b.N && a.nx == b.nx && a.nu == b.nu && a.nbx == b.nbx && a.nbu == b.nbu &&
         a.ng == b.ng && a.ns == b.ns;
}

}  // namespace

IpmWorkspace::IpmWorkspace(const OcpQpDims& dims) : dims_(dims) {
  dims_.validate();
  fixed_size_ = isCmpccShape(dims_);
  if (fixed_size_) {
    kernel_ = std::make_unique<detail::IpmKernel<12, 4>>(dims_);
  } else {
    kernel_ = std::make_unique<detail::IpmKernel<Eigen::Dynamic, Eigen::Dynamic>>(dims_);
  }
}

IpmWorkspace::~IpmWorkspace() = default;
IpmWorkspace::IpmWorkspace(IpmWorkspace&&) noexcept = default;
IpmWorkspace& IpmWorkspace::operator=(IpmWorkspace&&) noexcept = default;

IpmInfo solveOcpQp(const OcpQp& qp, const IpmSettings& settings, IpmWorkspace& workspace,
                   OcpQpSolution& solution) {
  const auto start = std::chrono::steady_clock::now();
  if (!sameDims(qp.dims, workspace.dims_)) {
    throw std::invalid_argument("solveOcpQp: problem dims differ from the workspace dims");
  }
  if (!sameDims(solution.dims, workspace.dims_)) {
    throw std::invalid_argument("solveOcpQp: solution dims differ from the workspace dims");
  }
  IpmInfo info;
  workspace.kernel_->solve(qp, settings, solution, info);
  info.solve_time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  return info;
}

IpmSolver::IpmSolver(const OcpQpDims& dims, const IpmSettings& settings)
    : settings_(settings), workspace_(dims) {
  settings_.validate();
}

const IpmInfo& IpmSolver::solve(const OcpQp& qp, OcpQpSolution& solution) {
  // A warm start from an unsolved guess (the first call, or after a failure) is worse than a
  // cold start: it begins with small, unbalanced multipliers far from the central path.
  if (settings_.warm_start && !last_solved_) {
    IpmSettings cold = settings_;
    cold.warm_start = false;
    info_ = solveOcpQp(qp, cold, workspace_, solution);
  } else {
    info_ = solveOcpQp(qp, settings_, workspace_, solution);
  }
  last_solved_ = info_.status == IpmStatus::solved;
  return info_;
}

void IpmSolver::setSettings(const IpmSettings& settings) {
  settings.validate();
  settings_ = settings;
}

}  // namespace cmpcc
