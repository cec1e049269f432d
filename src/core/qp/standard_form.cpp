#include "cmpcc/qp/standard_form.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace cmpcc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Column offsets of each stage's x_k (k >= 1), u_k and soft slacks in the stacked vector.
struct Layout {
  std::vector<int> x, u, s;
  int n = 0;
  explicit Layout(const OcpQpDims& d) : x(d.N + 1, -1), u(d.N + 1, -1), s(d.N + 1, -1) {
    for (int k = 0; k <= d.N; ++k) {
      if (k > 0) {
        x[k] = n;
        n += d.nx[k];
      }
      u[k] = n;
      n += d.nu[k];
    }
    for (int k = 0; k <= d.N; ++k) {
      s[k] = n;
      n += 2 * d.ns[k];
    }
  }
};

}  // namespace

double StandardFormQp::objective(const Eigen::VectorXd& z) const {
  double f = constant + q.dot(z);
  for (const Triplet& t : P) {
    const double w = t.value * z(t.row) * z(t.col);
    f += t.row == t.col ? 0.5 * w : w;
  }
  return f;
}

StandardFormQp toStandardForm(const OcpQp& qp) {
  qp.validate();
  const OcpQpDims& d = qp.dims;
  const Layout lay(d);
  StandardFormQp out;
  out.n = lay.n;
  out.q = Eigen::VectorXd::Zero(lay.n);
  out.constant = 0.5 * qp.x0.dot(qp.Q[0] * qp.x0) + qp.q[0].dot(qp.x0);
  std::vector<double> lo, hi;
  auto addRow = [&](double l, double u) {
    lo.push_back(l);
    hi.push_back(u);
    return static_cast<int>(lo.size()) - 1;
  };
  auto addEntry = [&](std::vector<Triplet>& m, int r, int c, double v) {
    if (v != 0.0) m.push_back({r, c, v});
  };

  for (int k = 0; k <= d.N; ++k) {
    const int nx = d.nx[k], nu = d.nu[k];
    if (k > 0) {
      for (int j = 0; j < nx; ++j) {
        for (int i = 0; i <= j; ++i) addEntry(out.P, lay.x[k] + i, lay.x[k] + j, qp.Q[k](i, j));
        out.q(lay.x[k] + j) = qp.q[k](j);
      }
      for (int i = 0; i < nu; ++i) {
        for (int j = 0; j < nx; ++j) addEntry(out.P, lay.x[k] + j, lay.u[k] + i, qp.S[k](i, j));
      }
    }
    for (int j = 0; j < nu; ++j) {
      for (int i = 0; i <= j; ++i) addEntry(out.P, lay.u[k] + i, lay.u[k] + j, qp.R[k](i, j));
      out.q(lay.u[k] + j) = qp.r[k](j);
    }
    if (k == 0 && nu > 0) out.q.segment(lay.u[0], nu) += qp.S[0] * qp.x0;
    for (int s = 0; s < d.ns[k]; ++s) {
      for (int side = 0; side < 2; ++side) {
        const int c = lay.s[k] + 2 * s + side;
        out.q(c) = qp.zs[k](s);
        addEntry(out.P, c, c, qp.Zs[k](s));
      }
    }
  }

  // Dynamics: A x_k + B u_k - x_{k+1} = -b_k.
  for (int k = 0; k < d.N; ++k) {
    Eigen::VectorXd rhs = -qp.b[k];
    if (k == 0) rhs -= qp.A[0] * qp.x0;
    for (int i = 0; i < d.nx[k + 1]; ++i) {
      const int row = addRow(rhs(i), rhs(i));
      if (k > 0) {
        for (int j = 0; j < d.nx[k]; ++j) addEntry(out.A, row, lay.x[k] + j, qp.A[k](i, j));
      }
      for (int j = 0; j < d.nu[k]; ++j) addEntry(out.A, row, lay.u[k] + j, qp.B[k](i, j));
      addEntry(out.A, row, lay.x[k + 1] + i, -1.0);
    }
  }
  for (int k = 0; k <= d.N; ++k) {
    for (int j = 0; j < d.nbx[k]; ++j) {
      addEntry(out.A, addRow(qp.lbx[k](j), qp.ubx[k](j)), lay.x[k] + qp.idxbx[k][j], 1.0);
    }
    for (int j = 0; j < d.nbu[k]; ++j) {
      addEntry(out.A, addRow(qp.lbu[k](j), qp.ubu[k](j)), lay.u[k] + qp.idxbu[k][j], 1.0);
    }
    std::vector<int> soft(static_cast<std::size_t>(d.ng[k]), -1);
    for (int s = 0; s < d.ns[k]; ++s) soft[static_cast<std::size_t>(qp.idxs[k][s])] = s;
    for (int i = 0; i < d.ng[k]; ++i) {
      double shift = 0.0;  // stage 0: C_0 x_0 is data
      if (k == 0) shift = qp.C[0].row(i).dot(qp.x0);
      auto rowEntries = [&](int row) {
        if (k > 0) {
          for (int j = 0; j < d.nx[k]; ++j) addEntry(out.A, row, lay.x[k] + j, qp.C[k](i, j));
        }
        for (int j = 0; j < d.nu[k]; ++j) addEntry(out.A, row, lay.u[k] + j, qp.D[k](i, j));
      };
      const double l = qp.lg[k](i) - shift, u = qp.ug[k](i) - shift;
      const int s = soft[static_cast<std::size_t>(i)];
      if (s < 0) {
        rowEntries(addRow(l, u));
      } else {
        const int lowerRow = addRow(l, kInf);
        rowEntries(lowerRow);
        addEntry(out.A, lowerRow, lay.s[k] + 2 * s, 1.0);
        const int upperRow = addRow(-kInf, u);
        rowEntries(upperRow);
        addEntry(out.A, upperRow, lay.s[k] + 2 * s + 1, -1.0);
      }
    }
  }
  for (int k = 0; k <= d.N; ++k) {
    for (int c = 0; c < 2 * d.ns[k]; ++c) addEntry(out.A, addRow(0.0, kInf), lay.s[k] + c, 1.0);
  }
  out.m = static_cast<int>(lo.size());
  out.l = Eigen::Map<const Eigen::VectorXd>(lo.data(), out.m);
  out.u = Eigen::Map<const Eigen::VectorXd>(hi.data(), out.m);
  return out;
}

