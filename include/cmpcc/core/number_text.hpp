#pragma once
/// @file
/// Numbers as text in messages, files and commands: one formatter for the core's settings
/// messages and for the loaders, scenarios and runs (cmpcc::io::shortestNumberText is this one).

#include <charconv>
#include <string>

namespace cmpcc {

/// The shortest text that reads back as the same double (std::to_chars); a negative zero is
/// written as 0, so that a value and its negation of zero never read differently in a file.
inline std::string shortestNumberText(double value) {
  if (value == 0.0) return "0";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

}  // namespace cmpcc
