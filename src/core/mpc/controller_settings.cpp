#include "cmpcc/mpc/controller_settings.hpp"

#include "settings_rules.hpp"

namespace cmpcc {

IpmSettings controllerSolverSettings() {
  IpmSettings settings = IpmSettings::speed();
  settings.cold_retry = true;
  settings.inaccurate_tolerance_factor = 100.0;
  return settings;
}

namespace {

using S = ControllerSettings;

constexpr SettingField<S> kTopLevelFields[] = {
    vector3Setting<S>("acceleration_lag", &S::acceleration_lag, "s", closedRange(0.0, 0.5),
                      "Lag from the commanded acceleration to the vehicle's per axis x, y, z: "
                      "the feed-forward leads the plan by it (0 is the paper's command)."),
    integerSetting<S>("max_consecutive_failures", &S::max_consecutive_failures,
                      closedRange(1, 1000),
                      "After this many failed solves in a row the controller resets and "
                      "re-initialises."),
    realSetting<S>("max_estimate_age", &S::max_estimate_age, "s", closedRange(1e-3, 100.0),
                   "An estimate whose stamp is older than this at its step is not used (the "
                   "plan would start where the vehicle was, not where it is)."),
};

}  // namespace

SettingFields<ControllerSettings> controllerTopLevelSettingFields() {
  return {kTopLevelFields, sizeof(kTopLevelFields) / sizeof(kTopLevelFields[0])};
}

void ControllerSettings::validate() const {
  validateControllerSettingRanges(*this);
  checkMpcSettingRelations(mpc, "setting mpc.");
  envelope.validate();
}

}  // namespace cmpcc
