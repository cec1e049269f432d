#include "cmpcc/qp/ipm_info.hpp"

namespace cmpcc {

const char* toString(IpmStatus status) {
  switch (status) {
    case IpmStatus::solved:
      return "solved: all scaled residuals below tolerance";
    case IpmStatus::max_iterations:
      return "maximum iterations reached before convergence";
    case IpmStatus::primal_infeasible:
      return "primal infeasible: the hard constraints cannot all be met";
    case IpmStatus::dual_infeasible:
      return "dual infeasible: the objective is unbounded below";
    case IpmStatus::numerical_failure:
      return "numerical failure: non-finite values or an indefinite Riccati factor";
    case IpmStatus::solved_inaccurate:
      return "solved inaccurately: iteration cap reached within the inaccurate tolerances";
  }
  return "unknown status";
}

}  // namespace cmpcc
