#include "cmpcc/io/trajectory_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <string>

#include "cmpcc/io/load_error.hpp"
#include "cmpcc/io/text_file.hpp"
#include "io/trajectory_error_check.hpp"
#include "io/trajectory_test_files.hpp"

namespace cmpcc {
namespace {

using test::expectLoadError;

class TrajectoryFile : public test::TrajectoryFiles {};

const char* const kYaml =
    "format: cmpcc-trajectory\nversion: 1\ntopology: open\nsegments:\n"
    "  - duration: 2\n    x: [0, 1]\n    y: [0]\n    z: [1]\n";
const char* const kCsv = "t,x,y,z\n0,0,0,1\n1,1,0,1\n2,2,0,1\n3,3,0,1\n";

TEST_F(TrajectoryFile, DispatchesOnTheExtension) {
  for (const char* name : {"a.yaml", "b.yml", "c.YAML"}) {
    const Trajectory t = io::loadTrajectory(write(name, kYaml));
    EXPECT_EQ(t.segmentCount(), 1u) << name;
    EXPECT_EQ(t.endTime(), 2.0);
  }
  for (const char* name : {"d.csv", "e.CSV"}) {
    const Trajectory t = io::loadTrajectory(write(name, kCsv));
    EXPECT_EQ(t.segmentCount(), 3u) << name;
    EXPECT_NEAR(t.position(1.5).x(), 1.5, 1e-15);  // a spline through points on a line is the line
  }
  // A YAML file named .csv is read as CSV, and says so.
  const std::string wrong = write("yaml_inside.csv", kYaml);
  expectLoadError([&] { io::loadTrajectory(wrong); }, wrong, "line 1, column 1", "wrong header",
                  "format: cmpcc-trajectory");
}

TEST_F(TrajectoryFile, UnknownExtensionsAndMissingFilesAreClearErrors) {
  const std::string text = write("ref.txt", kCsv);
  expectLoadError([&] { io::loadTrajectory(text); }, text, "", "unknown trajectory file type",
                  ".txt");
  const std::string bare = write("reference", kCsv);
  expectLoadError([&] { io::loadTrajectory(bare); }, bare, "", "unknown trajectory file type",
                  "no extension");
  const std::string dotted_dir = path("dir.yaml/reference");
  expectLoadError([&] { io::loadTrajectory(dotted_dir); }, dotted_dir, "",
                  "unknown trajectory file type", "no extension");
  const std::string missing = path("missing.yml");
  expectLoadError([&] { io::loadTrajectory(missing); }, missing, "",
                  "cannot open the file (no such file)", "");
}

// io::readTextFile, which every loader reads through: what is not a readable text file is an
// error naming it before any format looks at it.
TEST_F(TrajectoryFile, FoldersFifosAndBinaryFilesAreRejectedBeforeParsing) {
  const std::string folder = path("folder.yaml");
  std::filesystem::create_directories(folder);
  expectLoadError([&] { io::loadTrajectory(folder); }, folder, "",
                  "cannot open the file (it is a directory)", "");
  // A FIFO would block the reader forever.
  const std::string fifo = path("fifo.csv");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expectLoadError([&] { io::loadTrajectory(fifo); }, fifo, "",
                  "cannot open the file (not a regular file)", "");
  // The NUL at byte 9 (1-based), after a valid header line.
  const std::string binary = write("binary.csv", std::string("t,x,y,z\n\0\x01\xff", 11));
  expectLoadError([&] { io::loadTrajectory(binary); }, binary, "byte 9",
                  "binary data (a NUL byte): expected a text file", "");
  EXPECT_EQ(io::readTextFile(write("text.csv", kCsv)), kCsv);
}

TEST(LoadError, ShowsTheValuePrintableAndShort) {
  const io::LoadError control("f", "line 1", "bad", std::string("a\x01\xfe\n", 4));
  EXPECT_STREQ(control.what(), "f: line 1: bad (value: 'a\\x01\\xfe\\x0a')");
  EXPECT_EQ(control.value(), std::string("a\x01\xfe\n", 4));  // kept as it was
  const io::LoadError long_value("f", "", "bad", std::string(100, 'x'));
  EXPECT_EQ(std::string(long_value.what()), "f: bad (value: '" + std::string(80, 'x') + "...')");
}

}  // namespace
}  // namespace cmpcc
