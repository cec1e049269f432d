#include "cmpcc/io/text_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "cmpcc/io/load_error.hpp"

namespace cmpcc::io {

std::string readTextFile(const std::string& path) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (status.type() == std::filesystem::file_type::not_found) {
    throw LoadError(path, "", "cannot open the file (no such file)");
  }
  if (status.type() == std::filesystem::file_type::directory) {
    throw LoadError(path, "", "cannot open the file (it is a directory)");
  }
  if (!error && status.type() != std::filesystem::file_type::regular) {
    throw LoadError(path, "", "cannot open the file (not a regular file)");
  }
  errno = 0;
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    const int reason = errno;
    throw LoadError(path, "",
                    std::string("cannot open the file (") +
                        (reason != 0 ? std::strerror(reason) : "unknown reason") + ")");
  }
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) throw LoadError(path, "", "read error");
  std::string bytes = text.str();
  const std::size_t nul = bytes.find('\0');
  if (nul != std::string::npos) {
    throw LoadError(path, "byte " + std::to_string(nul + 1),
                    "binary data (a NUL byte): expected a text file");
  }
  return bytes;
}

}  // namespace cmpcc::io
