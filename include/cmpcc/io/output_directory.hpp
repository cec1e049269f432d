#pragma once
/// @file
/// Writing a command's output folder so that a failure leaves nothing behind.

#include <filesystem>
#include <functional>
#include <string>

namespace cmpcc::io {

/// Calls `write(folder)` to fill the output folder `directory`. When `directory` does not exist
/// yet, `folder` is a fresh folder of the same name inside a hidden staging folder next to it
/// (`.cmpcc-partial-<pid>`; the same name, so that what is written may mention it), moved to
/// `directory` once `write` returns. If `write` throws, every folder made here (the staging
/// folder, and the parents of `directory` that did not exist) is removed and the exception
/// rethrown: an --out folder that did not exist before does not exist after a failure. An
/// existing `directory` is written into directly (the writers replace each file atomically).
void writeDirectory(const std::string& directory,
                    const std::function<void(const std::filesystem::path& folder)>& write);

}  // namespace cmpcc::io
