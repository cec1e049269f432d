#pragma once
/// @file
/// A described struct's fields as a JSON object, keyed as its table keys them (a number, an
/// array of 3 for a vector3, a boolean for a flag): how a run's report data spells a spec's
/// entries, the same way the scenario file does.

#include <nlohmann/json.hpp>

#include "cmpcc/core/setting_fields.hpp"

namespace cmpcc::report {

template <class Spec>
nlohmann::json fieldsJson(const SettingFields<Spec>& fields, const Spec& spec) {
  nlohmann::json out = nlohmann::json::object();
  for (const SettingField<Spec>& field : fields) {
    double values[3];
    const int count = readSettingField(field, spec, values);
    const char* key = field.description.key;
    switch (field.description.kind) {
      case SettingKind::flag:
        out[key] = values[0] != 0.0;
        break;
      case SettingKind::integer:
        out[key] = static_cast<long long>(values[0]);
        break;
      case SettingKind::real:
        out[key] = values[0];
        break;
      case SettingKind::vector3:
        out[key] = nlohmann::json::array();
        for (int i = 0; i < count; ++i) out[key].push_back(values[i]);
        break;
    }
  }
  return out;
}

}  // namespace cmpcc::report
