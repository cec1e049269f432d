// `cmpcc settings [--markdown|--json]`: every controller setting (controllerSettingsDescription:
// key, kind, unit, default, valid range, help), the keys of `--set KEY=VALUE`. docs/settings.md
// is the --markdown output (the ctest cli_settings_doc_current fails when it is stale).

#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/mpc/settings_description.hpp"
#include "commands.hpp"

namespace cmpcc::cli {
namespace {

const char* kindName(SettingKind kind) {
  switch (kind) {
    case SettingKind::real:
      return "real";
    case SettingKind::integer:
      return "integer";
    case SettingKind::flag:
      return "flag";
    case SettingKind::vector3:
      return "vector3";
  }
  return "?";
}

// The default as `--set` takes it: 0.05, 20, true, 8,8,8.
std::string defaultText(const SettingDescription& setting) {
  const std::vector<double> values = settingValue(ControllerSettings{}, setting);
  if (setting.kind == SettingKind::flag) return values[0] != 0.0 ? "true" : "false";
  std::string text;
  for (std::size_t i = 0; i < values.size(); ++i) {
    text += (i == 0 ? "" : ",") + shortestNumberText(values[i]);
  }
  return text;
}

std::string markdownCell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

void printMarkdown() {
  std::cout << "# Controller settings\n\n"
               "Every field of `ControllerSettings` (include/cmpcc/mpc/controller_settings.hpp), "
               "as `controllerSettingsDescription()` (include/cmpcc/mpc/settings_description.hpp) "
               "describes it: the key is the field's dotted path, the range is what `validate()` "
               "accepts (for a vector3, every component), and the default is that of "
               "`ControllerSettings{}` (a scenario may change some: its jerk bound, the simulated "
               "vehicle's inner-loop lag; the controller sets `tube.wrap_window` from its "
               "reference). `cmpcc fly` and `cmpcc montecarlo` set any of them with "
               "`--set KEY=VALUE` (a number, `x,y,z` for a vector3, `true`/`false` for a flag), "
               "the Python package with `settings={KEY: VALUE}`.\n\n"
               "This file is generated: `cmpcc settings --markdown > docs/settings.md` (the "
               "ctest `cli_settings_doc_current` fails when it is stale).\n\n"
               "| key | kind | unit | default | range | help |\n"
               "|---|---|---|---|---|---|\n";
  for (const SettingDescription& setting : controllerSettingsDescription()) {
    std::cout << "| `" << setting.key << "` | " << kindName(setting.kind) << " | "
              << markdownCell(setting.unit) << " | " << defaultText(setting) << " | "
              << markdownCell(setting.rule) << " | " << markdownCell(setting.help) << " |\n";
  }
}

void printJson() {
  nlohmann::json out = nlohmann::json::array();
  for (const SettingDescription& setting : controllerSettingsDescription()) {
    const std::vector<double> values = settingValue(ControllerSettings{}, setting);
    nlohmann::json value;
    if (setting.kind == SettingKind::flag) {
      value = values[0] != 0.0;
    } else if (setting.kind == SettingKind::integer) {
      value = static_cast<long long>(values[0]);
    } else if (setting.kind == SettingKind::vector3) {
      value = values;
    } else {
      value = values[0];
    }
    const auto bound = [](double number) {
      return std::isfinite(number) ? nlohmann::json(number) : nlohmann::json(nullptr);
    };
    out.push_back({{"key", setting.key},
                   {"kind", kindName(setting.kind)},
                   {"unit", setting.unit},
                   {"default", value},
                   {"rule", setting.rule},
                   {"lower", bound(setting.lower)},
                   {"upper", bound(setting.upper)},
                   {"lower_open", setting.lower_open},
                   {"upper_open", setting.upper_open},
                   {"help", setting.help}});
  }
  std::cout << out.dump(2) << "\n";
}

void printText() {
  for (const SettingDescription& setting : controllerSettingsDescription()) {
    std::cout << setting.key << "  " << kindName(setting.kind)
              << (setting.unit[0] != '\0' ? std::string("  ") + setting.unit : std::string())
              << "  default " << defaultText(setting) << "  range " << setting.rule << "\n    "
              << setting.help << "\n";
  }
}

}  // namespace

void addSettingsCommand(CLI::App& app, int& exit_code) {
  CLI::App* command = app.add_subcommand(
      "settings",
      "list every controller setting (the keys of --set KEY=VALUE): kind, unit, default, range, "
      "help");
  auto markdown = std::make_shared<bool>(false);
  auto json = std::make_shared<bool>(false);
  CLI::Option* markdown_flag =
      command->add_flag("--markdown", *markdown, "as a Markdown table (docs/settings.md)");
  command->add_flag("--json", *json, "as a JSON array of objects")->excludes(markdown_flag);
  command->callback([markdown, json, &exit_code] {
    if (*markdown) {
      printMarkdown();
    } else if (*json) {
      printJson();
    } else {
      printText();
    }
    exit_code = 0;
  });
}

}  // namespace cmpcc::cli
