#pragma once
// What MpcSettings::validate, ControllerSettings::validate and the settings description share:
// the rules between fields (the ranges of single fields are in the tables) and the table of
// ControllerSettings' own (top-level) fields.

#include "cmpcc/mpc/controller_settings.hpp"

namespace cmpcc {

/// Throws std::invalid_argument("PREFIXprogress_rate_max: ... is not > progress_rate_min (...)").
void checkMpcSettingRelations(const MpcSettings& settings, const char* prefix);

/// acceleration_lag, max_consecutive_failures, max_estimate_age (controller_settings.cpp).
SettingFields<ControllerSettings> controllerTopLevelSettingFields();

/// Every entry of controllerSettingsDescription() in range, else std::invalid_argument
/// "setting KEY: VALUE is not in RULE" (settings_description.cpp).
void validateControllerSettingRanges(const ControllerSettings& settings);

}  // namespace cmpcc
