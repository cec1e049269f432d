#include "cmpcc/qp/ipm_solver.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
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

/// A nonzero of a sparse stage matrix: M(row, col) = value.
struct Nonzero {
  int row;
  int col;
  double value;
};

/// A list with a fixed capacity (allocated by reserve(), outside the solve): push_back is a
/// plain store, without std::vector's growth path that the compiler does not inline.
template <typename T>
class List {
 public:
  void reserve(std::size_t capacity) { data_.resize(capacity); }
  void clear() { size_ = 0; }
  /// Sets the size (within the capacity); the entries are then written through data().
  void resizeTo(std::size_t size) {
    assert(size <= data_.size());
    size_ = size;
  }
  void push_back(const T& value) {
    assert(size_ < data_.size());
    data_[size_++] = value;
  }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  const T& operator[](std::size_t i) const { return data_[i]; }
  const T* begin() const { return data_.data(); }
  const T* end() const { return data_.data() + size_; }

 private:
  std::vector<T> data_;
  std::size_t size_ = 0;
};

/// A run [begin, end) of a nonzero list that shares one row or column `index`.
struct Span {
  int index;
  int begin;
  int end;
};

/// One finite side of a bound: sign * (a' w) - beta + s >= 0 (s only for soft rows).
/// Lower side: sign = +1, beta = lb. Upper side: sign = -1, beta = -ub.
struct Side {
  enum Kind : int { state_box = 0, input_box = 1, general = 2 };
  int kind;
  int stage;
  int slot;  ///< position in the box list (box) or row index (general)
  int soft;  ///< position in idxs, or -1 for a hard side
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

/// In-place Cholesky of a small SPD matrix (lower triangle); `inv` receives the reciprocals
/// of the diagonal, so that the triangular solves multiply instead of divide (a division is
/// ~15 cycles on their critical path). Returns false when a pivot is not positive: the Riccati
/// recursion lost definiteness.
template <typename Mat, typename Vec>
bool choleskyInPlace(Mat& m, Vec& inv) {
  const Eigen::Index n = m.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    double pivot = m(j, j);
    for (Eigen::Index k = 0; k < j; ++k) pivot -= m(j, k) * m(j, k);
    if (!(pivot > 0.0)) return false;
    const double l = std::sqrt(pivot);
    const double il = 1.0 / l;
    m(j, j) = l;
    inv(j) = il;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double v = m(i, j);
      for (Eigen::Index k = 0; k < j; ++k) v -= m(i, k) * m(j, k);
      m(i, j) = v * il;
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
template <typename MatL, typename VecI, typename MatB>
void lowerSolveInPlace(const MatL& L, const VecI& inv, MatB& B) {
  for (Eigen::Index i = 0; i < L.rows(); ++i) {
    for (Eigen::Index j = 0; j < i; ++j) B.row(i) -= L(i, j) * B.row(j);
    B.row(i) *= inv(i);
  }
}

/// Solves X L' = B in place for lower-triangular L, i.e. the transpose of lowerSolveInPlace
/// on B' (the columns of B are contiguous).
template <typename MatL, typename VecI, typename MatB>
void lowerSolveColumnsInPlace(const MatL& L, const VecI& inv, MatB& B) {
  for (Eigen::Index i = 0; i < L.rows(); ++i) {
    for (Eigen::Index j = 0; j < i; ++j) B.col(i) -= L(i, j) * B.col(j);
    B.col(i) *= inv(i);
  }
}

/// Solves L' x = b in place.
template <typename MatL, typename VecI, typename Vec>
void upperTransposeSolveInPlace(const MatL& L, const VecI& inv, Vec& b) {
  for (Eigen::Index i = L.rows() - 1; i >= 0; --i) {
    double v = b(i);
    for (Eigen::Index j = i + 1; j < L.rows(); ++j) v -= L(j, i) * b(j);
    b(i) = v * inv(i);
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
    sizeAll(Linv_, nuk, one);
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
    rowHessP_.resize(stages);
    rowSpan_.resize(stages);
    colNz_.resize(stages);
    colSpan_.resize(stages);
    rowHessS_.resize(stages);
    rowHessR_.resize(stages);
    rowSoft_.resize(stages);
    stageOffset_.assign(stages + 1, 0);
    int maxColumns = 0;
    for (std::size_t k = 0; k < stages; ++k) {
      maxColumns = std::max(maxColumns, dims_.nx[k] + dims_.nu[k]);
    }
    colCount_.assign(static_cast<std::size_t>(maxColumns) + 1, 0);
    std::size_t sides = 0;
    for (std::size_t k = 0; k < stages; ++k) {
      const int nx = dims_.nx[k], nu = dims_.nu[k], ng = dims_.ng[k];
      Anz_[k].reserve(static_cast<std::size_t>(nxk1(k) * nx));
      Bnz_[k].reserve(static_cast<std::size_t>(nxk1(k) * nu));
      rowNz_[k].reserve(static_cast<std::size_t>(ng * (nx + nu)));
      rowHessP_[k].reserve(static_cast<std::size_t>(ng * nx * nx));
      rowSpan_[k].reserve(static_cast<std::size_t>(ng));
      colNz_[k].reserve(static_cast<std::size_t>(ng * (nx + nu)));
      colSpan_[k].reserve(static_cast<std::size_t>(nx + nu));
      rowHessS_[k].reserve(static_cast<std::size_t>(ng * nx * nu));
      rowHessR_[k].reserve(static_cast<std::size_t>(ng * nu * nu));
      rowSoft_[k].assign(static_cast<std::size_t>(ng), -1);
      stageOffset_[k + 1] = stageOffset_[k] + nx + nu + ng;
      sides += 2 * static_cast<std::size_t>(dims_.nbx[k] + dims_.nbu[k] + ng);
    }
    sides_.reserve(sides);
    flat_.reserve(sides);
    const auto cap = static_cast<Eigen::Index>(sides);
    for (Eigen::VectorXd* v :
         {&t_,       &lam_,  &s_,    &nu_,   &dt_,   &dlam_,     &ds_,  &dnu_,    &rp_,
          &rs_,      &d_,    &sd_,   &rhot_, &rhos_, &rc1_,      &rc2_, &invLam_, &invS_,
          &invZeta_, &sign_, &beta_, &z_,    &Z_,    &gathered_, &coef_}) {
      *v = Eigen::VectorXd::Zero(cap);
    }
    stageBuffer_ = Eigen::VectorXd::Zero(stageOffset_[stages]);
    stageAccum_ = Eigen::VectorXd::Zero(stageOffset_[stages]);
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

    const int h = mh_, ms = m_ - mh_;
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
      // Predictor (affine scaling): target zero complementarity. Sides [0, mh) are hard
      // (no soft slack), [mh, m) soft.
      rc1_.head(m_) = lam_.head(m_).cwiseProduct(t_.head(m_));
      rc2_.segment(h, ms) = nu_.segment(h, ms).cwiseProduct(s_.segment(h, ms));
      solveNewton();
      const double alphaAff = maxStep(1.0);
      const double muAff = ((lam_.head(m_) + alphaAff * dlam_.head(m_)).array() *
                            (t_.head(m_) + alphaAff * dt_.head(m_)).array())
                               .sum() +
                           ((nu_.segment(h, ms) + alphaAff * dnu_.segment(h, ms)).array() *
                            (s_.segment(h, ms) + alphaAff * ds_.segment(h, ms)).array())
                               .sum();
      const double ratio = mu_ > 0.0 ? muAff / std::max(pairs_, 1) / mu_ : 0.0;
      const double sigma = std::min(1.0, ratio * ratio * ratio);
      // Never aim below a tenth of the complementarity tolerance: pushing mu further only
      // inflates the barrier weights lam / t (to 1e15 and more), the Riccati factors lose
      // accuracy and the stationarity residual grows instead of shrinking.
      const double target = std::max(sigma * mu_, 0.1 * settings.tol_complementarity);
      // Corrector: centring plus the second-order term of the affine step.
      rc1_.head(m_).array() = lam_.head(m_).array() * t_.head(m_).array() +
                              dlam_.head(m_).array() * dt_.head(m_).array() - target;
      rc2_.segment(h, ms).array() = nu_.segment(h, ms).array() * s_.segment(h, ms).array() +
                                    dnu_.segment(h, ms).array() * ds_.segment(h, ms).array() -
                                    target;
      solveNewton();
      // alpha = min(1, tau * alpha_max) = tau * min(1 / tau, alpha_max).
      const double tau = settings.fraction_to_boundary;
      const double alpha = tau * maxStep(1.0 / tau);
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
    flat_.clear();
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

      // General rows: nonzeros over the stacked stage vector [x; u].
      auto& nz = rowNz_[k];
      nz.clear();
      auto& soft = rowSoft_[k];
      std::fill(soft.begin(), soft.end(), -1);
      for (int s = 0; s < dims_.ns[k]; ++s) soft[static_cast<std::size_t>(qp.idxs[k][s])] = s;
      for (int i = 0; i < ng; ++i) {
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
      // Spans of each row's nonzeros, and the same nonzeros ordered by column.
      rowSpan_[k].clear();
      for (std::size_t e0 = 0; e0 < nz.size();) {
        std::size_t e1 = e0;
        while (e1 < nz.size() && nz[e1].row == nz[e0].row) ++e1;
        rowSpan_[k].push_back({nz[e0].row, static_cast<int>(e0), static_cast<int>(e1)});
        e0 = e1;
      }
      colNz_[k].clear();
      colSpan_[k].clear();
      // Counting sort by column (stable: rows stay in order within a column).
      int* count = colCount_.data();
      std::fill(count, count + nx + nu + 1, 0);
      for (const Nonzero& n : nz) ++count[n.col + 1];
      for (int col = 0; col < nx + nu; ++col) count[col + 1] += count[col];
      for (int col = 0; col < nx + nu; ++col) {
        if (count[col + 1] > count[col]) colSpan_[k].push_back({col, count[col], count[col + 1]});
      }
      colNz_[k].resizeTo(nz.size());
      Nonzero* sorted = colNz_[k].data();
      for (const Nonzero& n : nz) sorted[count[n.col]++] = n;
      // Products a_j a_l of each row's nonzeros, by target (P, S~ or R~) and column-major
      // position: the barrier Hessian d_row a a' is then one multiply-add per entry.
      rowHessP_[k].clear();
      rowHessS_[k].clear();
      rowHessR_[k].clear();
      for (std::size_t e0 = 0; e0 < nz.size();) {
        std::size_t e1 = e0;
        while (e1 < nz.size() && nz[e1].row == nz[e0].row) ++e1;
        for (std::size_t a = e0; a < e1; ++a) {
          for (std::size_t c = e0; c < e1; ++c) {
            const Nonzero& na = nz[a];
            const Nonzero& nc = nz[c];
            const double v = na.value * nc.value;
            if (na.col < nx && nc.col < nx) {
              rowHessP_[k].push_back({na.row, na.col + nx * nc.col, v});
            } else if (na.col < nx) {
              rowHessS_[k].push_back({na.row, (nc.col - nx) + nu * na.col, v});  // S~(u, x)
            } else if (nc.col >= nx) {
              rowHessR_[k].push_back({na.row, (na.col - nx) + nu * (nc.col - nx), v});
            }
          }
        }
        e0 = e1;
      }
    }
    // Sides: every hard side of every stage first, then every soft side, so that the
    // per-iteration side loops are two contiguous, branch-free, vectorisable ranges.
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1) mh_ = static_cast<int>(sides_.size());
      for (int k = 0; k <= N_; ++k) {
        const int nx = dims_.nx[k], nu = dims_.nu[k], ng = dims_.ng[k];
        const int base = stageOffset_[static_cast<std::size_t>(k)];
        auto add = [&](const Side& side, int local) {
          sides_.push_back(side);
          flat_.push_back(base + local);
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
                const int index = kind == Side::state_box ? px(idx[j]) : idx[j];
                add({kind, k, static_cast<int>(j), -1, 1.0, lb(jj), 0.0, 0.0}, offset + index);
                maxBound = std::max(maxBound, std::abs(lb(jj)));
              }
            }
            for (std::size_t j = 0; j < idx.size(); ++j) {
              const auto jj = static_cast<Eigen::Index>(j);
              if (std::isfinite(ub(jj))) {
                const int index = kind == Side::state_box ? px(idx[j]) : idx[j];
                add({kind, k, static_cast<int>(j), -1, -1.0, -ub(jj), 0.0, 0.0}, offset + index);
                maxBound = std::max(maxBound, std::abs(ub(jj)));
              }
            }
          };
          addBox(Side::state_box, qp.idxbx[k], qp.lbx[k], qp.ubx[k], 0);
          addBox(Side::input_box, qp.idxbu[k], qp.lbu[k], qp.ubu[k], nx);
        }
        const auto& soft = rowSoft_[k];
        for (int i = 0; i < ng; ++i) {
          const int sp = soft[static_cast<std::size_t>(i)];
          if ((sp >= 0) != (pass == 1)) continue;
          const double z = sp >= 0 ? qp.zs[k](sp) : 0.0;
          const double Z = sp >= 0 ? qp.Zs[k](sp) : 0.0;
          if (sp >= 0) maxSoft = std::max(maxSoft, z);
          const double lo = qp.lg[k](i), hi = qp.ug[k](i);
          if (sp < 0 && lo > hi) consistent = false;
          if (std::isfinite(lo)) {
            add({Side::general, k, i, sp, 1.0, lo, z, Z}, nx + nu + i);
            maxBound = std::max(maxBound, std::abs(lo));
          }
          if (std::isfinite(hi)) {
            add({Side::general, k, i, sp, -1.0, -hi, z, Z}, nx + nu + i);
            maxBound = std::max(maxBound, std::abs(hi));
          }
        }
      }
    }
    m_ = static_cast<int>(sides_.size());
    pairs_ = mh_ + 2 * (m_ - mh_);
    for (int i = 0; i < m_; ++i) {
      const Side& sd = sides_[static_cast<std::size_t>(i)];
      sign_(i) = sd.sign;
      beta_(i) = sd.beta;
      z_(i) = sd.z;
      Z_(i) = sd.Z;
    }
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
  static void buildNonzeros(const Mat& m, List<Nonzero>& nz) {
    nz.clear();
    for (int j = 0; j < m.cols(); ++j) {
      for (int i = 0; i < m.rows(); ++i) {
        if (m(i, j) != 0.0) nz.push_back({i, j, m(i, j)});
      }
    }
  }

  // ---------------------------------------------------------------- side gather / scatter
  // Every stage owns the segment [x; u; g] (g = general row values) of a flat buffer; a side
  // refers to one entry of it (flat_), so gathering the side values and scattering the side
  // terms are single loops over the sides, whatever their kind.

  /// gathered_(i) = a_i' w for every side, at the iterate (x, u) or the step (dx, du).
  void gatherSides(bool step) {
    double* w = stageBuffer_.data();
    for (int k = 0; k <= N_; ++k) {
      const int nx = dims_.nx[k], nu = dims_.nu[k];
      double* seg = w + stageOffset_[static_cast<std::size_t>(k)];
      Eigen::Map<Eigen::VectorXd>(seg, nx) = step ? dx_[k] : x_[k];
      if (nu > 0) Eigen::Map<Eigen::VectorXd>(seg + nx, nu) = step ? du_[k] : u_[k];
      double* g = seg + nx + nu;
      for (int i = 0; i < dims_.ng[k]; ++i) g[i] = 0.0;
      // Row by row, summed in a register (a sum through memory stalls on every nonzero).
      const Nonzero* nz = rowNz_[k].data();
      for (const Span& r : rowSpan_[k]) {
        double v = 0.0;
        for (int e = r.begin; e < r.end; ++e) v += nz[e].value * seg[nz[e].col];
        g[r.index] = v;
      }
    }
    const int* f = flat_.data();
    for (int i = 0; i < m_; ++i) gathered_(i) = w[f[i]];
  }

  /// stageAccum_ = sum over sides of coef_(i) e_{flat(i)}, then the row entries are pushed
  /// onto the [x; u] entries through C, D (only over the rows' nonzeros).
  void scatterSides(bool rows) {
    double* acc = stageAccum_.data();
    std::memset(acc, 0, sizeof(double) * static_cast<std::size_t>(stageAccum_.size()));
    const int* f = flat_.data();
    for (int i = 0; i < m_; ++i) acc[f[i]] += coef_(i);
    if (!rows) return;
    for (int k = 0; k <= N_; ++k) {
      double* seg = acc + stageOffset_[static_cast<std::size_t>(k)];
      const double* g = seg + dims_.nx[k] + dims_.nu[k];
      // Column by column over the column-ordered copy of the nonzeros (register sums).
      const Nonzero* nz = colNz_[k].data();
      for (const Span& c : colSpan_[k]) {
        double v = seg[c.index];
        for (int e = c.begin; e < c.end; ++e) v += nz[e].value * g[nz[e].row];
        seg[c.index] = v;
      }
    }
  }

  template <typename VX, typename VU>
  void subtractAccum(int k, VX& outx, VU& outu) const {
    const int nx = dims_.nx[k], nu = dims_.nu[k];
    const double* seg = stageAccum_.data() + stageOffset_[static_cast<std::size_t>(k)];
    outx -= Eigen::Map<const Eigen::VectorXd>(seg, nx);
    if (nu > 0) outu -= Eigen::Map<const Eigen::VectorXd>(seg + nx, nu);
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
    gatherSides(false);
    const double floor = warm ? settings.warm_start_min_slack : 1.0;
    // Warm: lam * t >= muw (nu * s >= muw) by raising the multiplier.
    const double muw = warm ? settings.warm_start_min_complementarity : 0.0;
    for (int i = 0; i < m_; ++i) {
      const Side& sd = sides_[static_cast<std::size_t>(i)];
      const int k = sd.stage;
      const double r0 = sd.sign * gathered_(i) - sd.beta;
      double lam = 0.0, nu = 0.0, s = 0.0;
      if (warm) {
        lam = warmMultiplier(sd, sol);
        if (sd.soft >= 0) {
          s = sd.sign > 0 ? sol.sl[k](sd.soft) : sol.su[k](sd.soft);
          nu = sd.sign > 0 ? sol.nu_sl[k](sd.soft) : sol.nu_su[k](sd.soft);
        }
      }
      if (sd.soft >= 0) {
        // Warm: an unused soft slack (nu ~ z) may start at muw / z, so that nu * s ~ muw like
        // every other pair (the floor alone gave nu * s = z * floor = 0.1 for z = 1e3, ten
        // times the mean complementarity of everything else, and slow steps when the pairs
        // had to catch up). A violated row still gets s = floor - r0.
        const double sFloor = warm && muw > 0.0 ? std::min(floor, muw / sd.z) : floor;
        s = std::max({s, sFloor, floor - r0});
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
        lam_(i) = warm ? std::max({lam, floor, muw / t_(i)}) : half;
        // A warm guess with nu = 0 (e.g. a fresh solution) would leave z unbalanced.
        nu_(i) = warm ? std::max({nu, floor, sd.z + sd.Z * s - lam_(i), muw / s}) : half;
      } else {
        lam_(i) = warm ? std::max({lam, floor, muw / t_(i)}) : settings.mu0 / t_(i);
        nu_(i) = 0.0;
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

  static double warmMultiplier(const Side& sd, const OcpQpSolution& sol) {
    const bool lower = sd.sign > 0;
    const int k = sd.stage;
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
    res_stat_w_ = res_eq_ = 0.0;
    const int h = mh_, ms = m_ - mh_;
    // Inequality residuals, soft stationarity and complementarity over the two side ranges.
    gatherSides(false);
    rp_.head(m_).array() = sign_.head(m_).array() * gathered_.head(m_).array() -
                           beta_.head(m_).array() - t_.head(m_).array();
    rp_.segment(h, ms) += s_.segment(h, ms);
    rs_.segment(h, ms).array() = z_.segment(h, ms).array() +
                                 Z_.segment(h, ms).array() * s_.segment(h, ms).array() -
                                 lam_.segment(h, ms).array() - nu_.segment(h, ms).array();
    res_ineq_ = m_ > 0 ? rp_.head(m_).cwiseAbs().maxCoeff() : 0.0;
    res_stat_s_ = ms > 0 ? rs_.segment(h, ms).cwiseAbs().maxCoeff() : 0.0;
    const double comp = lam_.head(m_).dot(t_.head(m_)) + nu_.segment(h, ms).dot(s_.segment(h, ms));
    // Multiplier terms of the stationarity: - sum_i sign_i lam_i a_i.
    coef_.head(m_) = sign_.head(m_).cwiseProduct(lam_.head(m_));
    scatterSides(true);
    for (int k = 0; k <= N_; ++k) {
      const int nu = dims_.nu[k];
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
      subtractAccum(k, rdx_[k], rdu_[k]);
      if (k > 0) res_stat_w_ = std::max(res_stat_w_, rdx_[k].cwiseAbs().maxCoeff());
      if (nu > 0) res_stat_w_ = std::max(res_stat_w_, rdu_[k].cwiseAbs().maxCoeff());
    }
    mu_ = pairs_ > 0 ? comp / pairs_ : 0.0;
    res_stat_ = std::max(res_stat_w_, res_stat_s_);
  }

  /// out += M v for a sparse stage matrix.
  template <typename V, typename Out>
  static void sparseTimes(const List<Nonzero>& nz, const V& v, Out& out) {
    for (const Nonzero& n : nz) out(n.row) += n.value * v(n.col);
  }
  /// out += M' v.
  template <typename V, typename Out>
  static void sparseTransposeTimes(const List<Nonzero>& nz, const V& v, Out& out) {
    for (const Nonzero& n : nz) out(n.col) += n.value * v(n.row);
  }

  void fillInfo(IpmInfo& info) const {
    info.res_stationarity = res_stat_;
    info.res_equality = res_eq_;
    info.res_inequality = res_ineq_;
    info.res_complementarity = mu_;
  }

  /// 1/2 x'Qx + q'x + u'Sx + 1/2 u'Ru + r'u + the soft terms at the current iterate. On the
  /// dynamic-size kernel a product expression such as x.dot(Q * x) evaluates into a heap
  /// temporary, so the products go through gx_, gu_ (preallocated scratch of solveNewton, free
  /// here); the fixed-size kernel's temporaries live on the stack.
  double objective() {
    double f = 0.0;
    for (int k = 0; k <= N_; ++k) {
      if constexpr (NX == Eigen::Dynamic || NU == Eigen::Dynamic) {
        auto& Qx = gx_[k];
        Qx.noalias() = Q_[k].lazyProduct(x_[k]);
        f += 0.5 * x_[k].dot(Qx) + q_[k].dot(x_[k]);
        if (dims_.nu[k] > 0) {
          auto& Mu = gu_[k];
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
    const int h = mh_, ms = m_ - mh_;
    // Barrier weights: hard d = lam / t; soft zeta = Z + nu / s, d = 1 / (1 / zeta + t / lam).
    // One division per pair (divisions bound this loop): hard 1 / (lam t) gives 1 / lam and
    // d = lam^2 / (lam t); soft 1 / (lam s) gives 1 / lam and 1 / s.
    {
      auto lam = lam_.head(h).array();
      auto t = t_.head(h).array();
      auto r = rhot_.head(h).array();  // scratch, overwritten by solveNewton
      r = (lam * t).inverse();
      invLam_.head(h).array() = t * r;
      d_.head(h).array() = lam * lam * r;
      auto lams = lam_.segment(h, ms).array();
      auto ss = s_.segment(h, ms).array();
      auto rs = rhot_.segment(h, ms).array();
      rs = (lams * ss).inverse();
      invLam_.segment(h, ms).array() = ss * rs;
      invS_.segment(h, ms).array() = lams * rs;
    }
    invZeta_.segment(h, ms) =
        (Z_.segment(h, ms) + nu_.segment(h, ms).cwiseProduct(invS_.segment(h, ms))).cwiseInverse();
    d_.segment(h, ms) =
        (invZeta_.segment(h, ms) + t_.segment(h, ms).cwiseProduct(invLam_.segment(h, ms)))
            .cwiseInverse();
    sd_.head(m_) = sign_.head(m_).cwiseProduct(d_.head(m_));
    // Diagonal terms d e e' of the boxes and the row weights, through the stage buffer.
    coef_.head(m_) = d_.head(m_);
    scatterSides(false);
    for (int k = 0; k <= N_; ++k) {
      const int nx = dims_.nx[k], nu = dims_.nu[k];
      const double* acc = stageAccum_.data() + stageOffset_[static_cast<std::size_t>(k)];
      // The barrier-augmented Q~ is assembled straight into P_k, which the Riccati recursion
      // starts from (P_k = Q~_k + A'PA - W'W), saving a 12 x 12 copy per stage.
      P_[k] = Q_[k];
      P_[k].diagonal() += Eigen::Map<const Eigen::VectorXd>(acc, nx);
      if (nu > 0) {
        St_[k] = S_[k];
        Rt_[k] = R_[k];
        Rt_[k].diagonal() += Eigen::Map<const Eigen::VectorXd>(acc + nx, nu);
      }
      // Rows: d_row * a a' over the rows' nonzero products (lists built at set-up).
      const double* rowD = acc + nx + nu;
      double* P = P_[k].data();
      for (const Nonzero& n : rowHessP_[k]) P[n.col] += rowD[n.row] * n.value;
      if (nu > 0) {
        double* St = St_[k].data();
        double* Rt = Rt_[k].data();
        for (const Nonzero& n : rowHessS_[k]) St[n.col] += rowD[n.row] * n.value;
        for (const Nonzero& n : rowHessR_[k]) Rt[n.col] += rowD[n.row] * n.value;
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
      lowerSolveColumnsInPlace(L, Linv_[k], Wt);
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
    if (choleskyInPlace(L, Linv_[k])) return true;
    // Cancellation in P = Qbar - W'W (barrier weights of 1e12 and more late in the solve)
    // can leave Rbar numerically indefinite: retry once with a small diagonal shift.
    L = Rbar_[k];
    const double shift = 1e-9 * (1.0 + Rbar_[k].diagonal().cwiseAbs().maxCoeff());
    L.diagonal().array() += shift;
    return choleskyInPlace(L, Linv_[k]);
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
      lowerSolveColumnsInPlace(L, Linv_[k], Wt);
      if (k == 0) return true;
      MatXX& G = PA_[k];
      G.template middleCols<4>(0) = P0c;
      G.template middleCols<4>(4) = c.a01 * P0c + P1c;
      G.template middleCols<4>(8) = c.a02 * P0c + c.a12 * P1c + P2c;
      // P_k = Q~ + A'G - W'W on the lower block triangle (block rows of A'G: [G0; a01 G0 + G1;
      // a02 G0 + a12 G1 + G2]), then the upper blocks mirrored.
      MatXX& P = P_[k];
      P.template block<4, 4>(0, 0) += G.template block<4, 4>(0, 0);
      P.template block<4, 8>(4, 0) +=
          c.a01 * G.template block<4, 8>(0, 0) + G.template block<4, 8>(4, 0);
      P.template block<4, 12>(8, 0) += c.a02 * G.template block<4, 12>(0, 0) +
                                       c.a12 * G.template block<4, 12>(4, 0) +
                                       G.template block<4, 12>(8, 0);
      for (int bj = 0; bj < 3; ++bj) {
        const auto Wj = Wt.template middleRows<4>(4 * bj);
        for (int bi = bj; bi < 3; ++bi) {
          P.template block<4, 4>(4 * bi, 4 * bj).noalias() -=
              Wt.template middleRows<4>(4 * bi).lazyProduct(Wj.transpose());
        }
      }
      for (int bj = 0; bj < 3; ++bj) {
        for (int bi = bj + 1; bi < 3; ++bi) {
          P.template block<4, 4>(4 * bj, 4 * bi) =
              P.template block<4, 4>(4 * bi, 4 * bj).transpose();
        }
      }
      return true;
    }
  }

  /// Solves the Newton system for the current rc1_, rc2_ (complementarity targets) and
  /// recovers the inequality steps.
  void solveNewton() {
    const int h = mh_, ms = m_ - mh_;
    // Eliminated inequality terms: rho = -rp - rc1 / lam (+ (rs + rc2 / s) / zeta if soft);
    // the gradient gets - sum_i sign_i d_i rho_i a_i.
    rhot_.head(m_).array() =
        -rp_.head(m_).array() - rc1_.head(m_).array() * invLam_.head(m_).array();
    rhos_.segment(h, ms).array() =
        rs_.segment(h, ms).array() + rc2_.segment(h, ms).array() * invS_.segment(h, ms).array();
    rhot_.segment(h, ms).array() += rhos_.segment(h, ms).array() * invZeta_.segment(h, ms).array();
    coef_.head(m_) = sd_.head(m_).cwiseProduct(rhot_.head(m_));
    scatterSides(true);
    for (int k = 0; k <= N_; ++k) {
      gx_[k] = rdx_[k];
      if (dims_.nu[k] > 0) gu_[k] = rdu_[k];
      subtractAccum(k, gx_[k], gu_[k]);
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
        lowerSolveInPlace(L_[k], Linv_[k], v);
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
      lowerSolveInPlace(L_[k], Linv_[k], v);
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
      upperTransposeSolveInPlace(L_[k], Linv_[k], du);
      du = -du;
      auto& dxn = dx_[k + 1];
      dxn = req_[k];
      dynamicsTimes(k, dx_[k], du, dxn);
      dpi_[k] = p_[k + 1];
      dpi_[k].noalias() += P_[k + 1].lazyProduct(dxn);
    }
    // Inequality steps: dlam = d (rho - sign a'dw), dt = (-rc1 - t dlam) / lam; soft sides
    // also ds = (dlam - rhos) / zeta, dnu = (-rc2 - nu ds) / s.
    gatherSides(true);
    dlam_.head(m_).array() =
        d_.head(m_).array() *
        (rhot_.head(m_).array() - sign_.head(m_).array() * gathered_.head(m_).array());
    dt_.head(m_).array() = (-rc1_.head(m_).array() - t_.head(m_).array() * dlam_.head(m_).array()) *
                           invLam_.head(m_).array();
    ds_.segment(h, ms).array() = (dlam_.segment(h, ms).array() - rhos_.segment(h, ms).array()) *
                                 invZeta_.segment(h, ms).array();
    dnu_.segment(h, ms).array() =
        (-rc2_.segment(h, ms).array() - nu_.segment(h, ms).array() * ds_.segment(h, ms).array()) *
        invS_.segment(h, ms).array();
  }

  /// min(cap, largest step keeping every slack and multiplier non-negative). A ratio -v/dv
  /// is only formed when v + alpha dv < 0 for the current alpha (rare, well predicted).
  double maxStep(double cap) const {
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

  void takeStep(double alpha) {
    const int h = mh_, ms = m_ - mh_;
    for (int k = 0; k <= N_; ++k) {
      if (k > 0) x_[k] += alpha * dx_[k];
      if (dims_.nu[k] > 0) u_[k] += alpha * du_[k];
      if (k < N_) pi_[k] += alpha * dpi_[k];
    }
    t_.head(m_) += alpha * dt_.head(m_);
    lam_.head(m_) += alpha * dlam_.head(m_);
    s_.segment(h, ms) += alpha * ds_.segment(h, ms);
    nu_.segment(h, ms) += alpha * dnu_.segment(h, ms);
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
    }
    for (int i = 0; i < m_; ++i) {
      const Side& sd = sides_[static_cast<std::size_t>(i)];
      const int k = sd.stage;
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

  OcpQpDims dims_;
  int N_;
  std::vector<MatXX> Q_, P_, PA_;
  std::vector<MatXU> PB_;
  std::vector<MatUX> S_, St_;
  std::vector<MatXU> Wt_;
  std::vector<MatUU> R_, Rt_, L_;
  std::vector<MatUU> Rbar_;
  std::vector<VecX> b_, q_, x_, pi_, dx_, dpi_, rdx_, req_, gx_, p_, phat_, Pe_;
  std::vector<VecU> r_, u_, du_, rdu_, gu_, v_, Linv_;
  std::vector<List<Nonzero>> Anz_, Bnz_, rowNz_;
  /// Per stage, the products of each row's nonzeros: {row, column-major entry, a_j a_l} for
  /// P (x, x), S~ (u, x) and R~ (u, u).
  std::vector<List<Nonzero>> rowHessP_, rowHessS_, rowHessR_;
  /// Per stage: [begin, end) of each row's nonzeros in rowNz_ (index = row), and the nonzeros
  /// ordered by column in colNz_ with their spans (index = column of [x; u]).
  std::vector<List<Span>> rowSpan_, colSpan_;
  std::vector<List<Nonzero>> colNz_;
  std::vector<int> colCount_;  ///< counting-sort scratch, max(nx + nu) + 1
  /// Chain path (detected per solve): internal state order, A and B as Chain coefficients.
  bool structured_ = false;
  std::vector<Chain> chain_;
  std::vector<char> hasS_;  ///< per stage: S_k has a nonzero
  std::vector<std::vector<int>> rowSoft_;
  /// Stage k owns [stageOffset_[k], stageOffset_[k+1]) = [x; u; g] of the flat buffers.
  std::vector<int> stageOffset_;
  Eigen::VectorXd stageBuffer_, stageAccum_;
  List<Side> sides_;
  List<int> flat_;  ///< per side: its entry of the flat stage buffer
  int m_ = 0;       ///< sides
  int mh_ = 0;      ///< hard sides: [0, mh_) hard, [mh_, m_) soft
  int pairs_ = 0;   ///< complementarity pairs: mh_ + 2 (m_ - mh_)
  Eigen::VectorXd t_, lam_, s_, nu_, dt_, dlam_, ds_, dnu_;
  Eigen::VectorXd rp_, rs_, d_, sd_, rhot_, rhos_, rc1_, rc2_, invLam_, invS_, invZeta_;
  Eigen::VectorXd sign_, beta_, z_, Z_, gathered_, coef_;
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
