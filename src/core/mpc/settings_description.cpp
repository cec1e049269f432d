#include "cmpcc/mpc/settings_description.hpp"

#include <cstddef>
#include <stdexcept>

#include "cmpcc/core/number_text.hpp"
#include "settings_rules.hpp"

namespace cmpcc {

namespace {

enum class Part { mpc, solver, projection, tube, disturbance_observer, envelope, local, top };

/// Where an entry of the description is: its part and its index in the part's table.
struct Binding {
  Part part;
  std::size_t index;
};

struct Table {
  std::vector<std::string> keys;
  std::vector<std::string> rules;
  std::vector<SettingDescription> descriptions;
  std::vector<Binding> bindings;
};

template <class Settings>
void append(Table& table, Part part, const char* prefix, const SettingFields<Settings>& fields) {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const SettingDescription& own = fields.first[i].description;
    table.keys.push_back(prefix + std::string(own.key));
    table.rules.push_back(settingRuleText(own));
    table.descriptions.push_back(own);
    table.bindings.push_back({part, i});
  }
}

const Table& table() {
  static const Table built = [] {
    Table t;
    append(t, Part::mpc, "mpc.", mpcSettingFields());
    append(t, Part::solver, "solver.", ipmSettingFields());
    append(t, Part::projection, "projection.", projectionSettingFields());
    append(t, Part::tube, "tube.", tubeSettingFields());
    append(t, Part::disturbance_observer, "disturbance_observer.",
           disturbanceObserverSettingFields());
    append(t, Part::envelope, "envelope.", vehicleEnvelopeSettingFields());
    append(t, Part::local, "local_corridor.", local::localCorridorSettingFields());
    append(t, Part::top, "", controllerTopLevelSettingFields());
    // The strings are complete: point the descriptions at them.
    for (std::size_t i = 0; i < t.descriptions.size(); ++i) {
      t.descriptions[i].key = t.keys[i].c_str();
      t.descriptions[i].rule = t.rules[i].c_str();
    }
    return t;
  }();
  return built;
}

std::size_t indexOf(const SettingDescription& setting) {
  const std::vector<SettingDescription>& all = table().descriptions;
  if (&setting >= all.data() && &setting < all.data() + all.size()) {
    return static_cast<std::size_t>(&setting - all.data());
  }
  const SettingDescription* found = findSetting(setting.key == nullptr ? "" : setting.key);
  if (found == nullptr) {
    throw std::invalid_argument(std::string("setting ") +
                                (setting.key == nullptr ? "(null)" : setting.key) +
                                ": unknown setting");
  }
  return static_cast<std::size_t>(found - all.data());
}

/// Calls `visit(field, part_settings)` for the field of entry `index`.
template <class ControllerSettingsType, class Visit>
void visitField(ControllerSettingsType& settings, std::size_t index, Visit&& visit) {
  const Binding& binding = table().bindings[index];
  switch (binding.part) {
    case Part::mpc:
      visit(mpcSettingFields().first[binding.index], settings.mpc);
      return;
    case Part::solver:
      visit(ipmSettingFields().first[binding.index], settings.solver);
      return;
    case Part::projection:
      visit(projectionSettingFields().first[binding.index], settings.projection);
      return;
    case Part::tube:
      visit(tubeSettingFields().first[binding.index], settings.tube);
      return;
    case Part::disturbance_observer:
      visit(disturbanceObserverSettingFields().first[binding.index], settings.disturbance_observer);
      return;
    case Part::envelope:
      visit(vehicleEnvelopeSettingFields().first[binding.index], settings.envelope);
      return;
    case Part::local:
      visit(local::localCorridorSettingFields().first[binding.index], settings.local_corridor);
      return;
    case Part::top:
      visit(controllerTopLevelSettingFields().first[binding.index], settings);
      return;
  }
}

int readValues(const ControllerSettings& settings, std::size_t index, double* out) {
  int count = 0;
  visitField(settings, index, [&](const auto& field, const auto& part) {
    count = readSettingField(field, part, out);
  });
  return count;
}

}  // namespace

const std::vector<SettingDescription>& controllerSettingsDescription() {
  return table().descriptions;
}

const SettingDescription* findSetting(const std::string& key) {
  const Table& t = table();
  for (std::size_t i = 0; i < t.keys.size(); ++i) {
    if (t.keys[i] == key) return &t.descriptions[i];
  }
  return nullptr;
}

std::vector<double> settingValue(const ControllerSettings& settings,
                                 const SettingDescription& setting) {
  double values[3];
  const int count = readValues(settings, indexOf(setting), values);
  return std::vector<double>(values, values + count);
}

void setSetting(ControllerSettings& settings, const SettingDescription& setting,
                const std::vector<double>& values) {
  const std::size_t index = indexOf(setting);
  const SettingDescription& described = table().descriptions[index];
  const std::string name = std::string("setting ") + described.key;
  const int expected = settingValueCount(described.kind);
  if (static_cast<int>(values.size()) != expected) {
    std::string text;
    for (std::size_t i = 0; i < values.size(); ++i) {
      text += (i == 0 ? "" : ",") + shortestNumberText(values[i]);
    }
    throw std::invalid_argument(name + ": " + (text.empty() ? "no value" : text) + " is " +
                                std::to_string(values.size()) + " value" +
                                (values.size() == 1 ? "" : "s") + ", expected " +
                                (expected == 3 ? "3 (x,y,z)" : "1"));
  }
  const std::string problem =
      settingValueProblem(name, described, values.data(), static_cast<int>(values.size()));
  if (!problem.empty()) throw std::invalid_argument(problem);
  visitField(settings, index,
             [&](const auto& field, auto& part) { writeSettingField(field, part, values.data()); });
}

void setSetting(ControllerSettings& settings, const std::string& key,
                const std::vector<double>& values) {
  const SettingDescription* setting = findSetting(key);
  if (setting == nullptr) {
    throw std::invalid_argument("setting " + key +
                                ": unknown setting (`cmpcc settings` lists them)");
  }
  setSetting(settings, *setting, values);
}

void validateControllerSettingRanges(const ControllerSettings& settings) {
  const Table& t = table();
  for (std::size_t i = 0; i < t.descriptions.size(); ++i) {
    double values[3];
    const int count = readValues(settings, i, values);
    for (int j = 0; j < count; ++j) {
      if (!settingValueAllowed(t.descriptions[i], values[j])) {
        throw std::invalid_argument(settingValueProblem(std::string("setting ") + t.keys[i],
                                                        t.descriptions[i], values, count));
      }
    }
  }
}

}  // namespace cmpcc
