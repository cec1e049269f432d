#pragma once
/// @file
/// Output files written whole or not at all.

#include <filesystem>
#include <string>

namespace cmpcc::io {

/// Writes `content` to `path` + ".partial" and renames it to `path`, so a reader never sees a
/// half-written file and an error leaves the previous file (or none). Throws std::runtime_error
/// naming the file on I/O failure.
void writeFileAtomically(const std::filesystem::path& path, const std::string& content);

}  // namespace cmpcc::io
