#include "cmpcc/qp/ocp_qp_solution.hpp"

#include <algorithm>
#include <stdexcept>

namespace cmpcc {

OcpQpSolution::OcpQpSolution(const OcpQpDims& d) : dims(d) {
  dims.validate();
  const int N = dims.N;
  const auto stages = static_cast<std::size_t>(N) + 1;
  x.resize(stages);
  u.resize(stages);
  pi.resize(static_cast<std::size_t>(N));
  for (auto* v :
       {&lam_lbx, &lam_ubx, &lam_lbu, &lam_ubu, &lam_lg, &lam_ug, &sl, &su, &nu_sl, &nu_su}) {
    v->resize(stages);
  }
  for (int k = 0; k <= N; ++k) {
    x[k] = Eigen::VectorXd::Zero(dims.nx[k]);
    u[k] = Eigen::VectorXd::Zero(dims.nu[k]);
    if (k < N) pi[k] = Eigen::VectorXd::Zero(dims.nx[k + 1]);
    lam_lbx[k] = lam_ubx[k] = Eigen::VectorXd::Zero(dims.nbx[k]);
    lam_lbu[k] = lam_ubu[k] = Eigen::VectorXd::Zero(dims.nbu[k]);
    lam_lg[k] = lam_ug[k] = Eigen::VectorXd::Zero(dims.ng[k]);
    sl[k] = su[k] = nu_sl[k] = nu_su[k] = Eigen::VectorXd::Zero(dims.ns[k]);
  }
}

double OcpQpSolution::maxSlack() const {
  double worst = 0.0;
  for (std::size_t k = 0; k < sl.size(); ++k) {
    if (sl[k].size() > 0) worst = std::max(worst, sl[k].maxCoeff());
    if (su[k].size() > 0) worst = std::max(worst, su[k].maxCoeff());
  }
  return worst;
}

namespace {
// Stage k takes stage k+1 where the sizes agree; otherwise it keeps its own value. Over a run
// of equal sizes the storage is swapped down the run (no copy), and only the run's last stage,
// which keeps its value, is copied back from the stage that now holds it.
template <typename Vectors>
void shiftStages(Vectors& v, std::size_t count) {
  std::size_t k = 0;
  while (k + 1 < count) {
    if (v[k].size() != v[k + 1].size()) {
      ++k;
      continue;
    }
    std::size_t last = k + 1;
    while (last + 1 < count && v[last + 1].size() == v[k].size()) ++last;
    for (std::size_t j = k; j < last; ++j) v[j].swap(v[j + 1]);
    v[last] = v[last - 1];
    k = last;
  }
}
}  // namespace

void OcpQpSolution::shift() {
  const auto stages = x.size();
  // x[0] is the given initial state; the solver overwrites it, so shifting it is harmless.
  shiftStages(x, stages);
  // u[N] is empty: the last real input u[N-1] repeats.
  shiftStages(u, stages - 1);
  shiftStages(pi, pi.size());
  for (auto* v :
       {&lam_lbx, &lam_ubx, &lam_lbu, &lam_ubu, &lam_lg, &lam_ug, &sl, &su, &nu_sl, &nu_su}) {
    shiftStages(*v, stages);
  }
}

}  // namespace cmpcc
