#include "cmpcc/io/trajectory_file.hpp"

#include <gtest/gtest.h>

#include "cmpcc/io/load_error.hpp"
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
  expectLoadError([&] { io::loadTrajectory(missing); }, missing, "", "cannot open file", "");
}

}  // namespace
}  // namespace cmpcc
