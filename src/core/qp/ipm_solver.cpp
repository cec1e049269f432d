// The solver's public face (include/cmpcc/qp/ipm_solver.hpp): the workspace picks the kernel
// (fixed 12 x 4 sizes for the CMPCC shape, dynamic otherwise), solveOcpQp checks dims and times
// the solve, IpmSolver owns settings and workspace. The numerics are in the ipm_*.cpp files
// listed in ipm_kernel.hpp.

#include "cmpcc/qp/ipm_solver.hpp"

#include <chrono>
#include <memory>
#include <stdexcept>

#include "ipm_kernel.hpp"

namespace cmpcc {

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
  if (settings.warm_start && settings.cold_retry && !isAcceptable(info.status)) {
    IpmSettings cold = settings;
    cold.warm_start = false;
    const int warm_iterations = info.iterations;
    workspace.kernel_->solve(qp, cold, solution, info);
    info.iterations += warm_iterations;
    info.cold_retried = true;
  }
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
  last_solved_ = isAcceptable(info_.status);
  return info_;
}

void IpmSolver::setSettings(const IpmSettings& settings) {
  settings.validate();
  settings_ = settings;
}

}  // namespace cmpcc
