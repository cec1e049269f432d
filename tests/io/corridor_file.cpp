#include "cmpcc/io/corridor_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cmpcc/geometry/corridor_builder.hpp"
#include "cmpcc/io/load_error.hpp"

namespace {

using cmpcc::io::loadCorridor;
using cmpcc::io::LoadError;

std::string scratchPath(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(CMPCC_BINARY_DIR) / "test-scratch" /
                                    "corridor_file" /
                                    ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = scratchPath(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// A unit cube [0, 1]^3 in the authors' format, with the face lines given.
std::string authorsCube(const std::string& extra_points = "",
                        const std::string& extra_normals = "") {
  return "header: test\n"
         "polyhedrons:\n"
         "  - points:\n"
         "      - {x: 1.0, y: 0.5, z: 0.5}\n"
         "      - {x: 0.0, y: 0.5, z: 0.5}\n"
         "      - {x: 0.5, y: 1.0, z: 0.5}\n"
         "      - {x: 0.5, y: 0.0, z: 0.5}\n"
         "      - {x: 0.5, y: 0.5, z: 1.0}\n"
         "      - {x: 0.5, y: 0.5, z: 0.0}\n" +
         extra_points +
         "    normals:\n"
         "      - {x: 2.0, y: 2.2e-16, z: -0.0}\n"
         "      - {x: -1.0, y: -0.0, z: 0.0}\n"
         "      - {x: 0.0, y: 3.0, z: 0.0}\n"
         "      - {x: -0.0, y: -1.0, z: -0.0}\n"
         "      - {x: 0.0, y: 0.0, z: 0.5}\n"
         "      - {x: 0.0, y: 0.0, z: -1.0}\n" +
         extra_normals;
}

struct ExpectedError {
  std::string location;  // substring of LoadError::location()
  std::string message;   // substring of what()
  std::string value;     // LoadError::value(), exactly
};

void expectLoadError(const std::string& path, const ExpectedError& expected) {
  try {
    loadCorridor(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const LoadError& error) {
    EXPECT_EQ(error.file(), path);
    EXPECT_NE(error.location().find(expected.location), std::string::npos)
        << "location: " << error.location();
    EXPECT_NE(std::string(error.what()).find(expected.message), std::string::npos) << error.what();
    EXPECT_EQ(error.value(), expected.value) << error.what();
    EXPECT_EQ(std::string(error.what()).rfind(path, 0), 0u) << error.what();
  }
}

TEST(AuthorsCorridor, LoadsWithUnitNormalsAndDropsDuplicates) {
  const std::string path = writeFile(
      "cube.yaml", authorsCube("      - {x: 1.0, y: 0.2, z: 0.9}\n",    // on the plane x = 1
                               "      - {x: 4.0, y: 0.0, z: 0.0}\n"));  // same face again
  cmpcc::io::CorridorLoadReport report;
  const auto corridor = loadCorridor(path, {}, &report);
  EXPECT_EQ(report.format, cmpcc::io::CorridorFormat::authors_yaml);
  ASSERT_EQ(corridor.size(), 1u);
  const auto& cube = corridor.polyhedron(0);
  ASSERT_EQ(cube.faceCount(), 6);
  ASSERT_EQ(report.polyhedra.size(), 1u);
  EXPECT_EQ(report.polyhedra[0].duplicate_faces, (std::vector<Eigen::Index>{6}));
  EXPECT_EQ(cube.normal(0), Eigen::Vector3d(1.0, 0.0, 0.0));  // 2.2e-16 snapped, normalised
  EXPECT_FALSE(std::signbit(cube.normal(0).z()));
  EXPECT_DOUBLE_EQ(cube.offset(0), 1.0);
  EXPECT_DOUBLE_EQ(cube.offset(1), 0.0);
  EXPECT_DOUBLE_EQ(cube.offset(4), 1.0);
  EXPECT_NEAR(report.polyhedra[0].chebyshev_radius, 0.5, 1e-12);
}

TEST(AuthorsCorridor, DropsRedundantFaces) {
  const std::string path =
      writeFile("redundant.yaml", authorsCube("      - {x: 2.0, y: 0.0, z: 0.0}\n",  // x <= 2
                                              "      - {x: 1.0, y: 0.0, z: 0.0}\n"));
  cmpcc::io::CorridorLoadReport report;
  EXPECT_EQ(loadCorridor(path, {}, &report).polyhedron(0).faceCount(), 6);
  EXPECT_EQ(report.polyhedra[0].redundant_faces, (std::vector<Eigen::Index>{6}));
}

TEST(CorridorFile, MissingEmptyAndNotYaml) {
  const std::string missing = scratchPath("does_not_exist.yaml");
  std::filesystem::remove(missing);
  expectLoadError(missing, {"", "cannot open the file", ""});
  expectLoadError(writeFile("empty.yaml", " \n\n"), {"", "the file is empty", ""});
  expectLoadError(writeFile("broken.yaml", "polyhedrons:\n  - points: [ {x: 1\n"),
                  {"line ", "not valid YAML", ""});
  expectLoadError(writeFile("list.yaml", "- 1\n- 2\n"),
                  {"top level", "expected a mapping of keys, got a sequence", "[1, 2]"});
  expectLoadError(writeFile("unknown.yaml", "corridor: 3\n"),
                  {"top level", "unknown corridor format", ""});
  expectLoadError(writeFile("other_format.yaml", "format: gcopter\n"),
                  {"line 1, format", "not a corridor format", "gcopter"});
}

TEST(AuthorsCorridor, MissingFieldsAndWrongTypes) {
  expectLoadError(writeFile("no_normals.yaml", "polyhedrons:\n  - points: []\n"),
                  {"polyhedrons[0].normals", "missing field 'normals'", ""});
  expectLoadError(
      writeFile("scalar_normals.yaml", "polyhedrons:\n  - points: []\n    normals: 5\n"),
      {"line 3, polyhedrons[0].normals", "expected a sequence, got a scalar", "5"});
  expectLoadError(writeFile("no_list.yaml", "polyhedrons: {a: 1}\n"),
                  {"polyhedrons", "expected a sequence, got a mapping", "{a: 1}"});
  expectLoadError(writeFile("none.yaml", "polyhedrons: []\n"), {"polyhedrons", "no polyhedra", ""});
  std::string text = authorsCube();
  text.replace(text.find("{x: 0.0, y: 3.0, z: 0.0}"), 24, "{x: 0.0, z: 3.0}");
  expectLoadError(writeFile("no_y.yaml", text),
                  {"polyhedrons[0].normals[2].y", "missing field 'y'", ""});
  text = authorsCube();
  text.replace(text.find("{x: 0.5, y: 0.0, z: 0.5}"), 24, "[0.5, 0.0, 0.5]");
  expectLoadError(writeFile("point_list.yaml", text),
                  {"line 7, polyhedrons[0].points[3]", "expected a mapping, got a sequence",
                   "[0.5, 0.0, 0.5]"});
}

TEST(AuthorsCorridor, BadNumbersNameFieldAndValue) {
  for (const auto& [bad, message] : {std::pair<std::string, std::string>{"abc", "not a number"},
                                     {"1.5.2", "not a number"},
                                     {".nan", "not a finite number"},
                                     {".inf", "not a finite number"},
                                     {"-.inf", "not a finite number"},
                                     {"nan", "not a finite number"},
                                     {"1e999", "not a finite number"},
                                     {"[1]", "expected a number, got a sequence"}}) {
    std::string text = authorsCube();
    text.replace(text.find("{x: 0.0, y: 3.0, z: 0.0}"), 24, "{x: 0.0, y: " + bad + ", z: 0.0}");
    expectLoadError(writeFile("bad_number.yaml", text),
                    {"line 13, polyhedrons[0].normals[2].y", message, bad});
  }
  std::string text = authorsCube();
  text.replace(text.find("{x: 0.5, y: 0.5, z: 1.0}"), 24, "{x: 0.5, y: 0.5, z: NaN}");
  expectLoadError(writeFile("bad_point.yaml", text),
                  {"polyhedrons[0].points[4].z", "not a finite number", "NaN"});
}

TEST(AuthorsCorridor, CountMismatchAndZeroNormal) {
  expectLoadError(writeFile("mismatch.yaml", authorsCube("      - {x: 0.5, y: 0.5, z: 0.5}\n")),
                  {"line 3, polyhedrons[0]", "7 points but 6 normals", ""});
  std::string text = authorsCube();
  text.replace(text.find("{x: 0.0, y: 3.0, z: 0.0}"), 24, "{x: 0.0, y: -0.0, z: 0.0}");
  expectLoadError(writeFile("zero.yaml", text),
                  {"line 13, polyhedrons[0].normals[2]", "zero normal", "0, 0, 0"});
}

TEST(AuthorsCorridor, EmptyFlatAndUnboundedPolyhedraNameTheirIndex) {
  // Second polyhedron: the cube plus x >= 2 (point (2, 0, 0), normal -x): empty.
  const std::string cube = authorsCube();
  const std::string second = cube.substr(cube.find("  - points:"));
  std::string empty_second = second;
  empty_second.replace(empty_second.find("    normals:"), 0, "      - {x: 2.0, y: 0.0, z: 0.0}\n");
  empty_second += "      - {x: -1.0, y: 0.0, z: 0.0}\n";
  expectLoadError(writeFile("empty_poly.yaml", cube + empty_second),
                  {"polyhedrons[1]", "invalid polyhedron (7 faces): empty: faces ", ""});
  // Flat: the top face moved down to z = 0.
  std::string flat = cube;
  flat.replace(flat.find("{x: 0.5, y: 0.5, z: 1.0}"), 24, "{x: 0.5, y: 0.5, z: 0.0}");
  expectLoadError(writeFile("flat_poly.yaml", cube.substr(0, cube.find("  - points:")) +
                                                  flat.substr(flat.find("  - points:")) + second),
                  {"line 3, polyhedrons[0]", "flat: faces ", ""});
  // Unbounded: the floor face removed.
  std::string open = cube;
  open.erase(open.find("      - {x: 0.5, y: 0.5, z: 0.0}\n"), 33);
  open.erase(open.find("      - {x: 0.0, y: 0.0, z: -1.0}\n"), 34);
  expectLoadError(writeFile("open_poly.yaml", open),
                  {"polyhedrons[0]", "unbounded: extends without limit along -z", ""});
}

TEST(CmpccCorridor, RoundTripsThroughTheWriter) {
  cmpcc::ChordBoxShape shape;
  shape.edge_chamfer = 0.1;
  const auto corridor = cmpcc::corridorAroundPath(
      {{0.0, 0.0, 1.0}, {1.0, 0.3, 1.1}, {2.0, 1.0, 1.3}, {2.2, 2.0, 1.0}}, shape);
  const std::string path = scratchPath("round_trip.yaml");
  cmpcc::io::saveCorridor(path, corridor, "three boxes \"quoted\"");
  cmpcc::io::CorridorLoadReport report;
  const auto loaded = loadCorridor(path, {}, &report);
  EXPECT_EQ(report.format, cmpcc::io::CorridorFormat::cmpcc_yaml);
  ASSERT_EQ(loaded.size(), corridor.size());
  for (std::size_t i = 0; i < corridor.size(); ++i) {
    ASSERT_EQ(loaded.polyhedron(i).faceCount(), corridor.polyhedron(i).faceCount());
    // 17 digits round-trip each number; renormalising a unit vector moves it by <= 1 ulp.
    EXPECT_LE(
        (loaded.polyhedron(i).normals() - corridor.polyhedron(i).normals()).cwiseAbs().maxCoeff(),
        4e-16);
    EXPECT_LE(
        (loaded.polyhedron(i).offsets() - corridor.polyhedron(i).offsets()).cwiseAbs().maxCoeff(),
        1e-14);
  }
  // Writing the loaded corridor again gives the same text: the format is a fixed point.
  std::ostringstream first;
  std::ostringstream second;
  cmpcc::io::writeCorridor(first, loaded);
  cmpcc::io::writeCorridor(second, loadCorridor(writeFile("round_trip_2.yaml", first.str())));
  EXPECT_EQ(first.str(), second.str());
}

TEST(CmpccCorridor, BadInputNamesFieldAndValue) {
  const std::string head = "format: cmpcc-corridor\nversion: 1\npolyhedra:\n";
  const std::string cube =
      "  - faces:\n      - [1, 0, 0, 1]\n      - [-1, 0, 0, 0]\n      - [0, 1, 0, 1]\n"
      "      - [0, -1, 0, 0]\n      - [0, 0, 1, 1]\n      - [0, 0, -1, 0]\n";
  EXPECT_EQ(loadCorridor(writeFile("good.yaml", head + cube)).size(), 1u);
  expectLoadError(writeFile("v2.yaml", "format: cmpcc-corridor\nversion: 2\npolyhedra: []\n"),
                  {"line 2, version", "unsupported version", "2"});
  expectLoadError(writeFile("noversion.yaml", "format: cmpcc-corridor\npolyhedra: []\n"),
                  {"version", "missing field 'version'", ""});
  expectLoadError(writeFile("nopoly.yaml", "format: cmpcc-corridor\nversion: 1\n"),
                  {"polyhedra", "missing field 'polyhedra'", ""});
  std::string three = cube;
  three.replace(three.find("[0, 1, 0, 1]"), 12, "[0, 1, 1]");
  expectLoadError(writeFile("three.yaml", head + cube + three),
                  {"line 14, polyhedra[1].faces[2]", "expected 4 numbers", "[0, 1, 1]"});
  std::string inf = cube;
  inf.replace(inf.find("[0, 0, 1, 1]"), 12, "[0, 0, 1, .Inf]");
  expectLoadError(writeFile("inf.yaml", head + inf),
                  {"polyhedra[0].faces[4][3]", "not a finite number", ".Inf"});
  std::string zero = cube;
  zero.replace(zero.find("[0, 0, 1, 1]"), 12, "[0, 0, 0, 1]");
  expectLoadError(writeFile("zero_face.yaml", head + zero),
                  {"polyhedra[0].faces[4]", "zero normal", "0, 0, 0"});
  std::string flat = cube;
  flat.replace(flat.find("[0, 0, 1, 1]"), 12, "[0, 0, 1, 0]");
  expectLoadError(writeFile("flat_face.yaml", head + flat), {"polyhedra[0]", "flat", ""});
  expectLoadError(writeFile("faces_map.yaml", head + "  - faces: {a: 1}\n"),
                  {"polyhedra[0].faces", "expected a sequence, got a mapping", "{a: 1}"});
}

}  // namespace
