// `cmpcc check`: runs the built executable and checks exit codes, stdout and stderr.

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cmpcc/io/corridor_file.hpp"
#include "cmpcc/io/trajectory_yaml.hpp"
#include "geometry/test_trajectories.hpp"

namespace {

struct CheckRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string scratch(const std::string& name) {
  // One folder per test: ctest runs the tests of this file in parallel processes.
  const auto dir = std::filesystem::path(CMPCC_BINARY_DIR) / "test-scratch" / "check_command" /
                   ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

CheckRun runCheck(const std::string& arguments) {
  const std::string out_path = scratch("stdout.txt");
  const std::string err_path = scratch("stderr.txt");
  const std::string command = std::string("'") + CMPCC_EXECUTABLE + "' check " + arguments + " >'" +
                              out_path + "' 2>'" + err_path + "'";
  const int status = std::system(command.c_str());
  CheckRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = slurp(out_path);
  run.err = slurp(err_path);
  return run;
}

const std::string kExamples = std::string(CMPCC_SOURCE_DIR) + "/examples/";

// The example lap from its formula (independent of the shipped reference file).
std::string lapReference() {
  const double w = 2.0 * M_PI / 20.0;
  const auto lap = cmpcc::test::closedQuinticFit(
      20.0, 80,
      [w](double t) {
        return Eigen::Vector3d(4.0 * std::sin(w * t), 2.0 * std::sin(2.0 * w * t),
                               1.5 + 0.5 * std::cos(w * t));
      },
      [w](double t) {
        return Eigen::Vector3d(4.0 * w * std::cos(w * t), 4.0 * w * std::cos(2.0 * w * t),
                               -0.5 * w * std::sin(w * t));
      },
      [w](double t) {
        return Eigen::Vector3d(-4.0 * w * w * std::sin(w * t), -8.0 * w * w * std::sin(2.0 * w * t),
                               -0.5 * w * w * std::cos(w * t));
      });
  const std::string path = scratch("lap_reference.yaml");
  std::ofstream out(path, std::ios::binary);
  cmpcc::io::saveTrajectoryYaml(out, lap);
  return path;
}

TEST(CheckCommand, ShippedExamplesAreCovered) {
  for (const char* corridor : {"lap_corridor.yaml", "lap_corridor_authors.yaml"}) {
    const CheckRun run = runCheck("--reference " + kExamples + "lap_reference.yaml --corridor " +
                                  kExamples + corridor);
    EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
    EXPECT_NE(run.out.find("gaps (reference outside every polyhedron): none"), std::string::npos)
        << run.out;
    EXPECT_NE(run.out.find("consecutive polyhedra without overlap: none"), std::string::npos);
    EXPECT_NE(run.out.find("result: covered"), std::string::npos);
    EXPECT_NE(run.out.find("polyhedron 35: ["), std::string::npos);
    EXPECT_NE(run.out.find("minimum clearance: "), std::string::npos);
    EXPECT_EQ(run.err, "");
  }
}

TEST(CheckCommand, ReportsAuthorsFormatAndRemovedDuplicates) {
  const CheckRun run = runCheck("--reference " + lapReference() + " --corridor " + kExamples +
                                "lap_corridor_authors.yaml");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("(authors' corridor.yaml, 36 polyhedra, up to 14 faces; removed 9 "
                         "duplicated and 0 redundant faces)"),
            std::string::npos)
      << run.out;
}

TEST(CheckCommand, MissingPolyhedronGivesExitOneAndTheGap) {
  const auto corridor = cmpcc::io::loadCorridor(kExamples + "lap_corridor.yaml");
  auto polyhedra = corridor.polyhedra();
  polyhedra.erase(polyhedra.begin() + 10);
  const std::string path = scratch("holed_corridor.yaml");
  cmpcc::io::saveCorridor(path, cmpcc::Corridor(polyhedra));
  const CheckRun run = runCheck("--reference " + lapReference() + " --corridor " + path);
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.out.find("result: NOT covered"), std::string::npos) << run.out;
  // Box 10 held chord 10, t in [5.56, 6.11] s: the gap lies inside it.
  const auto gaps = run.out.find("gaps (reference outside every polyhedron):\n  [");
  ASSERT_NE(gaps, std::string::npos) << run.out;
  double begin = 0.0;
  double end = 0.0;
  ASSERT_EQ(std::sscanf(run.out.c_str() + run.out.find("[", gaps), "[%lf, %lf]", &begin, &end), 2)
      << run.out.substr(gaps);
  EXPECT_GT(begin, 10 * 20.0 / 36);
  EXPECT_LT(end, 11 * 20.0 / 36);
  // Boxes 9 and 11 still overlap (their margins reach round the bend): only the gap shows.
  EXPECT_NE(run.out.find("consecutive polyhedra without overlap: none"), std::string::npos);
  EXPECT_NE(run.out.find("minimum clearance: -"), std::string::npos);
}

TEST(CheckCommand, InvalidInputGivesExitTwoAndNothingOnStdout) {
  std::string text = slurp(kExamples + "lap_corridor_authors.yaml");
  const auto third =
      text.find("  - points:", text.find("  - points:", text.find("  - points:") + 1) + 1);
  const auto normal = text.find("normals:\n      - {", third);
  text.replace(text.find('{', normal), text.find('}', normal) - text.find('{', normal) + 1,
               "{x: 0.0, y: abc, z: 0.0}");
  const std::string bad = scratch("bad_corridor.yaml");
  std::ofstream(bad, std::ios::binary) << text;
  CheckRun run = runCheck("--reference " + lapReference() + " --corridor " + bad);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.out, "");
  EXPECT_NE(run.err.find(bad), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("polyhedrons[2].normals[0].y"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("not a number (value: 'abc')"), std::string::npos) << run.err;

  run = runCheck("--reference " + scratch("no_such_reference.yaml") + " --corridor " + kExamples +
                 "lap_corridor.yaml");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.out, "");
  EXPECT_NE(run.err.find("no_such_reference.yaml"), std::string::npos) << run.err;

  run = runCheck("--reference " + lapReference());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.out, "");
  EXPECT_NE(run.err.find("--corridor"), std::string::npos) << run.err;

  run = runCheck("--reference " + lapReference() + " --corridor " + kExamples +
                 "lap_corridor.yaml --step 0");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.out, "");
}

}  // namespace
