#pragma once
// Text helpers shared by the trajectory loaders and writers (private to cmpcc_io).

#include <charconv>
#include <string>
#include <string_view>
#include <system_error>

#include "cmpcc/io/load_error.hpp"
#include "cmpcc/io/text_file.hpp"

namespace cmpcc::io::trajectory_text {

enum class NumberStatus { ok, not_a_number, not_finite };

inline std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

/// Strict decimal parse of the whole text (locale-independent). Infinities, NaNs (also YAML's
/// .inf/.nan spellings) and values out of double range are reported as not finite.
inline NumberStatus parseNumber(std::string_view text, double& value) {
  text = trim(text);
  if (text.empty()) return NumberStatus::not_a_number;
  std::string_view body = text;
  if (body.front() == '+') body.remove_prefix(1);
  std::string_view bare = body;
  if (!bare.empty() && bare.front() == '-') bare.remove_prefix(1);
  if (!bare.empty() && bare.front() == '.') {
    std::string lower;
    for (char c : bare) lower += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    if (lower == ".inf" || lower == ".nan") return NumberStatus::not_finite;
  }
  const char* begin = body.data();
  const char* end = body.data() + body.size();
  const auto [stop, error] = std::from_chars(begin, end, value, std::chars_format::general);
  if (error == std::errc::result_out_of_range && stop == end) return NumberStatus::not_finite;
  if (error != std::errc() || stop != end) return NumberStatus::not_a_number;
  if (!(value - value == 0.0)) return NumberStatus::not_finite;
  return NumberStatus::ok;
}

/// The whole file, or a LoadError naming it when it cannot be read (readTextFile).
inline std::string readFile(const std::string& path) { return readTextFile(path); }

}  // namespace cmpcc::io::trajectory_text