Eigen::VectorXd stackSolution(const OcpQp& qp, const OcpQpSolution& sol) {
  const OcpQpDims& d = qp.dims;
  const Layout lay(d);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(lay.n);
  for (int k = 0; k <= d.N; ++k) {
    if (k > 0) z.segment(lay.x[k], d.nx[k]) = sol.x[k];
    if (d.nu[k] > 0) z.segment(lay.u[k], d.nu[k]) = sol.u[k];
    for (int s = 0; s < d.ns[k]; ++s) {
      z(lay.s[k] + 2 * s) = sol.sl[k](s);
      z(lay.s[k] + 2 * s + 1) = sol.su[k](s);
    }
  }
  return z;
}

void unstackSolution(const OcpQp& qp, const Eigen::VectorXd& z, OcpQpSolution& sol) {
  const OcpQpDims& d = qp.dims;
  const Layout lay(d);
  if (z.size() != lay.n) {
    throw std::invalid_argument("unstackSolution: vector has " + std::to_string(z.size()) +
                                " entries, expected " + std::to_string(lay.n));
  }
  sol.x[0] = qp.x0;
  for (int k = 0; k <= d.N; ++k) {
    if (k > 0) sol.x[k] = z.segment(lay.x[k], d.nx[k]);
    if (d.nu[k] > 0) sol.u[k] = z.segment(lay.u[k], d.nu[k]);
    for (int s = 0; s < d.ns[k]; ++s) {
      sol.sl[k](s) = z(lay.s[k] + 2 * s);
      sol.su[k](s) = z(lay.s[k] + 2 * s + 1);
    }
  }
}

}  // namespace cmpcc
