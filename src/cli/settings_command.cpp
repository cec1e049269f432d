// `cmpcc settings [--markdown|--json] [--planner]`: every controller setting
// (controllerSettingsDescription: key, kind, unit, default, valid range, help), the keys of
// `--set KEY=VALUE`; with --planner the planner's (planning::plannerSettingFields, a scenario
// file's planner: block). docs/settings.md is the --markdown output, every table (the ctest
// cli_settings_doc_current fails when it is stale).

#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/local/local_corridor_settings.hpp"
#include "cmpcc/mpc/settings_description.hpp"
#include "cmpcc/planning/global_planner.hpp"
#include "cmpcc/planning/reference_optimizer.hpp"
#include "cmpcc/sim/disturbance_fields.hpp"
#include "cmpcc/sim/flight_run.hpp"
#include "cmpcc/sim/range_sensor.hpp"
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

// One listed setting: its description (dotted key and rule set) and its default values.
struct Row {
  SettingDescription setting;
  std::string key;
  std::string rule;
  std::vector<double> defaults;
};

std::vector<Row> controllerRows() {
  std::vector<Row> rows;
  for (const SettingDescription& setting : controllerSettingsDescription()) {
    rows.push_back(
        {setting, setting.key, setting.rule, settingValue(ControllerSettings{}, setting)});
  }
  return rows;
}

// A part's own table (its field names) with `prefix`, the defaults those of `Settings{}`.
template <class Settings>
std::vector<Row> tableRows(const SettingFields<Settings>& fields, const char* prefix) {
  std::vector<Row> rows;
  static const Settings defaults{};
  for (const SettingField<Settings>& field : fields) {
    double values[3];
    const int count = readSettingField(field, defaults, values);
    rows.push_back({field.description, std::string(prefix) + field.description.key,
                    settingRuleText(field.description),
                    std::vector<double>(values, values + count)});
  }
  return rows;
}

// The planner's table (planning::plannerSettingFields) with the scenario file's prefix.
std::vector<Row> plannerRows() { return tableRows(planning::plannerSettingFields(), "planner."); }

