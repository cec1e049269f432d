#include "cmpcc/io/output_directory.hpp"

#include <unistd.h>

#include <stdexcept>
#include <system_error>

namespace cmpcc::io {

void writeDirectory(const std::string& directory,
                    const std::function<void(const std::filesystem::path& folder)>& write) {
  namespace fs = std::filesystem;
  if (directory.empty()) throw std::invalid_argument("output folder: empty name");
  fs::path target = fs::path(directory).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();  // "out/" -> "out"
  if (fs::exists(target)) {
    if (!fs::is_directory(target)) {
      throw std::runtime_error(directory + ": exists and is not a folder");
    }
    write(target);
    return;
  }
  // The outermost missing ancestor: everything from it down is ours to remove on failure.
  fs::path created = target;
  while (created.has_parent_path() && created.parent_path() != created &&
         !fs::exists(created.parent_path())) {
    created = created.parent_path();
  }
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const fs::path staging = parent / (".cmpcc-partial-" + std::to_string(::getpid()));
  const fs::path folder = staging / target.filename();
  const auto clean_up = [&] {
    std::error_code ignored;
    fs::remove_all(staging, ignored);
    if (created != target) fs::remove_all(created, ignored);
  };
  try {
    fs::create_directories(folder);
    write(folder);
    fs::rename(folder, target);
    fs::remove(staging);
  } catch (...) {
    clean_up();
    throw;
  }
}

}  // namespace cmpcc::io
