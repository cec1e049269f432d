#include "cmpcc/qp/ocp_qp.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cmpcc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void fail(const std::string& field, int k, const std::string& what) {
  throw std::invalid_argument("OcpQp: " + field + "[" + std::to_string(k) + "] " + what);
}

template <typename Derived>
void checkMatrix(const Eigen::MatrixBase<Derived>& m, Eigen::Index rows, Eigen::Index cols,
                 const char* field, int k) {
  if (m.rows() != rows || m.cols() != cols) {
    fail(field, k,
         "is " + std::to_string(m.rows()) + "x" + std::to_string(m.cols()) + ", expected " +
             std::to_string(rows) + "x" + std::to_string(cols));
  }
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      if (!std::isfinite(m(i, j))) {
        fail(field, k,
             "entry (" + std::to_string(i) + "," + std::to_string(j) + ") is not finite (" +
                 std::to_string(m(i, j)) + ")");
      }
    }
  }
}

void checkBounds(const Eigen::VectorXd& v, Eigen::Index size, const char* field, int k) {
  if (v.size() != size) {
    fail(field, k,
         "has " + std::to_string(v.size()) + " entries, expected " + std::to_string(size));
  }
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (std::isnan(v(i))) fail(field, k, "entry " + std::to_string(i) + " is NaN");
  }
}

void checkIndices(const std::vector<int>& idx, int count, int range, const char* field, int k) {
  if (static_cast<int>(idx.size()) != count) {
    fail(field, k,
         "has " + std::to_string(idx.size()) + " indices, expected " + std::to_string(count));
  }
  for (std::size_t i = 0; i < idx.size(); ++i) {
    if (idx[i] < 0 || idx[i] >= range) {
      fail(field, k,
           "index " + std::to_string(idx[i]) + " out of range [0, " + std::to_string(range) + ")");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (idx[j] == idx[i]) fail(field, k, "repeats index " + std::to_string(idx[i]));
    }
  }
}

std::vector<int> iota(int n) {
  std::vector<int> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = i;
  return v;
}

}  // namespace

OcpQp::OcpQp(const OcpQpDims& d) : dims(d) {
  dims.validate();
  const int N = dims.N;
  const auto stages = static_cast<std::size_t>(N) + 1;
  x0 = Eigen::VectorXd::Zero(dims.nx[0]);
  A.resize(N);
  B.resize(N);
  b.resize(N);
  for (int k = 0; k < N; ++k) {
    A[k] = Eigen::MatrixXd::Zero(dims.nx[k + 1], dims.nx[k]);
    B[k] = Eigen::MatrixXd::Zero(dims.nx[k + 1], dims.nu[k]);
    b[k] = Eigen::VectorXd::Zero(dims.nx[k + 1]);
  }
  Q.resize(stages);
  S.resize(stages);
  R.resize(stages);
  q.resize(stages);
  r.resize(stages);
  idxbx.resize(stages);
  lbx.resize(stages);
  ubx.resize(stages);
  idxbu.resize(stages);
  lbu.resize(stages);
  ubu.resize(stages);
  C.resize(stages);
  D.resize(stages);
  lg.resize(stages);
  ug.resize(stages);
  idxs.resize(stages);
  zs.resize(stages);
  Zs.resize(stages);
  for (int k = 0; k <= N; ++k) {
    const int nx = dims.nx[k], nu = dims.nu[k], ng = dims.ng[k];
    Q[k] = Eigen::MatrixXd::Zero(nx, nx);
    S[k] = Eigen::MatrixXd::Zero(nu, nx);
    R[k] = Eigen::MatrixXd::Zero(nu, nu);
    q[k] = Eigen::VectorXd::Zero(nx);
    r[k] = Eigen::VectorXd::Zero(nu);
    idxbx[k] = iota(dims.nbx[k]);
    lbx[k] = Eigen::VectorXd::Constant(dims.nbx[k], -kInf);
    ubx[k] = Eigen::VectorXd::Constant(dims.nbx[k], kInf);
    idxbu[k] = iota(dims.nbu[k]);
    lbu[k] = Eigen::VectorXd::Constant(dims.nbu[k], -kInf);
    ubu[k] = Eigen::VectorXd::Constant(dims.nbu[k], kInf);
    C[k] = Eigen::MatrixXd::Zero(ng, nx);
    D[k] = Eigen::MatrixXd::Zero(ng, nu);
    lg[k] = Eigen::VectorXd::Constant(ng, -kInf);
    ug[k] = Eigen::VectorXd::Constant(ng, kInf);
    idxs[k] = iota(dims.ns[k]);
    zs[k] = Eigen::VectorXd::Ones(dims.ns[k]);
    Zs[k] = Eigen::VectorXd::Zero(dims.ns[k]);
  }
}

namespace {

/// Stage k's A, B have the integrator-chain structure, exactly.
bool chainStage(const OcpQp& qp, int k) {
  const Eigen::MatrixXd& A = qp.A[static_cast<std::size_t>(k)];
  const Eigen::MatrixXd& B = qp.B[static_cast<std::size_t>(k)];
  if (A.rows() != 12 || A.cols() != 12 || B.rows() != 12 || B.cols() != 4) return false;
  const double a3[3][3] = {{1.0, A(0, 1), A(0, 2)}, {0.0, 1.0, A(1, 2)}, {0.0, 0.0, 1.0}};
  const double b3[3] = {B(0, 0), B(1, 0), B(2, 0)};
  for (int c = 0; c < 12; ++c) {
    for (int r = 0; r < 12; ++r) {
      if (A(r, c) != (r / 3 == c / 3 ? a3[r % 3][c % 3] : 0.0)) return false;
    }
  }
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 12; ++r) {
      if (B(r, c) != (r / 3 == c ? b3[r % 3] : 0.0)) return false;
    }
  }
  return true;
}

}  // namespace

