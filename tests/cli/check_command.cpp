// `cmpcc check`: runs the built executable and checks exit codes, stdout and stderr.

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cmpcc/io/corridor_file.hpp"
#include "cmpcc/io/trajectory_yaml.hpp"
#include "geometry/test_shapes.hpp"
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

// p(t) = (t, 0, 0), t in [0, 10], as a cmpcc trajectory file.
std::string straightLine() {
  const std::string path = scratch("line.yaml");
  std::ofstream(path, std::ios::binary) << "format: cmpcc-trajectory\nversion: 1\ntopology: open\n"
                                           "segments:\n  - duration: 10\n    x: [0, 1]\n"
                                           "    y: [0]\n    z: [0]\n";
  return path;
}

std::string corridorFile(const std::string& name, std::vector<cmpcc::Polyhedron> polyhedra) {
  const std::string path = scratch(name);
  cmpcc::io::saveCorridor(path, cmpcc::Corridor(std::move(polyhedra)));
  return path;
}

// A wide box hands over to one whose floor is 3 cm under the line: from t = 3.96 on the
// clearance is below 5 cm (the notch's edge at x = 4, then the floor), down to 0.03 m.
std::string narrowingCorridor() {
  using cmpcc::test::box;
  return corridorFile("narrowing.yaml",
                      {box({-1, -1, -1}, {4, 1, 1}), box({3, -1, -0.03}, {11, 1, 1})});
}

