#pragma once
/// @file
/// Primal-dual interior-point solver (Mehrotra predictor-corrector, Riccati recursion) for
/// OCP-QPs. HPIPM-style object split: OcpQpDims -> OcpQp, OcpQpSolution, IpmSettings,
/// IpmWorkspace (all memory, sized once from the dims) -> IpmInfo.
///
/// @code
///   cmpcc::IpmSolver solver(dims, cmpcc::IpmSettings::speed());   // allocates here only
///   cmpcc::OcpQpSolution sol(dims);
///   while (flying) {
///     fill(qp);                            // same dims every cycle
///     sol.shift();                         // previous plan, one stage on
///     const cmpcc::IpmInfo& info = solver.solve(qp, sol);     // no heap allocation
///     if (!cmpcc::isAcceptable(info.status)) { ... }
///   }
/// @endcode

#include <memory>

#include "cmpcc/qp/ipm_info.hpp"
#include "cmpcc/qp/ipm_settings.hpp"
#include "cmpcc/qp/ocp_qp.hpp"
#include "cmpcc/qp/ocp_qp_dims.hpp"
#include "cmpcc/qp/ocp_qp_solution.hpp"

namespace cmpcc {

namespace detail {
class IpmKernelBase;
}

/// All solver memory for one set of dims. A fixed-size kernel is used when every stage has
/// nx = 12 and nu = 4 (nu_N = 0), the CMPCC shape; otherwise a dynamic-size one.
class IpmWorkspace {
 public:
  /// Throws std::invalid_argument if `dims` is invalid.
  explicit IpmWorkspace(const OcpQpDims& dims);
  ~IpmWorkspace();
  IpmWorkspace(IpmWorkspace&&) noexcept;
  IpmWorkspace& operator=(IpmWorkspace&&) noexcept;
  IpmWorkspace(const IpmWorkspace&) = delete;
  IpmWorkspace& operator=(const IpmWorkspace&) = delete;

  const OcpQpDims& dims() const { return dims_; }
  /// True when the fixed-size (nx = 12, nu = 4) kernel is in use.
  bool usesFixedSizeKernel() const { return fixed_size_; }

 private:
  friend IpmInfo solveOcpQp(const OcpQp&, const IpmSettings&, IpmWorkspace&, OcpQpSolution&);
  OcpQpDims dims_;
  bool fixed_size_ = false;
  std::unique_ptr<detail::IpmKernelBase> kernel_;
};

/// Solves `qp` into `solution` (which must be sized for the workspace dims; it is read as the
/// initial guess when settings.warm_start; with settings.cold_retry an unacceptable warm solve
/// is repeated from cold, IpmInfo::cold_retried). Never allocates on the heap. Throws
/// std::invalid_argument only when qp / solution dims differ from the workspace dims; every
/// numerical outcome is reported through IpmInfo::status.
IpmInfo solveOcpQp(const OcpQp& qp, const IpmSettings& settings, IpmWorkspace& workspace,
                   OcpQpSolution& solution);

/// Convenience owner of settings (validated once) and workspace.
class IpmSolver {
 public:
  explicit IpmSolver(const OcpQpDims& dims, const IpmSettings& settings = IpmSettings());
  /// With settings.warm_start, warm-starts from `solution` only when the previous call
  /// returned an acceptable status (isAcceptable; the first call and any call after a failure
  /// start cold).
  const IpmInfo& solve(const OcpQp& qp, OcpQpSolution& solution);
  const IpmInfo& info() const { return info_; }
  const IpmSettings& settings() const { return settings_; }
  /// Validates and replaces the settings.
  void setSettings(const IpmSettings& settings);
  const IpmWorkspace& workspace() const { return workspace_; }

 private:
  IpmSettings settings_;
  IpmWorkspace workspace_;
  IpmInfo info_;
  bool last_solved_ = false;
};

}  // namespace cmpcc
