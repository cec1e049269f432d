#include "cmpcc/mpc/mpc_settings.hpp"

#include <stdexcept>
#include <string>

#include "cmpcc/core/number_text.hpp"
#include "settings_rules.hpp"

namespace cmpcc {
namespace {

using S = MpcSettings;

// The ranges bound what a value can cost: dt from below (the controller steps every dt), the
// horizon from above (memory and time grow with it), the weights and bounds on both sides (the
// QP's data stay finite and its conditioning within what the solver's tolerances can meet).
constexpr SettingField<S> kFields[] = {
    realSetting<S>("dt", &S::dt, "s", closedRange(0.005, 1.0),
                   "Step of the discretisation and of re-planning: smaller plans finer and "
                   "re-plans more often, at the cost of a shorter look-ahead for the same "
                   "horizon."),
    withOption("horizon",
               integerSetting<S>(
                   "horizon", &S::horizon, closedRange(5, 400),
                   "Number of stages N (the look-ahead is N * dt): longer sees further ahead "
                   "and costs more per solve.")),
    withOption("rho", realSetting<S>(
                          "progress_weight", &S::progress_weight, "", closedRange(0.0, 1e3),
                          "rho, the weight of progress -rho * vt per stage (the authors' qVTheta): "
                          "larger flies faster and looser.")),
    withOption(
        "progress-rate-weight",
        realSetting<S>("progress_rate_weight", &S::progress_rate_weight, "", closedRange(0.0, 1e3),
                       "Weight of (vt - 1)^2 per stage: keeps the reference's clock unless the "
                       "contouring error outweighs it; 0 is the paper's linear term alone.")),
    withOption("clock-weight",
               realSetting<S>("clock_weight", &S::clock_weight, "1/s^2", closedRange(0.0, 1e3),
                              "Weight of (t - clock)^2 per stage: draws the re-timing back to the "
                              "reference's clock so a lag is made up; 0 is off.")),
    realSetting<S>("jerk_weight", &S::jerk_weight, "", closedRange(1e-8, 1e3),
                   "Weight of each squared jerk (x, y, z, t) per stage: keeps the QP strictly "
                   "convex; larger gives smoother, slower plans."),
    vector3Setting<S>("velocity_limit", &S::velocity_limit, "m/s", closedRange(0.01, 100.0),
                      "Symmetric velocity bound per axis x, y, z of the plan."),
    vector3Setting<S>("acceleration_limit", &S::acceleration_limit, "m/s^2",
                      closedRange(0.01, 100.0),
                      "Symmetric acceleration bound per axis x, y, z of the plan."),
    withOption(
        "jerk-limit",
        vector3Setting<S>("jerk_limit", &S::jerk_limit, "m/s^3", closedRange(0.01, 1e3),
                          "Symmetric jerk bound per axis x, y, z of the plan: what the vehicle's "
                          "attitude and thrust loops can follow.")),
    realSetting<S>("progress_rate_min", &S::progress_rate_min, "", closedRange(-10.0, 5.0),
                   "Lower bound of the re-timing rate vt = dt/dtau (below progress_rate_max); "
                   "negative lets the plan move back along the reference."),
    withOption(
        "vt-max",
        realSetting<S>("progress_rate_max", &S::progress_rate_max, "", openBelowRange(0.0, 10.0),
                       "Upper bound of vt (the authors' 1): above 1 leaves room to make up a lag "
                       "towards the reference's clock.")),
    realSetting<S>("progress_acceleration_limit", &S::progress_acceleration_limit, "1/s",
                   closedRange(0.01, 1e3), "Symmetric bound of the re-timing's acceleration at."),
    realSetting<S>("progress_jerk_limit", &S::progress_jerk_limit, "1/s^2", closedRange(0.01, 1e3),
                   "Symmetric bound of the re-timing's jerk jt, its input."),
    realSetting<S>("time_lower_margin", &S::time_lower_margin, "s", closedRange(-100.0, 0.0),
                   "With bound_time: lower bound of t relative to the reference's start."),
    flagSetting<S>("bound_time", &S::bound_time,
                   "Bound t to the reference (an open one's end too); off by default because a "
                   "hard bound can make the QP infeasible at the end of a track."),
    withSwitch(
        "no-tube", 0.0,
        flagSetting<S>("tube_constraints", &S::tube_constraints,
                       "Polygon tube constraints on or off (the authors' corridorConstrains).")),
    withSwitch(
        "hard-tube", 0.0,
        flagSetting<S>("soft_tube", &S::soft_tube,
                       "Soften the tube with exact-penalty (L1) slacks so the QP stays feasible; "
                       "off is the paper's hard tube.")),
    withOption(
        "tube-slack-weight",
        realSetting<S>("tube_slack_weight", &S::tube_slack_weight, "", closedRange(1e-3, 1e6),
                       "Linear penalty per metre of tube violation per stage; must exceed the "
                       "largest tube multiplier of the hard problem for the penalty to be exact.")),
    withOption(
        "tube-margin",
        realSetting<S>("tube_margin", &S::tube_margin, "m", closedRange(0.0, 1.0),
                       "Safety margin the plan keeps inside the corridor's slice (its middle where "
                       "the slice is narrower than twice the margin).")),
    flagSetting<S>("terminal_velocity_constraint", &S::terminal_velocity_constraint,
                   "Bound the terminal velocity by the reference's speed at the last stage "
                   "(soft rows), so the plan can stop within the corridor."),
    realSetting<S>("terminal_velocity_margin", &S::terminal_velocity_margin, "m/s",
                   closedRange(0.0, 100.0), "Margin added to the terminal velocity bound."),
    realSetting<S>("terminal_velocity_slack_weight", &S::terminal_velocity_slack_weight, "",
                   closedRange(1e-3, 1e6),
                   "Linear penalty per m/s of terminal velocity violation."),
};

}  // namespace

SettingFields<MpcSettings> mpcSettingFields() {
  return {kFields, sizeof(kFields) / sizeof(kFields[0])};
}

void checkMpcSettingRelations(const MpcSettings& settings, const char* prefix) {
  if (!(settings.progress_rate_max > settings.progress_rate_min)) {
    throw std::invalid_argument(
        std::string(prefix) +
        "progress_rate_max: " + shortestNumberText(settings.progress_rate_max) +
        " is not > progress_rate_min (" + shortestNumberText(settings.progress_rate_min) + ")");
  }
}

void MpcSettings::validate() const {
  checkSettingFields(mpcSettingFields(), *this, "MpcSettings.");
  checkMpcSettingRelations(*this, "MpcSettings.");
}

}  // namespace cmpcc
