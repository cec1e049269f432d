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
#include "cmpcc/scenario/monte_carlo_settings.hpp"
#include "cmpcc/scenario/scenario_flight.hpp"
#include "cmpcc/sim/disturbance_fields.hpp"
#include "cmpcc/sim/flight_run.hpp"
#include "cmpcc/sim/local_cloud.hpp"
#include "cmpcc/sim/odometry.hpp"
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
  /// A controller setting: its values in a flight whose scenario states none
  /// (scenario::simulatedFlightDefaults), listed where they differ from `defaults`.
  std::vector<double> flight_defaults = {};
  /// Instead of the kind's name ("range" for a Monte Carlo range, min,max as its default).
  std::string kind_text = {};
};

std::vector<Row> controllerRows() {
  std::vector<Row> rows;
  const ControllerSettings flight = scenario::simulatedFlightDefaults().cmpcc;
  for (const SettingDescription& setting : controllerSettingsDescription()) {
    rows.push_back({setting, setting.key, setting.rule, settingValue(ControllerSettings{}, setting),
                    settingValue(flight, setting)});
  }
  return rows;
}

// A drawn range's rule: "min <= max, each in [0, 1]", "min <= max, each >= 0".
std::string rangeRule(const SettingDescription& setting) {
  const std::string rule = settingRuleText(setting);
  const bool interval = rule.front() == '[' || rule.front() == '(';
  return "min <= max, each " + std::string(interval ? "in " : "") + rule;
}

