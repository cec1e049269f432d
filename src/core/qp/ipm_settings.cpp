#include "cmpcc/qp/ipm_settings.hpp"

namespace cmpcc {

namespace {

using S = IpmSettings;

// A tolerance below what rounding can reach only makes every solve run to max_iterations, which
// bounds the time; the iteration cap is bounded above.
constexpr SettingField<S> kFields[] = {
    realSetting<S>("tol_stationarity", &S::tol_stationarity, "", openBelowRange(0.0, 1.0),
                   "Scaled inf-norm of the Lagrangian gradient at which a solve is converged: "
                   "smaller is more exact and takes more iterations."),
    realSetting<S>("tol_equality", &S::tol_equality, "", openBelowRange(0.0, 1.0),
                   "Scaled inf-norm of the dynamics residual at which a solve is converged."),
    realSetting<S>("tol_inequality", &S::tol_inequality, "", openBelowRange(0.0, 1.0),
                   "Scaled inf-norm of the inequality residual at which a solve is converged."),
    realSetting<S>("tol_complementarity", &S::tol_complementarity, "", openBelowRange(0.0, 1.0),
                   "Mean complementarity mu at which a solve is converged."),
    withOption(
        "max-iterations",
        integerSetting<S>("max_iterations", &S::max_iterations, closedRange(1, 1000),
                          "Cap on Newton iterations per solve (each one factorisation and two "
                          "solves): bounds the time of a step.")),
    realSetting<S>("mu0", &S::mu0, "", closedRange(1e-8, 1e8),
                   "Initial complementarity target of a cold start."),
    realSetting<S>("fraction_to_boundary", &S::fraction_to_boundary, "", openRange(0.0, 1.0),
                   "tau in alpha = min(1, tau * alpha_max): how close a step may go to the "
                   "boundary of the inequalities."),
    flagSetting<S>("warm_start", &S::warm_start,
                   "Start from the solution passed in (the previous one shifted a stage), "
                   "pushed into the interior."),
    realSetting<S>("warm_start_min_slack", &S::warm_start_min_slack, "", closedRange(1e-12, 1.0),
                   "Smallest slack or multiplier kept from a warm start."),
    realSetting<S>("warm_start_min_complementarity", &S::warm_start_min_complementarity, "",
                   closedRange(0.0, 1.0),
                   "Smallest product of a multiplier and its slack in a warm start (keeps the "
                   "guess's active set near the central path); 0 keeps only the slack floor."),
    realSetting<S>("infeasibility_dual_bound", &S::infeasibility_dual_bound, "",
                   closedRange(1.0, 1e30),
                   "A multiplier above this times (1 + max|q, r, z|) with the inequalities "
                   "still violated declares the QP primal infeasible."),
    realSetting<S>("unboundedness_primal_bound", &S::unboundedness_primal_bound, "",
                   closedRange(1.0, 1e30),
                   "An iterate above this times (1 + the largest data bound) with stationarity "
                   "unmet declares the QP unbounded."),
    realSetting<S>("inaccurate_tolerance_factor", &S::inaccurate_tolerance_factor, "",
                   closedRange(1.0, 1e6),
                   "At the iteration cap, report solved_inaccurate when every residual is "
                   "within this factor of its tolerance; 1 switches the status off."),
    flagSetting<S>("cold_retry", &S::cold_retry,
                   "With warm_start: when the warm-started solve is not acceptable, solve once "
                   "more from cold in the same call."),
    flagSetting<S>("use_integrator_chain", &S::use_integrator_chain,
                   "Use the dedicated integrator-chain path when the QP declares that "
                   "structure; off always takes the general path (same answers to rounding)."),
};

}  // namespace

SettingFields<IpmSettings> ipmSettingFields() {
  return {kFields, sizeof(kFields) / sizeof(kFields[0])};
}

IpmSettings IpmSettings::robust() { return IpmSettings(); }

IpmSettings IpmSettings::speed() {
  IpmSettings s;
  s.tol_stationarity = 1e-6;
  s.tol_equality = 1e-6;
  s.tol_inequality = 1e-6;
  s.tol_complementarity = 1e-6;
  s.max_iterations = 25;
  s.warm_start = true;
  return s;
}

void IpmSettings::validate() const {
  checkSettingFields(ipmSettingFields(), *this, "IpmSettings.");
}

}  // namespace cmpcc