bool hasIntegratorChainDynamics(const OcpQp& qp) {
  const int N = qp.dims.N;
  if (N < 1 || static_cast<int>(qp.A.size()) != N || static_cast<int>(qp.B.size()) != N) {
    return false;
  }
  for (int k = 0; k < N; ++k) {
    if (!chainStage(qp, k)) return false;
  }
  return true;
}

void OcpQp::validate() const {
  dims.validate();
  const int N = dims.N;
  const auto stages = static_cast<std::size_t>(N) + 1;
  auto checkCount = [&](std::size_t have, std::size_t want, const char* field) {
    if (have != want) {
      throw std::invalid_argument("OcpQp: " + std::string(field) + " has " + std::to_string(have) +
                                  " stages, expected " + std::to_string(want));
    }
  };
  checkCount(A.size(), static_cast<std::size_t>(N), "A");
  checkCount(B.size(), static_cast<std::size_t>(N), "B");
  checkCount(b.size(), static_cast<std::size_t>(N), "b");
  for (const auto& [field, size] : {std::pair<const char*, std::size_t>{"Q", Q.size()},
                                    {"S", S.size()},
                                    {"R", R.size()},
                                    {"q", q.size()},
                                    {"r", r.size()},
                                    {"idxbx", idxbx.size()},
                                    {"lbx", lbx.size()},
                                    {"ubx", ubx.size()},
                                    {"idxbu", idxbu.size()},
                                    {"lbu", lbu.size()},
                                    {"ubu", ubu.size()},
                                    {"C", C.size()},
                                    {"D", D.size()},
                                    {"lg", lg.size()},
                                    {"ug", ug.size()},
                                    {"idxs", idxs.size()},
                                    {"zs", zs.size()},
                                    {"Zs", Zs.size()}}) {
    checkCount(size, stages, field);
  }
  checkMatrix(x0, dims.nx[0], 1, "x0", 0);
  for (int k = 0; k < N; ++k) {
    checkMatrix(A[k], dims.nx[k + 1], dims.nx[k], "A", k);
    checkMatrix(B[k], dims.nx[k + 1], dims.nu[k], "B", k);
    checkMatrix(b[k], dims.nx[k + 1], 1, "b", k);
  }
  if (dynamics == DynamicsKind::integrator_chain) {
    if (N < 1) fail("dynamics", 0, "is integrator_chain but the horizon has no stage");
    for (int k = 0; k < N; ++k) {
      if (!chainStage(*this, k)) {
        fail("A", k,
             "and B do not have the declared integrator-chain structure (dynamics = "
             "integrator_chain: four identical unit upper-triangular 3x3 blocks, nx = 12, nu = 4)");
      }
    }
  }
  for (int k = 0; k <= N; ++k) {
    const int nx = dims.nx[k], nu = dims.nu[k], ng = dims.ng[k];
    checkMatrix(Q[k], nx, nx, "Q", k);
    checkMatrix(S[k], nu, nx, "S", k);
    checkMatrix(R[k], nu, nu, "R", k);
    checkMatrix(q[k], nx, 1, "q", k);
    checkMatrix(r[k], nu, 1, "r", k);
    const double qscale = 1.0 + Q[k].cwiseAbs().maxCoeff();
    if (nx > 0 && (Q[k] - Q[k].transpose()).cwiseAbs().maxCoeff() > 1e-9 * qscale) {
      fail("Q", k, "is not symmetric");
    }
    const double rscale = 1.0 + (nu > 0 ? R[k].cwiseAbs().maxCoeff() : 0.0);
    if (nu > 0 && (R[k] - R[k].transpose()).cwiseAbs().maxCoeff() > 1e-9 * rscale) {
      fail("R", k, "is not symmetric");
    }
    checkIndices(idxbx[k], dims.nbx[k], nx, "idxbx", k);
    checkBounds(lbx[k], dims.nbx[k], "lbx", k);
    checkBounds(ubx[k], dims.nbx[k], "ubx", k);
    checkIndices(idxbu[k], dims.nbu[k], nu, "idxbu", k);
    checkBounds(lbu[k], dims.nbu[k], "lbu", k);
    checkBounds(ubu[k], dims.nbu[k], "ubu", k);
    checkMatrix(C[k], ng, nx, "C", k);
    checkMatrix(D[k], ng, nu, "D", k);
    checkBounds(lg[k], ng, "lg", k);
    checkBounds(ug[k], ng, "ug", k);
    checkIndices(idxs[k], dims.ns[k], ng, "idxs", k);
    checkMatrix(zs[k], dims.ns[k], 1, "zs", k);
    checkMatrix(Zs[k], dims.ns[k], 1, "Zs", k);
    for (int i = 0; i < dims.ns[k]; ++i) {
      if (!(zs[k](i) > 0.0)) fail("zs", k, "entry " + std::to_string(i) + " must be > 0");
      if (Zs[k](i) < 0.0) fail("Zs", k, "entry " + std::to_string(i) + " must be >= 0");
    }
  }
}

}  // namespace cmpcc
