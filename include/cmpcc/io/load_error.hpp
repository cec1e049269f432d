#pragma once
/// @file
/// The one error type of every loader: it names the file, where in it, and the offending value.

#include <stdexcept>
#include <string>

namespace cmpcc::io {

/// Thrown by every loader on unreadable or invalid input. what() reads
/// "<file>: <location>: <message> (value: <value>)", e.g.
/// "ref.csv: line 7, column vx: not a number (value: 'abc')". In what() the value is printable:
/// control and non-ASCII bytes appear as \xHH and a value longer than 80 characters is cut
/// ("..."), so a binary or huge input cannot flood a terminal; value() keeps it as it was.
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
    if (!value.empty()) text += " (value: '" + printable(value) + "')";
    return text;
  }

  static std::string printable(const std::string& value) {
    constexpr std::size_t kShown = 80;
    static const char kHex[] = "0123456789abcdef";
    std::string text;
    for (std::size_t i = 0; i < value.size() && i < kShown; ++i) {
      const auto byte = static_cast<unsigned char>(value[i]);
      if (byte >= 0x20 && byte < 0x7f) {
        text += static_cast<char>(byte);
      } else {
        text += "\\x";
        text += kHex[byte >> 4];
        text += kHex[byte & 0xf];
      }
    }
    if (value.size() > kShown) text += "...";
    return text;
  }

  std::string file_;
  std::string location_;
  std::string value_;
};

}  // namespace cmpcc::io