// The default as `--set` takes it: 0.05, 20, true, 8,8,8.
std::string defaultText(const Row& row) {
  if (row.setting.required) return "required";
  if (row.setting.kind == SettingKind::flag) return row.defaults[0] != 0.0 ? "true" : "false";
  std::string text;
  for (std::size_t i = 0; i < row.defaults.size(); ++i) {
    text += (i == 0 ? "" : ",") + shortestNumberText(row.defaults[i]);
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

void printMarkdownTable(const std::vector<Row>& rows) {
  std::cout << "| key | kind | unit | default | range | help |\n"
               "|---|---|---|---|---|---|\n";
  for (const Row& row : rows) {
    std::cout << "| `" << row.key << "` | " << kindName(row.setting.kind) << " | "
              << markdownCell(row.setting.unit) << " | " << defaultText(row) << " | "
              << markdownCell(row.rule) << " | " << markdownCell(row.setting.help) << " |\n";
  }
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
               "ctest `cli_settings_doc_current` fails when it is stale).\n\n";
  printMarkdownTable(controllerRows());
  std::cout << "\n# Planner settings\n\n"
               "The numeric fields of `planning::PlannerSettings` "
               "(include/cmpcc/planning/global_planner.hpp), as `plannerSettingFields()` "
               "describes them (`cmpcc settings --planner` lists them too): the range is what "
               "`validate()` accepts, chosen so that no accepted value can exhaust memory or "
               "time on a world of a few tens of metres (the ctest "
               "`PlannerSettingRanges.*` plans at each end of each range and bounds the peak "
               "memory and time). A scenario file sets them in its `planner:` block under the "
               "key without the `planner.` prefix (the flag `separate_time_profile` is "
               "`time_profile` there, next to `corridor: box|polyhedron`). Two rules join "
               "fields: `min_overlap < max_half_size` and `max_acceleration * dt / 4 < "
               "max_speed`. The world's size is not bounded, so a longer path is refused by the "
               "reference optimiser once it would need more than "
            << planning::kMaxReferenceStages
            << " stages (duration / dt; `kMaxReferenceStages`, "
               "include/cmpcc/planning/reference_optimizer.hpp).\n\n";
  printMarkdownTable(plannerRows());
  std::cout << "\n# Flight settings\n\n"
               "The numeric fields of `sim::FlightSettings` (include/cmpcc/sim/flight_run.hpp) "
               "with a range, as `flightSettingFields()` describes them: what `validate()` "
               "accepts (the log holds one tick per command, so the upper bounds keep a flight's "
               "log within memory). `cmpcc fly` sets `duration` and `laps` with `--duration` and "
               "`--laps`, a scenario file `laps` with `laps:`. One rule joins fields: the command "
               "period `1 / command_rate` is a multiple of the simulator step.\n\n";
  printMarkdownTable(tableRows(sim::flightSettingFields(), ""));
  std::cout << "\n# Local corridor settings\n\n"
               "The fields of `local::LocalCorridorSettings` "
               "(include/cmpcc/local/local_corridor_settings.hpp), as "
               "`localCorridorSettingFields()` describes them: what `validate()` accepts (the "
               "capacities and the map's cells bound the memory the cutter sets up once). The "
               "cutter is not yet part of the controller, so no command sets them. Two rules join "
               "fields: `min_overlap < max_half_size`, and the map (`2 map_half_size / "
               "voxel_size` cells a side) has at most 16 million cells.\n\n";
  printMarkdownTable(tableRows(local::localCorridorSettingFields(), ""));
  std::cout << "\n# Range sensor settings\n\n"
               "The numeric fields of `sim::RangeSensorSettings` "
               "(include/cmpcc/sim/range_sensor.hpp), the simulated LiDAR / depth camera, as "
               "`rangeSensorSettingFields()` describes them (defaults: a Livox Mid-360-like "
               "LiDAR, docs/decisions.md, \"Range sensor\"); its `seed` (64-bit) is not in the "
               "table. Rules joining fields: `min_range < max_range`, `vertical_min <= "
               "vertical_max`, and at most "
            << sim::kMaxRangeSensorRays << " rays per scan.\n\n";
  printMarkdownTable(tableRows(sim::rangeSensorSettingFields(), "range_sensor."));
  std::cout << "\n# Disturbance and fault specs\n\n"
               "The fields of a scenario file's `disturbances:` and `faults:` blocks "
               "(docs/formats.md), as the tables of include/cmpcc/sim/disturbance_fields.hpp "
               "describe them: the scenario reader, `DisturbanceSpec::validate()` and "
               "`FlightFaults::validate()`, the run's report_data.json (docs/report.md spells "
               "its `disturbances` the same way) and the report's check of it iterate them. "
               "`[]` stands for an entry of a list; a required field has no default. Not in the "
               "tables: a fan's region is `box:` or `cylinder:` (one of them), `max` is not "
               "below `min` on any axis and a cylinder's `direction` is not zero; an odometry "
               "fault's `kind` is nan, inf, dropout or frozen; `disturbances.seed` is an "
               "unsigned 64-bit integer (default 1).\n\n";
  std::vector<Row> spec_rows = tableRows(sim::disturbanceSpecFields(), "disturbances.");
  const auto append = [&spec_rows](std::vector<Row> rows) {
    spec_rows.insert(spec_rows.end(), rows.begin(), rows.end());
  };
  append(tableRows(sim::impulseFields(), "disturbances.impulses[]."));
  append(tableRows(sim::fanFields(), "disturbances.fans[]."));
  append(tableRows(sim::boxRegionFields(), "disturbances.fans[].box."));
  append(tableRows(sim::cylinderRegionFields(), "disturbances.fans[].cylinder."));
  append(tableRows(sim::gustFields(), "disturbances.gusts[]."));
  append(tableRows(sim::mismatchFields(), "disturbances.mismatch."));
  append(tableRows(sim::flightFaultFields(), "faults."));
  append(tableRows(sim::odometryFaultFields(), "faults.odometry[]."));
  printMarkdownTable(spec_rows);
}

void printJson(const std::vector<Row>& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (const Row& row : rows) {
    const SettingDescription& setting = row.setting;
    const std::vector<double>& values = row.defaults;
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
    out.push_back({{"key", row.key},
                   {"kind", kindName(setting.kind)},
                   {"unit", setting.unit},
                   {"default", value},
                   {"rule", row.rule},
                   {"lower", bound(setting.lower)},
                   {"upper", bound(setting.upper)},
                   {"lower_open", setting.lower_open},
                   {"upper_open", setting.upper_open},
                   {"help", setting.help}});
  }
  std::cout << out.dump(2) << "\n";
}

void printText(const std::vector<Row>& rows) {
  for (const Row& row : rows) {
    const SettingDescription& setting = row.setting;
    std::cout << row.key << "  " << kindName(setting.kind)
              << (setting.unit[0] != '\0' ? std::string("  ") + setting.unit : std::string())
              << "  default " << defaultText(row) << "  range " << row.rule << "\n    "
              << setting.help << "\n";
  }
}

}  // namespace

void addSettingsCommand(CLI::App& app, int& exit_code) {
  CLI::App* command = app.add_subcommand(
      "settings",
      "list every controller setting (the keys of --set KEY=VALUE), or with --planner every "
      "planner setting: kind, unit, default, range, help");
  auto markdown = std::make_shared<bool>(false);
  auto json = std::make_shared<bool>(false);
  CLI::Option* markdown_flag =
      command->add_flag("--markdown", *markdown, "as a Markdown table (docs/settings.md)");
  command->add_flag("--json", *json, "as a JSON array of objects")->excludes(markdown_flag);
  auto planner = std::make_shared<bool>(false);
  command
      ->add_flag("--planner", *planner,
                 "the planner's settings (a scenario file's planner: block) instead of the "
                 "controller's")
      ->excludes(markdown_flag);
  command->callback([markdown, json, planner, &exit_code] {
    if (*markdown) {
      printMarkdown();
    } else if (*json) {
      printJson(*planner ? plannerRows() : controllerRows());
    } else {
      printText(*planner ? plannerRows() : controllerRows());
    }
    exit_code = 0;
  });
}

}  // namespace cmpcc::cli
