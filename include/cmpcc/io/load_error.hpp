#pragma once
/// @file
/// The one error type of every loader: it names the file, where in it, and the offending value.

#include <stdexcept>
#include <string>

namespace cmpcc::io {

/// Thrown by every loader on unreadable or invalid input. what() reads
/// "<file>: <location>: <message> (value: <value>)", e.g.
/// "ref.csv: line 7, column vx: not a number (value: 'abc')".
class LoadError : public std::runtime_error {
 public:
  LoadError(std::string file, std::string location, std::string message, std::string value = {})
      : std::runtime_error(compose(file, location, message, value)),
        file_(std::move(file)),
        location_(std::move(location)),
        value_(std::move(value)) {}

  const std::string& file() const { return file_; }
  /// "line 7", "line 7, column vx", "polyhedrons[3].normals[2]", ...
  const std::string& location() const { return location_; }
  const std::string& value() const { return value_; }

 private:
  static std::string compose(const std::string& file, const std::string& location,
                             const std::string& message, const std::string& value) {
    std::string text = file;
    if (!location.empty()) text += ": " + location;
    text += ": " + message;
    if (!value.empty()) text += " (value: '" + value + "')";
    return text;
  }

  std::string file_;
  std::string location_;
  std::string value_;
};

}  // namespace cmpcc::io
