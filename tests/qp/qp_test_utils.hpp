#pragma once
// Shared helpers of the QP tests: seeded problem generators, a KKT checker that uses only the
// problem and the returned solution (none of the solver's internals), and an ALGLIB reference.

#include <libalglib/optimization.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "cmpcc/qp/ocp_qp.hpp"
#include "cmpcc/qp/ocp_qp_solution.hpp"
#include "cmpcc/qp/standard_form.hpp"

namespace cmpcc::test {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Bit-reproducible uniform numbers on any platform (own transform of mt19937_64 output).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int integer(int lo, int hi) {  // inclusive
    return lo + static_cast<int>(engine_() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  bool coin(double p) { return uniform() < p; }
  Eigen::VectorXd vector(int n, double lo, double hi) {
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v(i) = uniform(lo, hi);
    return v;
  }
  Eigen::MatrixXd matrix(int r, int c, double lo, double hi) {
    Eigen::MatrixXd m(r, c);
    for (int j = 0; j < c; ++j)
      for (int i = 0; i < r; ++i) m(i, j) = uniform(lo, hi);
    return m;
  }

 private:
  std::mt19937_64 engine_;
};

/// CMPCC triple-integrator model blocks (exact zero-order hold on jerk).
inline Eigen::MatrixXd cmpccA(double dt) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(12, 12);
  for (int a = 0; a < 4; ++a) {
    const int o = 3 * a;
    A(o, o) = A(o + 1, o + 1) = A(o + 2, o + 2) = 1.0;
    A(o, o + 1) = A(o + 1, o + 2) = dt;
    A(o, o + 2) = 0.5 * dt * dt;
  }
  return A;
}
inline Eigen::MatrixXd cmpccB(double dt) {
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(12, 4);
  for (int a = 0; a < 4; ++a) {
    B(3 * a, a) = dt * dt * dt / 6.0;
    B(3 * a + 1, a) = 0.5 * dt * dt;
    B(3 * a + 2, a) = dt;
  }
  return B;
}

struct CmpccOptions {
  int N = 20;
  int min_rows = 4;
  int max_rows = 12;
  bool soft = true;
  double soft_weight = 1e3;
  double rho = 0.5;
  double jerk_weight = 1e-4;  ///< R = jerk_weight * I
};

/// A random CMPCC-shaped QP that is feasible by construction: boxes and tube rows are placed
/// around a random trajectory of the model (rows with margins in [0.02, 0.8] m, boxes with
/// margins in [0.05, 2], so a fraction of them is active at the optimum). The contouring cost
/// pulls towards a random straight reference that the trajectory does not follow.
inline OcpQp randomCmpccQp(Rng& rng, const CmpccOptions& opt) {
  const double dt = 0.05;
  const int N = opt.N;
  OcpQpDims dims(N, 12, 4);
  std::vector<int> rows(N + 1, 0);
  for (int k = 1; k <= N; ++k) {
    dims.nbx[k] = 9;
    rows[k] = rng.integer(opt.min_rows, opt.max_rows);
    dims.ng[k] = rows[k];
    dims.ns[k] = opt.soft ? rows[k] : 0;
  }
  for (int k = 0; k < N; ++k) dims.nbu[k] = 4;
  OcpQp qp(dims);
  const Eigen::MatrixXd A = cmpccA(dt), B = cmpccB(dt);
  // Feasible trajectory.
  std::vector<Eigen::VectorXd> xs(N + 1), us(N);
  xs[0] = Eigen::VectorXd::Zero(12);
  for (int a = 0; a < 3; ++a) {
    xs[0](3 * a) = rng.uniform(-2, 2);
    xs[0](3 * a + 1) = rng.uniform(-2, 2);
    xs[0](3 * a + 2) = rng.uniform(-1, 1);
  }
  xs[0](9) = rng.uniform(0, 5);
  xs[0](10) = rng.uniform(0.3, 1.0);
  xs[0](11) = rng.uniform(-0.5, 0.5);
  for (int k = 0; k < N; ++k) {
    us[k] = rng.vector(4, -5, 5);
    xs[k + 1] = A * xs[k] + B * us[k];
  }
  qp.x0 = xs[0];
  const Eigen::Vector3d g = rng.vector(3, -1.5, 1.5);
  const Eigen::Vector3d c = Eigen::Vector3d(xs[0](0), xs[0](3), xs[0](6)) + rng.vector(3, -1, 1);
  const std::vector<int> boxed = {1, 2, 4, 5, 7, 8, 9, 10, 11};
  for (int k = 0; k <= N; ++k) {
    if (k < N) {
      qp.A[k] = A;
      qp.B[k] = B;
      qp.R[k] = opt.jerk_weight * Eigen::MatrixXd::Identity(4, 4);
      for (int j = 0; j < 4; ++j) {
        qp.lbu[k](j) = us[k](j) - rng.uniform(0.05, 2.0);
        qp.ubu[k](j) = us[k](j) + rng.uniform(0.05, 2.0);
      }
    }
    if (k == 0) continue;
    const int pos[4] = {0, 3, 6, 9};
    Eigen::Matrix4d H = Eigen::Matrix4d::Zero();
    H.topLeftCorner<3, 3>().setIdentity();
    H.topRightCorner<3, 1>() = -g;
    H.bottomLeftCorner<1, 3>() = -g.transpose();
    H(3, 3) = g.dot(g);
    H *= 2.0;
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) qp.Q[k](pos[i], pos[j]) = H(i, j);
    }
    for (int i = 0; i < 3; ++i) {
      qp.q[k](pos[i]) = -2.0 * c(i);
    }
    qp.q[k](9) = 2.0 * g.dot(c);
    qp.q[k](10) = -opt.rho;
    qp.idxbx[k] = boxed;
    for (int j = 0; j < 9; ++j) {
      const double v = xs[k](boxed[j]);
      qp.lbx[k](j) = v - rng.uniform(0.05, 2.0);
      qp.ubx[k](j) = v + rng.uniform(0.05, 2.0);
    }
    for (int i = 0; i < rows[k]; ++i) {
      Eigen::Vector3d n = rng.vector(3, -1, 1);
      if (n.norm() < 1e-3) n = Eigen::Vector3d::UnitX();
      n.normalize();
      for (int a = 0; a < 3; ++a) qp.C[k](i, 3 * a) = n(a);
      qp.ug[k](i) = n.dot(Eigen::Vector3d(xs[k](0), xs[k](3), xs[k](6))) + rng.uniform(0.02, 0.8);
    }
    for (int s = 0; s < dims.ns[k]; ++s) qp.zs[k](s) = opt.soft_weight;
  }
  qp.dynamics = DynamicsKind::integrator_chain;  // cmpccA, cmpccB: the CMPCC chains
  return qp;
}

