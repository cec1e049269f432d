#include "cmpcc/io/atomic_file.hpp"

#include <fstream>
#include <stdexcept>
#include <system_error>

namespace cmpcc::io {

void writeFileAtomically(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path temporary = path.string() + ".partial";
  {
    std::ofstream out(temporary, std::ios::binary);
    if (!out) throw std::runtime_error(temporary.string() + ": cannot open for writing");
    out << content;
    out.flush();
    if (!out) throw std::runtime_error(temporary.string() + ": write failed");
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    throw std::runtime_error(path.string() + ": cannot rename from " + temporary.string() + ": " +
                             error.message());
  }
}

void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream& out)>& write) {
  const std::filesystem::path temporary = path.string() + ".partial";
  try {
    {
      std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
      if (!out) throw std::runtime_error(temporary.string() + ": cannot open for writing");
      write(out);
      out.flush();
      if (!out) throw std::runtime_error(temporary.string() + ": write failed");
    }
    std::error_code error;
    std::filesystem::rename(temporary, path, error);
    if (error) {
      throw std::runtime_error(path.string() + ": cannot rename from " + temporary.string() + ": " +
                               error.message());
    }
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

}  // namespace cmpcc::io
