#include "cmpcc/core/setting_fields.hpp"

#include <cmath>
#include <stdexcept>

#include "cmpcc/core/number_text.hpp"

namespace cmpcc {

std::string settingRuleText(SettingKind kind, const SettingRange& range) {
  if (kind == SettingKind::flag) return "0 or 1";
  const bool bounded_below = std::isfinite(range.lower);
  const bool bounded_above = std::isfinite(range.upper);
  if (bounded_below && bounded_above) {
    return std::string(range.lower_open ? "(" : "[") + shortestNumberText(range.lower) + ", " +
           shortestNumberText(range.upper) + (range.upper_open ? ")" : "]");
  }
  if (bounded_below) return (range.lower_open ? "> " : ">= ") + shortestNumberText(range.lower);
  if (bounded_above) return (range.upper_open ? "< " : "<= ") + shortestNumberText(range.upper);
  return "finite";
}

std::string settingRuleText(const SettingDescription& setting) {
  return settingRuleText(setting.kind,
                         {setting.lower, setting.upper, setting.lower_open, setting.upper_open});
}

bool settingValueAllowed(const SettingDescription& setting, double value) {
  if (!std::isfinite(value)) return false;
  if (setting.lower_open ? !(value > setting.lower) : !(value >= setting.lower)) return false;
  if (setting.upper_open ? !(value < setting.upper) : !(value <= setting.upper)) return false;
  if (setting.kind == SettingKind::integer || setting.kind == SettingKind::flag) {
    return value == std::floor(value);
  }
  return true;
}

std::string settingValueProblem(const std::string& name, const SettingDescription& setting,
                                const double* values, int count) {
  for (int i = 0; i < count; ++i) {
    const double value = values[i];
    if (settingValueAllowed(setting, value)) continue;
    std::string text;
    for (int j = 0; j < count; ++j) text += (j == 0 ? "" : ",") + shortestNumberText(values[j]);
    std::string why;
    if (!std::isfinite(value)) {
      why = "is not a finite number";
    } else {
      const std::string rule = settingRuleText(setting);
      const bool interval = rule.front() == '[' || rule.front() == '(';
      const bool inside = (setting.lower_open ? value > setting.lower : value >= setting.lower) &&
                          (setting.upper_open ? value < setting.upper : value <= setting.upper);
      why = inside && setting.kind == SettingKind::integer
                ? "is not an integer"
                : std::string("is not ") + (interval ? "in " : "") + rule;
    }
    std::string message = name + ": " + text + " " + why;
    if (count == 3) message += std::string(" (") + "xyz"[i] + ")";
    return message;
  }
  return {};
}

void throwSettingProblem(const char* prefix, const SettingDescription& setting,
                         const double* values, int count) {
  throw std::invalid_argument(
      settingValueProblem(std::string(prefix) + setting.key, setting, values, count));
}

}  // namespace cmpcc