/// A random general-shape QP (dense A, B, C, D; cross terms S; per-stage sizes may vary),
/// feasible by construction around a random trajectory.
inline OcpQp randomGeneralQp(Rng& rng, int N, bool varying_sizes) {
  OcpQpDims dims;
  dims.N = N;
  for (auto* v : {&dims.nx, &dims.nu, &dims.nbx, &dims.nbu, &dims.ng, &dims.ns}) {
    v->assign(N + 1, 0);
  }
  const int nx0 = rng.integer(2, 6), nu0 = rng.integer(1, 3);
  for (int k = 0; k <= N; ++k) {
    dims.nx[k] = varying_sizes ? rng.integer(2, 6) : nx0;
    dims.nu[k] = k < N ? (varying_sizes ? rng.integer(1, 3) : nu0) : 0;
    dims.nbx[k] = k > 0 ? rng.integer(0, dims.nx[k]) : 0;
    dims.nbu[k] = rng.integer(0, dims.nu[k]);
    dims.ng[k] = rng.integer(0, 3);
    dims.ns[k] = rng.integer(0, dims.ng[k]);
  }
  OcpQp qp(dims);
  std::vector<Eigen::VectorXd> xs(N + 1), us(N + 1);
  xs[0] = rng.vector(dims.nx[0], -1, 1);
  qp.x0 = xs[0];
  for (int k = 0; k <= N; ++k) {
    const int nx = dims.nx[k], nu = dims.nu[k];
    us[k] = rng.vector(nu, -1, 1);
    if (k < N) {
      Eigen::MatrixXd A = rng.matrix(dims.nx[k + 1], nx, -1, 1);
      A *= 0.9 / std::max(1.0, A.norm() / std::sqrt(static_cast<double>(nx)));
      qp.A[k] = A;
      qp.B[k] = rng.matrix(dims.nx[k + 1], nu, -1, 1);
      qp.b[k] = rng.vector(dims.nx[k + 1], -0.1, 0.1);
      xs[k + 1] = qp.A[k] * xs[k] + qp.B[k] * us[k] + qp.b[k];
    }
    // Joint PSD Hessian with PSD (possibly singular) Q and PD R.
    const Eigen::MatrixXd G = rng.matrix(nx + nu, nx + nu - 1, -1, 1);
    Eigen::MatrixXd H = G * G.transpose();
    H.bottomRightCorner(nu, nu) += 0.1 * Eigen::MatrixXd::Identity(nu, nu);
    qp.Q[k] = H.topLeftCorner(nx, nx);
    qp.S[k] = H.bottomLeftCorner(nu, nx);
    qp.R[k] = H.bottomRightCorner(nu, nu);
    qp.q[k] = rng.vector(nx, -2, 2);
    qp.r[k] = rng.vector(nu, -2, 2);
    std::vector<int> perm(static_cast<std::size_t>(nx));
    for (int i = 0; i < nx; ++i) perm[i] = i;
    for (int j = 0; j < dims.nbx[k]; ++j) {
      std::swap(perm[j], perm[rng.integer(j, nx - 1)]);
      qp.idxbx[k][j] = perm[j];
      const double v = xs[k](perm[j]);
      qp.lbx[k](j) = rng.coin(0.2) ? -kInf : v - rng.uniform(0.0, 0.5);
      qp.ubx[k](j) = rng.coin(0.2) ? kInf : v + rng.uniform(0.0, 0.5);
    }
    std::vector<int> permu(static_cast<std::size_t>(nu));
    for (int i = 0; i < nu; ++i) permu[i] = i;
    for (int j = 0; j < dims.nbu[k]; ++j) {
      std::swap(permu[j], permu[rng.integer(j, nu - 1)]);
      qp.idxbu[k][j] = permu[j];
      const double v = us[k](permu[j]);
      qp.lbu[k](j) = v - rng.uniform(0.0, 0.5);
      qp.ubu[k](j) = rng.coin(0.2) ? kInf : v + rng.uniform(0.0, 0.5);
    }
    qp.C[k] = rng.matrix(dims.ng[k], nx, -1, 1);
    qp.D[k] = rng.matrix(dims.ng[k], nu, -1, 1);
    for (int i = 0; i < dims.ng[k]; ++i) {
      const double g = qp.C[k].row(i).dot(xs[k]) + qp.D[k].row(i).dot(us[k]);
      qp.lg[k](i) = rng.coin(0.3) ? -kInf : g - rng.uniform(0.0, 0.3);
      qp.ug[k](i) = g + rng.uniform(0.0, 0.3);
    }
    for (int s = 0; s < dims.ns[k]; ++s) qp.zs[k](s) = rng.uniform(1, 10);
  }
  return qp;
}

