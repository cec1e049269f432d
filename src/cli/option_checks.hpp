#pragma once
// Checks of numeric command-line options, shared by every command. A value is first parsed
// strictly (the whole text, a finite number; CLI11 alone would take "nan" and "inf"), then
// checked by the settings' own validate() where the option sets a settings field, so that a
// range is written once, in validate(). The error names the option (CLI11 prefixes it) and the
// value, and the command exits with code 2 (main.cpp).

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "cmpcc/core/number_text.hpp"

namespace cmpcc::cli {

/// `text` as a finite double, an int or an unsigned 64-bit integer (the whole text, decimal),
/// else nothing.
template <class Value>
std::optional<Value> parseStrictly(const std::string& text) {
  static_assert(std::is_same_v<Value, double> || std::is_same_v<Value, int> ||
                std::is_same_v<Value, std::uint64_t>);
  if constexpr (std::is_same_v<Value, double>) {
    double value = 0.0;
    if (parseNumber(text, value) != NumberParse::ok) return std::nullopt;
    return value;
  } else if constexpr (std::is_same_v<Value, int>) {
    std::int64_t value = 0;
    if (!parseInteger(text, value) || value < std::numeric_limits<int>::min() ||
        value > std::numeric_limits<int>::max()) {
      return std::nullopt;
    }
    return static_cast<int>(value);
  } else {
    std::uint64_t value = 0;
    if (!parseUnsigned(text, value)) return std::nullopt;
    return value;
  }
}

/// "value 'nan' is not a finite number" / "... not an integer", or empty when it parses.
template <class Value>
std::string parseError(const std::string& text, std::optional<Value>& value) {
  value = parseStrictly<Value>(text);
  if (value) return {};
  const char* expected = std::is_same_v<Value, double> ? "a finite number"
                         : std::is_same_v<Value, int>  ? "an integer"
                                                       : "an integer in [0, 2^64)";
  return "value '" + text + "' is not " + expected;
}

/// The option's value written by `assign` into a default `Settings`, then
/// `Settings::validate()`: its message (the field and the rule) is the option's error.
template <class Settings, class Value>
CLI::Validator validatedBy(std::function<void(Settings&, Value)> assign,
                           const std::string& description = {}) {
  return CLI::Validator(
      [assign](std::string& text) -> std::string {
        std::optional<Value> value;
        if (std::string error = parseError(text, value); !error.empty()) return error;
        Settings settings;
        assign(settings, *value);
        try {
          settings.validate();
        } catch (const std::invalid_argument& error) {
          return "value '" + text + "' out of range: " + error.what();
        }
        return {};
      },
      description);
}

template <class Value>
std::string numberText(Value value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

/// For an option that sets no settings field: a finite number (or an int) in [lower, upper].
template <class Value>
CLI::Validator numberIn(Value lower, Value upper) {
  return CLI::Validator(
      [lower, upper](std::string& text) -> std::string {
        std::optional<Value> value;
        if (std::string error = parseError(text, value); !error.empty()) return error;
        if (*value < lower || *value > upper) {
          return "value '" + text + "' out of range: must be in [" + numberText(lower) + ", " +
                 numberText(upper) + "]";
        }
        return {};
      },
      "[" + numberText(lower) + ", " + numberText(upper) + "]");
}

}  // namespace cmpcc::cli
