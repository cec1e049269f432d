#pragma once
/// @file
/// Output files written whole or not at all.

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>

namespace cmpcc::io {

/// Writes `content` to `path` + ".partial" and renames it to `path`, so a reader never sees a
/// half-written file and an error leaves the previous file (or none). Throws std::runtime_error
/// naming the file on I/O failure.
void writeFileAtomically(const std::filesystem::path& path, const std::string& content);

/// The same for content too large to hold in memory: `write` fills the temporary file (a binary
/// ofstream, seekable), which is renamed to `path` once it returns. If `write` or the file
/// fails, the temporary file is removed and the exception rethrown (std::runtime_error naming the
/// file for an I/O failure): neither file is left.
void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream& out)>& write);

}  // namespace cmpcc::io