/// Residual inf-norms recomputed from the problem and a solution.
struct KktResiduals {
  double stationarity = 0.0;
  double equality = 0.0;
  double inequality = 0.0;        ///< bound violation (with slacks), and negative slacks
  double dual_feasibility = 0.0;  ///< negative multipliers, soft multiplier above z + Z s
  double complementarity = 0.0;   ///< max |multiplier * constraint margin|
  double worst() const {
    return std::max({stationarity, equality, inequality, dual_feasibility, complementarity});
  }
};

inline KktResiduals checkKkt(const OcpQp& qp, const OcpQpSolution& sol) {
  KktResiduals res;
  const OcpQpDims& d = qp.dims;
  auto upd = [](double& slot, double v) { slot = std::max(slot, std::abs(v)); };
  auto comp = [&](double lam, double margin) {
    res.dual_feasibility = std::max(res.dual_feasibility, -lam);
    if (std::isfinite(margin)) upd(res.complementarity, lam * margin);
  };
  for (int k = 0; k <= d.N; ++k) {
    const Eigen::VectorXd& x = k == 0 ? qp.x0 : sol.x[k];
    const Eigen::VectorXd& u = sol.u[k];
    Eigen::VectorXd gx = qp.Q[k] * x + qp.q[k];
    Eigen::VectorXd gu = qp.R[k] * u + qp.r[k];
    if (d.nu[k] > 0) {
      gx += qp.S[k].transpose() * u;
      gu += qp.S[k] * x;
    }
    if (k < d.N) {
      gx += qp.A[k].transpose() * sol.pi[k];
      gu += qp.B[k].transpose() * sol.pi[k];
      const Eigen::VectorXd e = qp.A[k] * x + qp.B[k] * u + qp.b[k] - sol.x[k + 1];
      upd(res.equality, e.cwiseAbs().maxCoeff());
    }
    if (k > 0) gx -= sol.pi[k - 1];
    for (int j = 0; j < d.nbx[k]; ++j) {
      const int i = qp.idxbx[k][j];
      gx(i) -= sol.lam_lbx[k](j) - sol.lam_ubx[k](j);
      res.inequality = std::max({res.inequality, qp.lbx[k](j) - x(i), x(i) - qp.ubx[k](j)});
      comp(sol.lam_lbx[k](j), x(i) - qp.lbx[k](j));
      comp(sol.lam_ubx[k](j), qp.ubx[k](j) - x(i));
    }
    for (int j = 0; j < d.nbu[k]; ++j) {
      const int i = qp.idxbu[k][j];
      gu(i) -= sol.lam_lbu[k](j) - sol.lam_ubu[k](j);
      res.inequality = std::max({res.inequality, qp.lbu[k](j) - u(i), u(i) - qp.ubu[k](j)});
      comp(sol.lam_lbu[k](j), u(i) - qp.lbu[k](j));
      comp(sol.lam_ubu[k](j), qp.ubu[k](j) - u(i));
    }
    std::vector<int> soft(static_cast<std::size_t>(d.ng[k]), -1);
    for (int s = 0; s < d.ns[k]; ++s) soft[static_cast<std::size_t>(qp.idxs[k][s])] = s;
    for (int i = 0; i < d.ng[k]; ++i) {
      const double lamNet = sol.lam_lg[k](i) - sol.lam_ug[k](i);
      gx -= qp.C[k].row(i).transpose() * lamNet;
      gu -= qp.D[k].row(i).transpose() * lamNet;
      const double g = qp.C[k].row(i).dot(x) + qp.D[k].row(i).dot(u);
      const int s = soft[static_cast<std::size_t>(i)];
      const double sl = s >= 0 ? sol.sl[k](s) : 0.0;
      const double su = s >= 0 ? sol.su[k](s) : 0.0;
      res.inequality = std::max({res.inequality, qp.lg[k](i) - g - sl, g - qp.ug[k](i) - su});
      comp(sol.lam_lg[k](i), g + sl - qp.lg[k](i));
      comp(sol.lam_ug[k](i), qp.ug[k](i) + su - g);
      if (s >= 0) {
        const double z = qp.zs[k](s), Z = qp.Zs[k](s);
        const double sides[2][2] = {{sl, sol.lam_lg[k](i)}, {su, sol.lam_ug[k](i)}};
        for (const auto& side : sides) {
          const double nu = z + Z * side[0] - side[1];  // multiplier of s >= 0
          res.inequality = std::max(res.inequality, -side[0]);
          res.dual_feasibility = std::max(res.dual_feasibility, -nu);
          upd(res.complementarity, nu * side[0]);
        }
      }
    }
    if (k > 0) upd(res.stationarity, gx.cwiseAbs().maxCoeff());
    if (d.nu[k] > 0) upd(res.stationarity, gu.cwiseAbs().maxCoeff());
  }
  return res;
}