// The drawn quantities' ranges (their min and max in the rule) and the other numeric fields.
std::vector<Row> monteCarloRows() {
  std::vector<Row> rows;
  static const scenario::MonteCarloSettings defaults{};
  for (const scenario::DrawRangeField& field : scenario::monteCarloRangeFields()) {
    const scenario::DrawRange& range = defaults.*field.range;
    rows.push_back(
        {field.description,
         std::string("montecarlo.") + field.description.key,
         rangeRule(field.description),
         range.enabled ? std::vector<double>{range.min, range.max} : std::vector<double>{},
         {},
         "range"});
  }
  for (const SettingField<scenario::MonteCarloSettings>& field :
       scenario::monteCarloSettingFields()) {
    double values[3];
    const int count = readSettingField(field, defaults, values);
    rows.push_back({field.description, std::string("montecarlo.") + field.description.key,
                    settingRuleText(field.description),
                    std::vector<double>(values, values + count)});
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

// Values as `--set` takes them: 0.05, 20, true, 8,8,8 (a range: min,max, or off).
std::string valuesText(const Row& row, const std::vector<double>& values) {
  if (values.empty()) return "off";
  if (row.setting.kind == SettingKind::flag) return values[0] != 0.0 ? "true" : "false";
  std::string text;
  for (std::size_t i = 0; i < values.size(); ++i) {
    text += (i == 0 ? "" : ",") + shortestNumberText(values[i]);
  }
  return text;
}

// The default, and a flight's where it differs.
std::string defaultText(const Row& row) {
  if (row.setting.required) return "required";
  std::string text = valuesText(row, row.defaults);
  if (!row.flight_defaults.empty() && row.flight_defaults != row.defaults) {
    text += " (a flight: " + valuesText(row, row.flight_defaults) + ")";
  }
  return text;
}

// The key, and the setting's own option of `cmpcc fly` and `cmpcc montecarlo`.
std::string keyText(const Row& row) {
  std::string text = "`" + row.key + "`";
  if (row.setting.option != nullptr) {
    text += " (`--" + std::string(row.setting.option) + "`";
    if (row.setting.option_is_switch) {
      text += " sets " +
              valuesText(row, std::vector<double>(row.defaults.size(), row.setting.switch_value));
    }
    text += ")";
  }
  return text;
}

std::string kindText(const Row& row) {
  return row.kind_text.empty() ? kindName(row.setting.kind) : row.kind_text;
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
    std::cout << "| " << keyText(row) << " | " << kindText(row) << " | "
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
               "`ControllerSettings{}`, the library's. A flight (`cmpcc fly`, `cmpcc montecarlo`, "
               "the Python package) starts from the simulated vehicle's where they differ, shown "
               "as \"a flight: ...\" (`scenario::simulatedFlightDefaults`: its inner-loop lag and "
               "envelope, the jerk bound `scenario::kSimulatedVehicleJerkLimit`), then takes what "
               "its scenario states (its `jerk_limit`), then the options; the controller derives "
               "the corridor search's wrap-around from its reference, whatever "
               "`tube.wrap_window` says. `cmpcc fly` and `cmpcc montecarlo` set any setting with "
               "`--set KEY=VALUE` (a number, `x,y,z` for a vector3, `true`/`false` for a flag) "
               "and those with an option (after the key) with it too: `--NAME VALUE` (a vector3: "
               "one number for every axis, or `x,y,z`), or a switch `--NAME` that writes one "
               "value (its help says which); the Python package with `settings={KEY: VALUE}` and "
               "the options as keywords (`-` as `_`: `rho=0.01`, `no_tube=True`).\n\n"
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
               "controller's cutter takes them as `local_corridor.*` (the controller's table "
               "above, `--set`), in its local modes (`corridor_source` 1 or 2), with "
               "`max_stages` set to `mpc.horizon`. Two rules join "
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
  std::cout << "\n# Odometry settings\n\n"
               "The numeric fields of `sim::OdometrySettings` (include/cmpcc/sim/odometry.hpp), "
               "the simulated odometry, as `odometrySettingFields()` describes them: what "
               "`validate()` accepts (the buffer of pending samples holds 2 delay * rate + 2). "
               "Its `seed` (64-bit) is not in the table. A flight's are the defaults; a Monte "
               "Carlo run draws the noises and the delay (below).\n\n";
  printMarkdownTable(tableRows(sim::odometrySettingFields(), "odometry."));
  std::cout << "\n# Monte Carlo settings\n\n"
               "The fields of `scenario::MonteCarloSettings` "
               "(include/cmpcc/scenario/monte_carlo_settings.hpp), the ranges `cmpcc montecarlo` "
               "draws each run from, as `monteCarloRangeFields()` and `monteCarloSettingFields()` "
               "describe them: what `validate()` accepts. A scenario file sets them in its "
               "`montecarlo:` block under the key without the `montecarlo.` prefix (a range as "
               "`[min, max]`, a number, or `off`; `keep_scenario_disturbances` is "
               "`scenario_disturbances` there; docs/formats.md says why each default). "
               "`hit_time` cannot be off; the directions `hit_direction` and `wind_direction` "
               "(`horizontal` or `sphere`, default horizontal) are not numbers.\n\n";
  printMarkdownTable(monteCarloRows());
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
  std::cout << "\n# Local cloud settings\n\n"
               "The fields of `sim::LocalCloudSettings` (include/cmpcc/sim/local_cloud.hpp): how "
               "a flight turns the range sensor's scans into the cloud of a local-corridor "
               "controller and sets the cutter's clearance (docs/decisions.md, \"Local corridor "
               "flights\").\n\n";
  printMarkdownTable(tableRows(sim::localCloudSettingFields(), "local_cloud."));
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
                   {"help", setting.help},
                   {"option", setting.option == nullptr ? nlohmann::json(nullptr)
                                                        : nlohmann::json(setting.option)},
                   {"option_is_switch", setting.option_is_switch}});
  }
  std::cout << out.dump(2) << "\n";
}

void printText(const std::vector<Row>& rows) {
  for (const Row& row : rows) {
    const SettingDescription& setting = row.setting;
    std::cout << row.key
              << (setting.option != nullptr ? std::string("  --") + setting.option : std::string())
              << "  " << kindName(setting.kind)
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
