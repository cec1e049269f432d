#pragma once
/// @file
/// Every setting of ControllerSettings described once: its dotted key, kind, unit, help and valid
/// range, read and written by key. ControllerSettings::validate() checks these ranges; the
/// command line's `--set KEY=VALUE`, `cmpcc settings` (docs/settings.md), the Python package and
/// the ROS parameters all go through this table.
///
/// Pure data, no I/O. The table is composed from each part's own table (mpcSettingFields,
/// ipmSettingFields, projectionSettingFields, tubeSettingFields,
/// disturbanceObserverSettingFields, the top-level fields) with the part's prefix.

#include <string>
#include <vector>

#include "cmpcc/core/setting_fields.hpp"
#include "cmpcc/mpc/controller_settings.hpp"

namespace cmpcc {

/// Every field of ControllerSettings, in a fixed order: "mpc.*", "solver.*", "projection.*",
/// "tube.*", "disturbance_observer.*", "envelope.*", "local_corridor.*" (each in its struct's
/// declaration order), then "acceleration_lag", "max_consecutive_failures", "max_estimate_age",
/// "corridor_source", "local_stop_distance", "local_seed_length". Built on first use,
/// static afterwards (the references and pointers stay valid).
const std::vector<SettingDescription>& controllerSettingsDescription();

/// The description of `key` ("mpc.horizon"), nullptr when unknown.
const SettingDescription* findSetting(const std::string& key);

/// The field's value: 1 entry (real and integer; a flag as 0 or 1) or 3 (vector3). `setting`
/// is an entry of controllerSettingsDescription() or has the key of one (else
/// std::invalid_argument naming the key).
std::vector<double> settingValue(const ControllerSettings& settings,
                                 const SettingDescription& setting);

/// Writes the field. Throws std::invalid_argument whose message names the key and the value
/// (numbers in the shortest round-trip form: "setting mpc.horizon: 0 is not in [5, 400]") when
/// the count is wrong (1 vs 3), an integer is not integral, a flag is not 0 or 1, or a value is
/// not finite or outside the range. The rules between fields (progress_rate_max >
/// progress_rate_min) are validate()'s.
void setSetting(ControllerSettings& settings, const SettingDescription& setting,
                const std::vector<double>& values);
/// The same by key; an unknown key throws std::invalid_argument naming it.
void setSetting(ControllerSettings& settings, const std::string& key,
                const std::vector<double>& values);

}  // namespace cmpcc