/// Primal objective recomputed from the problem (soft penalties included).
inline double objectiveOf(const OcpQp& qp, const OcpQpSolution& sol) {
  const StandardFormQp sf = toStandardForm(qp);
  return sf.objective(stackSolution(qp, sol));
}

struct AlglibResult {
  Eigen::VectorXd z;
  double objective = 0.0;
  int termination = 0;
};

/// Solves the standard form with ALGLIB's sparse interior-point QP solver.
inline AlglibResult solveWithAlglib(const StandardFormQp& sf, double eps = 1e-11,
                                    bool autoscale = false) {
  alglib::minqpstate state;
  alglib::minqpcreate(sf.n, state);
  alglib::sparsematrix P;
  alglib::sparsecreate(sf.n, sf.n, static_cast<alglib::ae_int_t>(sf.P.size()), P);
  for (const Triplet& t : sf.P) alglib::sparseset(P, t.row, t.col, t.value);
  alglib::minqpsetquadratictermsparse(state, P, true);
  alglib::real_1d_array q;
  q.setcontent(sf.n, sf.q.data());
  alglib::minqpsetlinearterm(state, q);
  // Rows with a single unit entry (boxes, slack signs) become ALGLIB box constraints, which its
  // interior-point method keeps feasible to rounding; the other rows stay general.
  std::vector<int> count(static_cast<std::size_t>(sf.m), 0);
  for (const Triplet& t : sf.A) ++count[static_cast<std::size_t>(t.row)];
  Eigen::VectorXd bl = Eigen::VectorXd::Constant(sf.n, -kInf);
  Eigen::VectorXd bu = Eigen::VectorXd::Constant(sf.n, kInf);
  std::vector<int> general(static_cast<std::size_t>(sf.m), -1);
  int mg = 0;
  for (const Triplet& t : sf.A) {
    const auto r = static_cast<std::size_t>(t.row);
    if (count[r] == 1 && t.value == 1.0 && sf.l(t.row) != sf.u(t.row)) {
      bl(t.col) = std::max(bl(t.col), sf.l(t.row));
      bu(t.col) = std::min(bu(t.col), sf.u(t.row));
      count[r] = -1;
    }
  }
  for (int i = 0; i < sf.m; ++i) {
    if (count[static_cast<std::size_t>(i)] >= 0) general[static_cast<std::size_t>(i)] = mg++;
  }
  alglib::real_1d_array bndl, bndu;
  bndl.setlength(sf.n);
  bndu.setlength(sf.n);
  for (int j = 0; j < sf.n; ++j) {
    bndl[j] = std::isfinite(bl(j)) ? bl(j) : alglib::fp_neginf;
    bndu[j] = std::isfinite(bu(j)) ? bu(j) : alglib::fp_posinf;
  }
  alglib::minqpsetbc(state, bndl, bndu);
  alglib::sparsematrix A;
  alglib::sparsecreate(std::max(mg, 1), sf.n, static_cast<alglib::ae_int_t>(sf.A.size()), A);
  alglib::real_1d_array al, au;
  al.setlength(std::max(mg, 1));
  au.setlength(std::max(mg, 1));
  for (const Triplet& t : sf.A) {
    const int g = general[static_cast<std::size_t>(t.row)];
    if (g >= 0) alglib::sparseset(A, g, t.col, t.value);
  }
  for (int i = 0; i < sf.m; ++i) {
    const int g = general[static_cast<std::size_t>(i)];
    if (g < 0) continue;
    al[g] = std::isfinite(sf.l(i)) ? sf.l(i) : alglib::fp_neginf;
    au[g] = std::isfinite(sf.u(i)) ? sf.u(i) : alglib::fp_posinf;
  }
  alglib::sparseconverttocrs(A);
  if (mg > 0) alglib::minqpsetlc2(state, A, al, au, mg);
  if (autoscale) alglib::minqpsetscaleautodiag(state);
  alglib::minqpsetalgosparseipm(state, eps);
  alglib::minqpoptimize(state);
  alglib::real_1d_array z;
  alglib::minqpreport rep;
  alglib::minqpresults(state, z, rep);
  AlglibResult out;
  out.termination = static_cast<int>(rep.terminationtype);
  out.z = Eigen::Map<const Eigen::VectorXd>(z.getcontent(), sf.n);
  out.objective = sf.objective(out.z);
  return out;
}

}  // namespace cmpcc::test
