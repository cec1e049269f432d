#pragma once
/// @file
/// The description of a settings struct's fields: name, kind, unit, help and valid range, with
/// where each field is. One table per settings struct (next to its validate(), which iterates
/// it) is the only statement of a field's range; cmpcc/mpc/settings_description.hpp composes the
/// tables of ControllerSettings' parts into one description with dotted keys.
///
/// Pure data, no I/O. Checking a struct against its table does not allocate unless a field is
/// out of range (the error message is built then).

#include <Eigen/Core>
#include <cstddef>
#include <string>

namespace cmpcc {

enum class SettingKind { real, integer, flag, vector3 };

struct SettingDescription {
  /// Dotted path of the field, snake_case ("mpc.horizon"); in a part's own table
  /// (SettingField) the field's name alone ("horizon").
  const char* key;
  SettingKind kind;
  /// "m", "m/s", "s", "" (unitless), ...
  const char* unit;
  /// One sentence: what it does and why one would change it.
  const char* help;
  /// The valid range as text ("[5, 400]", "> 0", "(0, 1]", "0 or 1" for a flag), for every
  /// component of a vector3. settingRuleText of the numbers below; null in a part's own table.
  const char* rule;
  /// The same range as numbers (infinite where unbounded). A flag is [0, 1]; an integer's
  /// values are also integral.
  double lower, upper;
  bool lower_open, upper_open;
  /// The name of the setting's own option on `cmpcc fly` and `cmpcc montecarlo` (`--NAME`), or
  /// null: reached by `--set KEY=VALUE` only. Given by withOption() or withSwitch() in the
  /// part's table.
  const char* option;
  /// With `option`: true when the option takes no value and writes `switch_value` (withSwitch);
  /// false when it takes the setting's value (withOption; a vector3's one number for every
  /// axis, or x,y,z).
  bool option_is_switch;
  /// What a switch writes: every component of a vector3, a flag as 0 or 1.
  double switch_value;
  /// A file that gives the entry must give this field (a spec's entry such as a hit has no
  /// meaningful default force); false: an absent field keeps the struct's default. Given by
  /// requiredField() in the table.
  bool required = false;
};

/// A range of SettingDescription: the numbers, see the helpers below.
struct SettingRange {
  double lower, upper;
  bool lower_open, upper_open;
};
/// [lower, upper]
constexpr SettingRange closedRange(double lower, double upper) {
  return {lower, upper, false, false};
}
/// (lower, upper]
constexpr SettingRange openBelowRange(double lower, double upper) {
  return {lower, upper, true, false};
}
/// [lower, upper)
constexpr SettingRange openAboveRange(double lower, double upper) {
  return {lower, upper, false, true};
}
/// (lower, upper)
constexpr SettingRange openRange(double lower, double upper) { return {lower, upper, true, true}; }

/// One field of `Settings`: its description (key = the field's name) and the member it is. The
/// member pointer of the description's kind is set, the others are null.
template <class Settings>
struct SettingField {
  SettingDescription description;
  double Settings::*real = nullptr;
  int Settings::*integer = nullptr;
  bool Settings::*flag = nullptr;
  Eigen::Vector3d Settings::*vector3 = nullptr;
};

template <class Settings>
constexpr SettingField<Settings> realSetting(const char* name, double Settings::*field,
                                             const char* unit, SettingRange range,
                                             const char* help) {
  return {{name, SettingKind::real, unit, help, nullptr, range.lower, range.upper, range.lower_open,
           range.upper_open, nullptr, false, 0.0, false},
          field,
          nullptr,
          nullptr,
          nullptr};
}
template <class Settings>
constexpr SettingField<Settings> integerSetting(const char* name, int Settings::*field,
                                                SettingRange range, const char* help) {
  return {{name, SettingKind::integer, "", help, nullptr, range.lower, range.upper,
           range.lower_open, range.upper_open, nullptr, false, 0.0, false},
          nullptr,
          field,
          nullptr,
          nullptr};
}
template <class Settings>
constexpr SettingField<Settings> flagSetting(const char* name, bool Settings::*field,
                                             const char* help) {
  return {{name, SettingKind::flag, "", help, nullptr, 0.0, 1.0, false, false, nullptr, false, 0.0,
           false},
          nullptr,
          nullptr,
          field,
          nullptr};
}
template <class Settings>
constexpr SettingField<Settings> vector3Setting(const char* name, Eigen::Vector3d Settings::*field,
                                                const char* unit, SettingRange range,
                                                const char* help) {
  return {{name, SettingKind::vector3, unit, help, nullptr, range.lower, range.upper,
           range.lower_open, range.upper_open, nullptr, false, 0.0, false},
          nullptr,
          nullptr,
          nullptr,
          field};
}

/// `field` with its own command-line option `--option` (SettingDescription::option): the CLI
/// registers one for every such setting of the controller's description, with its help, unit,
/// default and range, so that a setting becomes a named option by this one word in its table.
template <class Settings>
constexpr SettingField<Settings> withOption(const char* option, SettingField<Settings> field) {
  field.description.option = option;
  return field;
}

/// `field` that a file must give whenever it gives the entry (SettingDescription::required).
template <class Settings>
constexpr SettingField<Settings> requiredField(SettingField<Settings> field) {
  field.description.required = true;
  return field;
}

/// `field` with its own command-line switch `--option`, which takes no value and writes `value`
/// (a flag: 0 for false, 1 for true; a vector3: every component), like `--no-tube` for
/// mpc.tube_constraints = false. Not giving the switch leaves the setting as it is.
template <class Settings>
constexpr SettingField<Settings> withSwitch(const char* option, double value,
                                            SettingField<Settings> field) {
  field.description.option = option;
  field.description.option_is_switch = true;
  field.description.switch_value = value;
  return field;
}

/// The fields of one settings struct, in declaration order (a view of a static table).
template <class Settings>
struct SettingFields {
  const SettingField<Settings>* first;
  std::size_t count;
  const SettingField<Settings>* begin() const { return first; }
  const SettingField<Settings>* end() const { return first + count; }
  std::size_t size() const { return count; }
};

/// The rule text of a range: "[5, 400]", "(0, 1]", ">= 0" (upper unbounded), "finite" (both
/// unbounded), "0 or 1" for a flag; numbers in the shortest round-trip form.
std::string settingRuleText(SettingKind kind, const SettingRange& range);
std::string settingRuleText(const SettingDescription& setting);

/// Number of values of a setting: 3 for a vector3, else 1.
inline int settingValueCount(SettingKind kind) { return kind == SettingKind::vector3 ? 3 : 1; }

/// Whether one value (one component of a vector3) is allowed: finite, inside the range,
/// integral for an integer, 0 or 1 for a flag.
bool settingValueAllowed(const SettingDescription& setting, double value);

/// Empty when all `count` values are allowed (settingValueAllowed), else the message
/// "NAME: VALUE is not in RULE" (or "... is not an integer", "... is not a finite number",
/// for a vector3 "NAME: x,y,z is not in RULE (y)"), numbers in the shortest round-trip form.
std::string settingValueProblem(const std::string& name, const SettingDescription& setting,
                                const double* values, int count);

/// The field's values into `out` (room for 3): 1 (a flag as 0 or 1) or 3; returns the count.
template <class Settings>
int readSettingField(const SettingField<Settings>& field, const Settings& settings, double* out) {
  switch (field.description.kind) {
    case SettingKind::real:
      out[0] = settings.*field.real;
      return 1;
    case SettingKind::integer:
      out[0] = settings.*field.integer;
      return 1;
    case SettingKind::flag:
      out[0] = settings.*field.flag ? 1.0 : 0.0;
      return 1;
    case SettingKind::vector3:
// For a struct smaller than a vector3 (a table without one), GCC 12 inlines this into a caller
// whose object it knows and warns of the read it cannot prove unreachable: a vector3 field's
// pointer is set only in tables of structs that hold one (vector3Setting's member type).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
#endif
      for (int axis = 0; axis < 3; ++axis) out[axis] = (settings.*field.vector3)(axis);
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
      return 3;
  }
  return 0;
}

/// Writes values already checked by settingValueProblem (settingValueCount of them).
template <class Settings>
void writeSettingField(const SettingField<Settings>& field, Settings& settings,
                       const double* values) {
  switch (field.description.kind) {
    case SettingKind::real:
      settings.*field.real = values[0];
      break;
    case SettingKind::integer:
      settings.*field.integer = static_cast<int>(values[0]);
      break;
    case SettingKind::flag:
      settings.*field.flag = values[0] != 0.0;
      break;
    case SettingKind::vector3:
      for (int axis = 0; axis < 3; ++axis) (settings.*field.vector3)(axis) = values[axis];
      break;
  }
}

/// The first field whose value is not allowed, or nullptr. Does not allocate.
template <class Settings>
const SettingField<Settings>* firstInvalidSettingField(const SettingFields<Settings>& fields,
                                                       const Settings& settings) {
  for (const SettingField<Settings>& field : fields) {
    double values[3];
    const int count = readSettingField(field, settings, values);
    for (int i = 0; i < count; ++i) {
      if (!settingValueAllowed(field.description, values[i])) return &field;
    }
  }
  return nullptr;
}

/// The non-template part of checkSettingFields: throws for the setting (known to be invalid).
[[noreturn]] void throwSettingProblem(const char* prefix, const SettingDescription& setting,
                                      const double* values, int count);

/// Throws std::invalid_argument(settingValueProblem(prefix + name, ...)) for the first field
/// out of range. Does not allocate when every field is in range.
template <class Settings>
void checkSettingFields(const SettingFields<Settings>& fields, const Settings& settings,
                        const char* prefix) {
  if (const SettingField<Settings>* field = firstInvalidSettingField(fields, settings)) {
    double values[3];
    const int count = readSettingField(*field, settings, values);
    throwSettingProblem(prefix, field->description, values, count);
  }
}

}  // namespace cmpcc
