#include "parameter_table.hpp"

#include <sstream>

#include "cmpcc/mpc/settings_description.hpp"
#include "parameters.hpp"

namespace cmpcc_ros {

namespace {

std::string kindText(cmpcc::SettingKind kind) {
  switch (kind) {
    case cmpcc::SettingKind::real:
      return "double";
    case cmpcc::SettingKind::integer:
      return "int";
    case cmpcc::SettingKind::flag:
      return "bool";
    case cmpcc::SettingKind::vector3:
      return "list of 3 doubles";
  }
  return "?";
}

std::string defaultText(const cmpcc::SettingDescription& setting) {
  const std::vector<double> values = cmpcc::settingValue(cmpcc::ControllerSettings{}, setting);
  std::ostringstream out;
  out.precision(15);
  if (setting.kind == cmpcc::SettingKind::flag) return values[0] != 0.0 ? "true" : "false";
  if (values.size() == 1) {
    out << values[0];
  } else {
    out << "[" << values[0] << ", " << values[1] << ", " << values[2] << "]";
  }
  return out.str();
}

}  // namespace

std::string parameterTableMarkdown() {
  std::ostringstream out;
  out << "| parameter | type | default | what |\n|---|---|---|---|\n";
  for (const NodeParameterInfo& parameter : nodeParameterTable()) {
    out << "| `~" << parameter.name << "` | " << parameter.type << " | `" << parameter.default_value
        << "` | " << parameter.help << " |\n";
  }
  out << "\nEvery controller setting (docs/settings.md), library defaults (a `~scenario` brings "
         "its own):\n\n| parameter | type | unit | default | valid | what |\n"
         "|---|---|---|---|---|---|\n";
  for (const cmpcc::SettingDescription& setting : cmpcc::controllerSettingsDescription()) {
    out << "| `~" << parameterName(setting.key) << "` | " << kindText(setting.kind) << " | "
        << (*setting.unit ? setting.unit : "-") << " | `" << defaultText(setting) << "` | "
        << setting.rule << " | " << setting.help << " |\n";
  }
  out << "\nThe authors' `mpcParameters.yaml` keys, accepted as well (not together with the "
         "setting they set):\n\n| parameter | sets |\n|---|---|\n";
  for (const AuthorsKey& key : authorsKeyTable()) {
    out << "| `~" << key.name << "` | " << key.meaning << " |\n";
  }
  return out.str();
}

}  // namespace cmpcc_ros
