// Files written whole or not at all.

#include "cmpcc/io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace cmpcc::io {
namespace {

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::path(CMPCC_BINARY_DIR) / "test-scratch" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string contentOf(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(AtomicFile, AStreamWriterFillsTheFileAndLeavesNoTemporary) {
  const auto file = scratch("atomic_stream") / "out.bin";
  writeFileAtomically(file, [](std::ostream& out) {
    out << "abcdef";
    out.seekp(1);
    out << "X";  // seekable, as the bag writer needs
    out.seekp(0, std::ios::end);
    out << std::string(1, '\0');
  });
  EXPECT_EQ(contentOf(file), std::string("aXcdef") + '\0');
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".partial"));
}

TEST(AtomicFile, AFailingStreamWriterLeavesNeitherFile) {
  const auto dir = scratch("atomic_stream_fail");
  const auto file = dir / "out.bin";
  EXPECT_THROW(writeFileAtomically(file,
                                   [](std::ostream& out) {
                                     out << "half";
                                     throw std::runtime_error("stopped");
                                   }),
               std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(file));
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".partial"));
  // A folder that does not exist: an error naming the temporary file, nothing made.
  try {
    writeFileAtomically(dir / "missing" / "out.bin", [](std::ostream&) {});
    FAIL() << "no error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("missing/out.bin.partial"), std::string::npos);
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "missing"));
}

}  // namespace
}  // namespace cmpcc::io
