#pragma once
// Text helpers shared by the trajectory loaders and writers (private to cmpcc_io).

#include <string>
#include <string_view>

#include "cmpcc/io/load_error.hpp"
#include "cmpcc/io/text_file.hpp"

namespace cmpcc::io::trajectory_text {

inline std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

/// The whole file, or a LoadError naming it when it cannot be read (readTextFile).
inline std::string readFile(const std::string& path) { return readTextFile(path); }

}  // namespace cmpcc::io::trajectory_text
