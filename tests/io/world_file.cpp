// World files (cmpcc-world YAML) and ASCII point clouds (PCD, PLY, XYZ): a good file of each,
// and bad files whose errors name the file, the field or line, and the value.

#include "cmpcc/io/world_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "cmpcc/io/load_error.hpp"

namespace {

using cmpcc::io::LoadError;
using cmpcc::io::loadPointCloud;
using cmpcc::io::loadWorld;

// One folder per test: ctest runs the tests of this file in parallel processes.
std::filesystem::path folder() {
  const auto dir = std::filesystem::path(CMPCC_BINARY_DIR) / "test-scratch" / "world_file" /
                   ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(dir);
  return dir;
}

std::string write(const std::string& name, const std::string& text) {
  const auto path = folder() / name;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

// The error a load gives, or "" when it loads.
template <typename Load>
std::string errorOf(Load load) {
  try {
    load();
  } catch (const LoadError& error) {
    return error.what();
  }
  return "";
}

const char* kPcd =
    "# .PCD v0.7 - Point Cloud Data file format\n"
    "VERSION 0.7\n"
    "FIELDS x y z intensity\n"
    "SIZE 4 4 4 4\n"
    "TYPE F F F F\n"
    "COUNT 1 1 1 1\n"
    "WIDTH 3\n"
    "HEIGHT 1\n"
    "VIEWPOINT 0 0 0 1 0 0 0\n"
    "POINTS 3\n"
    "DATA ascii\n"
    "1 2 3 0.5\n"
    "nan nan nan 0\n"
    "4.5 -5 6e-1 1\n";

const char* kPly =
    "ply\n"
    "format ascii 1.0\n"
    "comment two points and a face\n"
    "element vertex 2\n"
    "property float x\n"
    "property float y\n"
    "property float z\n"
    "property uchar red\n"
    "element face 1\n"
    "property list uchar int vertex_indices\n"
    "end_header\n"
    "7 8 9 255\n"
    "-1 -2 -3 0\n"
    "3 0 1 1\n";

const char* kXyz =
    "# x y z r g b\n"
    "10 11 12 255 0 0\r\n"
    "\n"
    "13,14,15\n";

TEST(WorldFile, LoadsBoundsBoxesCylindersAndPointClouds) {
  write("clouds/map.pcd", kPcd);
  write("clouds/mesh.PLY", kPly);
  write("extra.xyz", kXyz);
  const std::string world =
      write("world.yaml",
            "format: cmpcc-world\n"
            "version: 1\n"
            "description: two walls, a pillar and a scan\n"
            "bounds: {min: [-5, -4, 0], max: [5, 4, 3]}\n"
            "boxes:\n"
            "  - {center: [1, 2, 1.5], size: [2, 0.5, 3]}\n"
            "  - {center: [0, 0, 1], size: [1, 2, 2], yaw: 1.5707963267948966}\n"
            "  - center: [0, 0, 1]\n"
            "    size: [1, 1, 1]\n"
            "    rotation: [0.7071, 0.7071, 0, 0]   # 90 deg about x\n"
            "cylinders:\n"
            "  - {center: [3, -1], radius: 0.25}\n"
            "  - {center: [-3, 1], radius: 0.5, z: [0.5, 2]}\n"
            "point_clouds:\n"
            "  - file: clouds/map.pcd\n"
            "  - file: clouds/mesh.PLY\n"
            "  - file: extra.xyz\n");
  const cmpcc::planning::World w = loadWorld(world);
  EXPECT_EQ(w.bounds_min, Eigen::Vector3d(-5, -4, 0));
  EXPECT_EQ(w.bounds_max, Eigen::Vector3d(5, 4, 3));
  ASSERT_EQ(w.boxes.size(), 3u);
  EXPECT_EQ(w.boxes[0].center, Eigen::Vector3d(1, 2, 1.5));
  EXPECT_EQ(w.boxes[0].half_extent, Eigen::Vector3d(1, 0.25, 1.5));  // size / 2, exact
  EXPECT_EQ(w.boxes[0].rotation, Eigen::Matrix3d::Identity());
  // Yaw pi/2: the box's x axis along world y. cos(pi/2) in double is 6e-17.
  EXPECT_LT((w.boxes[1].rotation.col(0) - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  EXPECT_LT((w.boxes[1].rotation.col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  // The 4-digit quaternion is normalised: a rotation to rounding, its y axis along world z.
  const Eigen::Matrix3d& r = w.boxes[2].rotation;
  EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  EXPECT_LT((r.col(1) - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  ASSERT_EQ(w.cylinders.size(), 2u);
  EXPECT_EQ(w.cylinders[0].center, Eigen::Vector2d(3, -1));
  EXPECT_EQ(w.cylinders[0].radius, 0.25);
  EXPECT_EQ(w.cylinders[0].z_min, 0.0);  // floor and ceiling by default
  EXPECT_EQ(w.cylinders[0].z_max, 3.0);
  EXPECT_EQ(w.cylinders[1].z_min, 0.5);
  EXPECT_EQ(w.cylinders[1].z_max, 2.0);
  // PCD (the NaN point skipped), then PLY (the face row not read), then XYZ, in file order.
  ASSERT_EQ(w.points.size(), 6u);
  EXPECT_EQ(w.points[0], Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(w.points[1], Eigen::Vector3d(4.5, -5, 0.6));
  EXPECT_EQ(w.points[2], Eigen::Vector3d(7, 8, 9));
  EXPECT_EQ(w.points[3], Eigen::Vector3d(-1, -2, -3));
  EXPECT_EQ(w.points[4], Eigen::Vector3d(10, 11, 12));
  EXPECT_EQ(w.points[5], Eigen::Vector3d(13, 14, 15));
}

TEST(WorldFile, TheShippedExampleLoads) {
  const auto w = loadWorld(std::string(CMPCC_SOURCE_DIR) + "/examples/world_hall.yaml");
  EXPECT_EQ(w.boxes.size(), 3u);
  EXPECT_EQ(w.cylinders.size(), 2u);
  EXPECT_EQ(w.cylinders[1].z_max, 2.2);
  ASSERT_EQ(w.points.size(), 81u);  // the shelf: 9 x 9 points on x = 6.5
  for (const Eigen::Vector3d& point : w.points) EXPECT_EQ(point.x(), 6.5);
  EXPECT_EQ(w.points.back(), Eigen::Vector3d(6.5, -2, 2));
}

TEST(WorldFile, AWorldNeedsOnlyItsBounds) {
  const std::string world = write(
      "w.yaml", "format: cmpcc-world\nversion: 1\nbounds: {min: [0, 0, 0], max: [1, 1, 1]}\n");
  const auto w = loadWorld(world);
  EXPECT_TRUE(w.boxes.empty());
  EXPECT_TRUE(w.cylinders.empty());
  EXPECT_TRUE(w.points.empty());
}

TEST(WorldFile, BadWorldsNameTheFileTheFieldAndTheValue) {
  const std::string head =
      "format: cmpcc-world\nversion: 1\nbounds: {min: [0, 0, 0], max: [4, 4, 2]}\n";
  struct Case {
    std::string body;
    std::string error;  // after "<file>: "
  };
  const Case cases[] = {
      {"", "the file is empty"},
      {"format: cmpcc-corridor\nversion: 1\n",
       "line 1, format: not a world file (expected 'cmpcc-world') (value: 'cmpcc-corridor')"},
      {"format: cmpcc-world\nversion: 2\nbounds: {min: [0, 0, 0], max: [1, 1, 1]}\n",
       "line 2, version: unsupported version (this reader knows 1) (value: '2')"},
      {"format: cmpcc-world\nversion: 1\n", "line 1, bounds: missing field 'bounds'"},
      {"format: cmpcc-world\nversion: 1\nbounds: {min: [0, 0, 0], max: [4, 4, 0]}\n",
       "line 3, bounds.max[2]: must be greater than bounds.min[2] (0) (value: '0')"},
      {"format: cmpcc-world\nversion: 1\nbounds: {min: [0, 0], max: [4, 4, 2]}\n",
       "line 3, bounds.min: expected 3 numbers [x, y, z], got 2 (value: '[0, 0]')"},
      {head + "boxs: []\n", "line 4, boxs: unknown field (value: 'boxs')"},
      {head + "boxes:\n  - {center: [1, 1, 1], size: [1, 1, 1]}\n  - {center: [1, 1, 1], size: [1, "
              "1, 0]}\n",
       "line 6, boxes[1].size[2]: must be positive (value: '0')"},
      {head + "boxes:\n  - {center: [1, abc, 1], size: [1, 1, 1]}\n",
       "line 5, boxes[0].center[1]: not a number (value: 'abc')"},
      {head + "boxes:\n  - {center: [1, 1, 1], size: [1, 1, .inf]}\n",
       "line 5, boxes[0].size[2]: not a finite number (value: '.inf')"},
      {head +
           "boxes:\n  - {center: [1, 1, 1], size: [1, 1, 1], yaw: 0.1, rotation: [1, 0, 0, 0]}\n",
       "line 5, boxes[0].rotation: give either yaw or rotation, not both"},
      {head + "boxes:\n  - {center: [1, 1, 1], size: [1, 1, 1], rotation: [1, 1, 0, 0]}\n",
       "line 5, boxes[0].rotation: not a unit quaternion [w, x, y, z] (norm 1.4142135623730951) "
       "(value: '1, 1, 0, 0')"},
      {head + "boxes:\n  - {center: [1, 1, 1], size: [1, 1, 1], pitch: 0.1}\n",
       "line 5, boxes[0].pitch: unknown field (value: 'pitch')"},
      {head + "boxes:\n  - {center: [1, 1, 1]}\n", "line 5, boxes[0].size: missing field 'size'"},
      {head + "cylinders:\n  - {center: [1, 1], radius: -0.5}\n",
       "line 5, cylinders[0].radius: must be positive (value: '-0.5')"},
      {head + "cylinders:\n  - {center: [1, 1, 1], radius: 0.5}\n",
       "line 5, cylinders[0].center: expected 2 numbers [x, y], got 3 (value: '[1, 1, 1]')"},
      {head + "cylinders:\n  - {center: [1, 1], radius: 0.5, z: [2, 1]}\n",
       "line 5, cylinders[0].z: z_min must be below z_max (value: '2, 1')"},
      {head + "cylinders: 3\n",
       "line 4, cylinders: expected a sequence, got a scalar (value: '3')"},
      {head + "point_clouds:\n  - {path: a.pcd}\n",
       "line 5, point_clouds[0].path: unknown field (value: 'path')"},
      {head + "unmapped:\n  - {velocity: [1, 0, 0]}\n",
       "line 5, unmapped[0]: give exactly one of box, cylinder, sphere (value: '0 given')"},
      {head + "unmapped:\n  - sphere: {center: [1, 1, 1], radius: 0.5}\n    cylinder: {center: "
              "[1, 1], radius: 0.5}\n",
       "line 5, unmapped[0]: give exactly one of box, cylinder, sphere (value: '2 given')"},
      {head + "unmapped:\n  - sphere: {center: [1, 1, 1], radius: 0}\n",
       "line 5, unmapped[0].sphere.radius: must be positive (value: '0')"},
      {head + "unmapped:\n  - sphere: {center: [1, 1], radius: 1}\n",
       "line 5, unmapped[0].sphere.center: expected 3 numbers [x, y, z], got 2 "
       "(value: '[1, 1]')"},
      {head + "unmapped:\n  - box: {center: [1, 1, 1], size: [1, -1, 1]}\n",
       "line 5, unmapped[0].box.size[1]: must be positive (value: '-1')"},
      {head + "unmapped:\n  - sphere: {center: [1, 1, 1], radius: 1}\n    velocity: [1, x, 0]\n",
       "line 6, unmapped[0].velocity[1]: not a number (value: 'x')"},
      {head + "unmapped:\n  - sphere: {center: [1, 1, 1], radius: 1}\n    velocity: [1, 0, 0]\n"
              "    waypoints: [{t: 0, offset: [0, 0, 0]}]\n",
       "line 7, unmapped[0].waypoints: give either velocity or waypoints, not both"},
      {head + "unmapped:\n  - sphere: {center: [1, 1, 1], radius: 1}\n    waypoints: [{t: 1, "
              "offset: [0, 0, 0]}, {t: 1, offset: [1, 0, 0]}]\n",
       "line 6, unmapped[0].waypoints[1].t: must be greater than the previous waypoint's t (1) "
       "(value: '1')"},
      {head + "unmapped:\n  - sphere: {center: [1, 1, 1], radius: 1}\n    waypoints: []\n",
       "line 6, unmapped[0].waypoints: empty (value: '[]')"},
      {head + "unmapped:\n  - sphere: {center: [1, 1, 1], radius: 1}\n    speed: 3\n",
       "line 6, unmapped[0].speed: unknown field (value: 'speed')"},
  };
  for (const Case& c : cases) {
    const std::string path = write("bad.yaml", c.body);
    EXPECT_EQ(errorOf([&] { loadWorld(path); }), path + ": " + c.error) << c.body;
  }
  EXPECT_EQ(errorOf([&] { loadWorld((folder() / "none.yaml").string()); }),
            (folder() / "none.yaml").string() + ": cannot open the file (no such file)");
}

TEST(WorldFile, PointCloudErrorsNameTheWorldOrTheCloudFile) {
  const std::string head =
      "format: cmpcc-world\nversion: 1\nbounds: {min: [0, 0, 0], max: [4, 4, 2]}\n";
  // A missing cloud: the world file's field, the path as written.
  const std::string missing =
      write("missing.yaml", head + "point_clouds:\n  - file: scans/gone.pcd\n");
  EXPECT_EQ(errorOf([&] { loadWorld(missing); }),
            missing + ": line 5, point_clouds[0].file: cannot open the point cloud file " +
                (folder() / "scans/gone.pcd").string() + " (value: 'scans/gone.pcd')");
  // An error inside the cloud: the cloud file, its line and column.
  std::string text = kPcd;
  text.replace(text.find("4.5 -5"), 3, "4.x");
  const std::string cloud = write("bad.pcd", text);
  const std::string world = write("world.yaml", head + "point_clouds:\n  - file: bad.pcd\n");
  EXPECT_EQ(errorOf([&] { loadWorld(world); }),
            cloud + ": line 14, column x: not a number (value: '4.x')");
}

TEST(WorldFile, BadPointCloudsNameTheLineAndTheValue) {
  struct Case {
    std::string name;
    std::string text;
    std::string error;  // after "<file>: "
  };
  std::string pcd = kPcd;
  const auto swap = [](std::string text, const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  const Case cases[] = {
      {"a.las", "1 2 3\n",
       "unknown point cloud format (the extension must be .pcd, .ply, .xyz or .txt) (value: "
       "'.las')"},
      {"b.pcd", swap(pcd, "DATA ascii", "DATA binary"),
       "line 11: only 'DATA ascii' PCD files are supported (value: 'DATA binary')"},
      {"c.pcd", swap(pcd, "FIELDS x y z intensity", "FIELDS x y w intensity"),
       "line 3: FIELDS has no 'z' (value: 'x y w intensity')"},
      {"c2.pcd", swap(pcd, "COUNT 1 1 1 1", "COUNT 1 1 1"),
       "header: COUNT has 3 entries, FIELDS 4"},
      // A zero count gave z the column one past the row's end (a fuzzer finding).
      {"c3.pcd", swap(pcd, "COUNT 1 1 1 1", "COUNT 1 1 0 1"),
       "line 6: COUNT: every field has at least 1 element (value: '0')"},
      // Counts are capped so that WIDTH x HEIGHT cannot overflow.
      {"c4.pcd", swap(pcd, "WIDTH 3", "WIDTH 4000000000"),
       "line 7: WIDTH: more than 1e9 is not supported (value: '4000000000')"},
      {"d.pcd", swap(pcd, "POINTS 3", "POINTS 4"),
       "data: the header says 4 points, the file has 3 (value: '3')"},
      {"e.pcd", swap(pcd, "POINTS 3", "POINTS 2"),
       "line 14: more rows than the header's 2 points (value: '4.5 -5 6e-1 1')"},
      {"f.pcd", swap(pcd, "1 2 3 0.5", "1 2 3"),
       "line 12: ragged row: 3 values, the header has 4 (value: '1 2 3')"},
      {"g.pcd", swap(pcd, "1 2 3 0.5", "1 inf 3 0.5"),
       "line 12, column y: not a finite number (value: 'inf')"},
      {"h.pcd", swap(pcd, "WIDTH 3", "WIDHT 3"),
       "line 7: not a PCD header line (value: 'WIDHT 3')"},
      {"i.pcd", "", "the file is empty"},
      {"j.ply", swap(kPly, "format ascii 1.0", "format binary_little_endian 1.0"),
       "line 2: only 'format ascii 1.0' PLY files are supported (value: 'format "
       "binary_little_endian 1.0')"},
      {"k.ply", swap(kPly, "property float z\n", ""), "line 4: element vertex has no property 'z'"},
      {"l.ply", swap(kPly, "-1 -2 -3 0", "-1 -2 -3"),
       "line 13: ragged vertex row: 3 values, the header has 4 (value: '-1 -2 -3')"},
      // The face element and its row removed: the file ends after 2 vertex rows.
      {"m.ply",
       swap(swap(swap(kPly, "element vertex 2", "element vertex 5"),
                 "element face 1\nproperty list uchar int vertex_indices\n", ""),
            "3 0 1 1\n", ""),
       "data: element vertex says 5 rows, the file has 2 (value: '2')"},
      {"n.ply", swap(kPly, "ply\n", "PLY\n"),
       "line 1: not a PLY file (expected 'ply') (value: 'PLY')"},
      {"o.xyz", "1 2 3\n4 5\n", "line 2: expected x y z (3 numbers or more), got 2 (value: '4 5')"},
      {"p.xyz", "1 2 3\n4 nan 6\n", "line 2, column y: not a finite number (value: 'nan')"},
      {"q.txt", "1 2 3\n4 5 six\n", "line 2, column z: not a number (value: 'six')"},
  };
  for (const Case& c : cases) {
    const std::string path = write(c.name, c.text);
    EXPECT_EQ(errorOf([&] { loadPointCloud(path); }), path + ": " + c.error) << c.name;
  }
}

// Inputs the fuzz targets found (fuzz/corpus/point_cloud_*): errors or clouds, never a crash.
TEST(WorldFile, FuzzFindingsInPointCloudsAreHandled) {
  // A PCD header line of white space other than spaces and tabs (here a vertical tab) read the
  // first word of an empty line (undefined behaviour); it is a blank line.
  EXPECT_EQ(errorOf([] { cmpcc::io::parsePointCloud("\v\n", "vt.pcd"); }),
            "vt.pcd: header: no 'DATA ascii' line: not a PCD file");
  std::string pcd = kPcd;
  pcd.insert(pcd.find("FIELDS"), "\v\f\r\n");
  EXPECT_EQ(cmpcc::io::parsePointCloud(pcd, "vt.pcd").size(), 2u);
  // COUNT 0 for z put z one column past the end of a 10-value row: the read of the missing
  // value crashed.
  EXPECT_EQ(errorOf([] {
              cmpcc::io::parsePointCloud(
                  "VERSION 0.7\nFIELDS normal x y z\nCOUNT 8 1 1 0\nWIDTH 1\nDATA ascii\n"
                  "0 0 1 1 0 0 0 4 5 6\n",
                  "count.pcd");
            }),
            "count.pcd: line 3: COUNT: every field has at least 1 element (value: '0')");
}

}  // namespace