TEST(CheckCommand, WarnsWhereTheReferenceComesCloserThanTheTubeMargin) {
  const std::string arguments =
      "--reference " + straightLine() + " --corridor " + narrowingCorridor();
  const CheckRun run = runCheck(arguments);
  // Covered: a warning, not a failure.
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_EQ(run.err, "");
  EXPECT_NE(run.out.find("minimum clearance: 0.03 m at t = "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("tube margin: 0.05 m; stretches closer to the boundary: 1\n"),
            std::string::npos)
      << run.out;
  // The stretch starts at 3.96 (bisected to 1e-9 s, printed to 1e-6 s) and runs to the end.
  EXPECT_NE(run.out.find("warning: t in [3.960000, 10.000000] s: clearance down to 0.03 m at t = "),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("(polyhedron 1 face 5), below the tube margin 0.05 m\n"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("smallest local minima of the clearance ("), std::string::npos);
  EXPECT_NE(run.out.find("result: covered\n"), std::string::npos);

  // A margin below the floor's 3 cm: no warning.
  const CheckRun narrow = runCheck(arguments + " --margin 0.02");
  EXPECT_EQ(narrow.exit_code, 0) << narrow.err;
  EXPECT_NE(narrow.out.find("tube margin: 0.02 m; stretches closer to the boundary: 0\n"),
            std::string::npos)
      << narrow.out;
  EXPECT_EQ(narrow.out.find("warning:"), std::string::npos) << narrow.out;
}

TEST(CheckCommand, MinClearanceTurnsTheExitCodeToOne) {
  const std::string arguments =
      "--reference " + straightLine() + " --corridor " + narrowingCorridor();
  const CheckRun met = runCheck(arguments + " --min-clearance 0.02");
  EXPECT_EQ(met.exit_code, 0) << met.out << met.err;
  EXPECT_NE(met.out.find("required clearance (--min-clearance): 0.02 m: met\n"), std::string::npos)
      << met.out;
  EXPECT_NE(met.out.find("result: covered\n"), std::string::npos);

  const CheckRun missed = runCheck(arguments + " --min-clearance 0.04");
  EXPECT_EQ(missed.exit_code, 1) << missed.out << missed.err;
  EXPECT_NE(missed.out.find("required clearance (--min-clearance): 0.04 m: NOT met\n"),
            std::string::npos)
      << missed.out;
  EXPECT_NE(missed.out.find("result: covered, but the clearance is below --min-clearance\n"),
            std::string::npos)
      << missed.out;
  EXPECT_EQ(missed.err, "");

  // Not covered stays exit 1 whatever --min-clearance says.
  using cmpcc::test::box;
  const std::string gap =
      corridorFile("gap.yaml", {box({-1, -1, -1}, {4, 1, 1}), box({4.5, -1, -1}, {11, 1, 1})});
  const CheckRun outside =
      runCheck("--reference " + straightLine() + " --corridor " + gap + " --min-clearance 0");
  EXPECT_EQ(outside.exit_code, 1) << outside.out << outside.err;
  EXPECT_NE(outside.out.find("result: NOT covered\n"), std::string::npos) << outside.out;
  // The gap: 0.25 m from both boxes at its middle.
  EXPECT_NE(outside.out.find("minimum clearance: -0.25 m at t = 4.250000 s"), std::string::npos)
      << outside.out;
}

TEST(CheckCommand, ASharedFaceIsNotABoundary) {
  // Boxes meeting face to face at x = 5: the line through the shared face keeps clearance 1.
  using cmpcc::test::box;
  const std::string corridor = corridorFile(
      "face_to_face.yaml", {box({-1, -1, -1}, {5, 1, 1}), box({5, -1, -1}, {11, 1, 1})});
  const CheckRun run = runCheck("--reference " + straightLine() + " --corridor " + corridor +
                                " --min-clearance 0.99");
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("minimum clearance: 1 m at t = "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("stretches closer to the boundary: 0\n"), std::string::npos) << run.out;
}

TEST(CheckCommand, BadClearanceFlagsGiveExitTwoNamingFlagAndValue) {
  const std::string arguments =
      "--reference " + straightLine() + " --corridor " + narrowingCorridor();
  struct Case {
    const char* flags;
    const char* message;
  };
  for (const Case& bad :
       {Case{"--margin -1",
             "--margin: value '-1' out of range: CorridorValidationSettings: clearance_margin "
             "must be finite and non-negative (got -1)"},
        Case{"--margin abc", "--margin: value 'abc' is not a finite number"},
        Case{"--margin nan", "--margin: value 'nan' is not a finite number"},
        Case{"--min-clearance inf", "--min-clearance: value 'inf' is not a finite number"},
        Case{"--min-clearance -0.1",
             "--min-clearance: value '-0.1' out of range: CorridorValidationSettings: "
             "clearance_margin must be finite and non-negative (got -0.1)"},
        Case{"--min-clearance 0.1x", "--min-clearance: value '0.1x' is not a finite number"}}) {
    const CheckRun run = runCheck(arguments + " " + bad.flags);
    EXPECT_EQ(run.exit_code, 2) << bad.flags << ": " << run.out << run.err;
    EXPECT_EQ(run.out, "") << bad.flags;
    EXPECT_NE(run.err.find(bad.message), std::string::npos) << bad.flags << ": " << run.err;
  }
  // A flag without its value: the parser's error, exit 2 too.
  const CheckRun missing = runCheck(arguments + " --min-clearance");
  EXPECT_EQ(missing.exit_code, 2) << missing.out << missing.err;
  EXPECT_EQ(missing.out, "");
  EXPECT_NE(missing.err.find("--min-clearance"), std::string::npos) << missing.err;
}

TEST(CheckCommand, JsonOutputAgreesWithTheText) {
  const std::string arguments =
      "--reference " + straightLine() + " --corridor " + narrowingCorridor();
  const CheckRun run = runCheck(arguments + " --json --min-clearance 0.04");
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  const auto json = nlohmann::json::parse(run.out);
  EXPECT_TRUE(json["covered"].get<bool>());
  EXPECT_TRUE(json["below_min_clearance"].get<bool>());
  EXPECT_NEAR(json["min_clearance"]["clearance_m"].get<double>(), 0.03, 1e-12);
  EXPECT_EQ(json["min_clearance"]["polyhedron"].get<int>(), 1);
  ASSERT_EQ(json["below_margin"].size(), 1u);
  EXPECT_NEAR(json["below_margin"][0]["interval"][0].get<double>(), 3.96, 2e-9);
  EXPECT_DOUBLE_EQ(json["tube_margin_m"].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(json["min_clearance_required_m"].get<double>(), 0.04);
  EXPECT_EQ(json["coverage"].size(), 2u);
}

}  // namespace
