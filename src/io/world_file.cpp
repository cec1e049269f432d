#include "cmpcc/io/world_file.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/io/load_error.hpp"
#include "cmpcc/io/text_file.hpp"
#include "cmpcc/io/yaml_reader.hpp"

namespace cmpcc::io {

namespace {

double readPositive(const YamlField& field) {
  const double value = field.number();
  if (!(value > 0.0)) field.fail("must be positive");
  return value;
}

planning::OrientedBox readBox(const YamlField& field) {
  field.requireMap();
  field.checkKeys({"center", "size", "yaw", "rotation"});
  planning::OrientedBox box;
  box.center = field.require("center").vector3();
  const YamlField size = field.require("size");
  size.numbers(3, "[sx, sy, sz]");
  for (std::size_t i = 0; i < 3; ++i) {
    box.half_extent(static_cast<Eigen::Index>(i)) = 0.5 * readPositive(size[i]);
  }
  const YamlField yaw = field["yaw"];
  const YamlField rotation = field["rotation"];
  if (yaw.node().IsDefined() && rotation.node().IsDefined()) {
    rotation.fail("give either yaw or rotation, not both", "");
  }
  if (yaw.node().IsDefined()) {
    box.rotation = Eigen::AngleAxisd(yaw.number(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  if (rotation.node().IsDefined()) {
    const Eigen::VectorXd q = rotation.numbers(4, "[w, x, y, z] (a unit quaternion)");
    const double norm = q.norm();
    // Hand-written quaternions carry 4-5 digits: accept them and normalise.
    if (std::abs(norm - 1.0) > 1e-3) {
      rotation.fail("not a unit quaternion [w, x, y, z] (norm " + shortestNumberText(norm) + ")",
                    shortestNumberText(q(0)) + ", " + shortestNumberText(q(1)) + ", " +
                        shortestNumberText(q(2)) + ", " + shortestNumberText(q(3)));
    }
    box.rotation = Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized().toRotationMatrix();
  }
  return box;
}

planning::Cylinder readCylinder(const YamlField& field, const planning::World& world) {
  field.requireMap();
  field.checkKeys({"center", "radius", "z"});
  planning::Cylinder cylinder;
  cylinder.center = field.require("center").numbers(2, "[x, y]");
  cylinder.radius = readPositive(field.require("radius"));
  cylinder.z_min = world.bounds_min.z();
  cylinder.z_max = world.bounds_max.z();
  if (const YamlField z = field["z"]; z.node().IsDefined()) {
    const Eigen::VectorXd range = z.numbers(2, "[z_min, z_max]");
    if (!(range(0) < range(1))) {
      z.fail("z_min must be below z_max",
             shortestNumberText(range(0)) + ", " + shortestNumberText(range(1)));
    }
    cylinder.z_min = range(0);
    cylinder.z_max = range(1);
  }
  return cylinder;
}

// An entry of `unmapped`: one shape (box, cylinder or sphere, in the fields of boxes and
// cylinders) and at most one motion (velocity, or waypoints of offsets at increasing times).
planning::UnmappedObstacle readUnmapped(const YamlField& field, const planning::World& world) {
  field.requireMap();
  field.checkKeys({"box", "cylinder", "sphere", "velocity", "waypoints"});
  planning::UnmappedObstacle obstacle;
  int shapes = 0;
  if (const YamlField box = field["box"]; box.node().IsDefined()) {
    obstacle.shape = planning::UnmappedObstacle::Shape::box;
    obstacle.box = readBox(box);
    ++shapes;
  }
  if (const YamlField cylinder = field["cylinder"]; cylinder.node().IsDefined()) {
    obstacle.shape = planning::UnmappedObstacle::Shape::cylinder;
    obstacle.cylinder = readCylinder(cylinder, world);
    ++shapes;
  }
  if (const YamlField sphere = field["sphere"]; sphere.node().IsDefined()) {
    sphere.requireMap();
    sphere.checkKeys({"center", "radius"});
    obstacle.shape = planning::UnmappedObstacle::Shape::sphere;
    obstacle.sphere.center = sphere.require("center").vector3();
    obstacle.sphere.radius = readPositive(sphere.require("radius"));
    ++shapes;
  }
  if (shapes != 1) {
    field.fail("give exactly one of box, cylinder, sphere", std::to_string(shapes) + " given");
  }
  const YamlField velocity = field["velocity"];
  const YamlField waypoints = field["waypoints"];
  if (velocity.node().IsDefined() && waypoints.node().IsDefined()) {
    waypoints.fail("give either velocity or waypoints, not both", "");
  }
  if (velocity.node().IsDefined()) {
    obstacle.motion.kind = planning::ObstacleMotion::Kind::constant_velocity;
    obstacle.motion.velocity = velocity.numbers(3, "[vx, vy, vz] (m/s)");
  }
  if (waypoints.node().IsDefined()) {
    waypoints.requireSequence();
    if (waypoints.size() == 0) waypoints.fail("empty", "[]");
    obstacle.motion.kind = planning::ObstacleMotion::Kind::waypoints;
    for (std::size_t i = 0; i < waypoints.size(); ++i) {
      const YamlField entry = waypoints[i];
      entry.requireMap();
      entry.checkKeys({"t", "offset"});
      const YamlField t = entry.require("t");
      const double time = t.number();
      if (!obstacle.motion.times.empty() && !(time > obstacle.motion.times.back())) {
        t.fail("must be greater than the previous waypoint's t (" +
               shortestNumberText(obstacle.motion.times.back()) + ")");
      }
      obstacle.motion.times.push_back(time);
      obstacle.motion.offsets.push_back(entry.require("offset").numbers(3, "[dx, dy, dz] (m)"));
    }
  }
  return obstacle;
}

// ---- point clouds ------------------------------------------------------------------------

std::string lowerCase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

std::vector<std::string> splitFields(const std::string& line, bool commas) {
  std::vector<std::string> fields;
  std::string field;
  for (char c : line) {
    if (std::isspace(static_cast<unsigned char>(c)) || (commas && c == ',')) {
      if (!field.empty()) fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  if (!field.empty()) fields.push_back(field);
  return fields;
}

class LineReader {
 public:
  LineReader(const std::string& text, const std::string& path) : path_(path), in_(text) {}
  // Next line without its line end; false at the end of the file.
  bool next(std::string& line) {
    if (!std::getline(in_, line)) return false;
    ++number_;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }
  std::string where() const { return "line " + std::to_string(number_); }
  std::string where(const std::string& column) const { return where() + ", column " + column; }
  int number() const { return number_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::istringstream in_;
  int number_ = 0;
};

bool blank(const std::string& line) { return line.find_first_not_of(" \t") == std::string::npos; }

// A coordinate: a finite number, or NaN when `nan_skips` (then `skip` is set).
double readCoordinate(const LineReader& reader, const std::string& text, const std::string& column,
                      bool nan_skips, bool& skip) {
  double value = 0.0;
  switch (parseNumber(text, value, {false, nan_skips})) {
    case NumberParse::ok:
      break;
    case NumberParse::not_a_number:
      throw LoadError(reader.path(), reader.where(column), "not a number", text);
    case NumberParse::not_finite:
      throw LoadError(reader.path(), reader.where(column), "not a finite number", text);
  }
  if (std::isnan(value)) {
    skip = true;
    return 0.0;
  }
  return value;
}

// Counts are capped at a billion: a text file cannot hold more rows than that in practice, and
// the cap keeps the products and sums of counts (WIDTH x HEIGHT, PLY rows, PCD columns) in range.
constexpr long kMaxCount = 1000000000;

long readCount(const LineReader& reader, const std::string& text, const std::string& what) {
  std::int64_t value = 0;
  if (!parseInteger(text, value) || value < 0) {
    throw LoadError(reader.path(), reader.where(), what + ": expected a non-negative integer",
                    text);
  }
  if (value > kMaxCount) {
    throw LoadError(reader.path(), reader.where(), what + ": more than 1e9 is not supported", text);
  }
  return static_cast<long>(value);
}

std::vector<Eigen::Vector3d> loadXyz(const std::string& text, const std::string& path) {
  LineReader reader(text, path);
  std::vector<Eigen::Vector3d> points;
  std::string line;
  static const char* kColumns[] = {"x", "y", "z"};
  while (reader.next(line)) {
    const auto start = line.find_first_not_of(" \t");
    if (start == std::string::npos || line[start] == '#') continue;
    const std::vector<std::string> fields = splitFields(line, true);
    if (fields.size() < 3) {
      throw LoadError(path, reader.where(),
                      "expected x y z (3 numbers or more), got " + std::to_string(fields.size()),
                      line);
    }
    Eigen::Vector3d point;
    bool skip = false;
    for (int i = 0; i < 3; ++i) {
      point(i) =
          readCoordinate(reader, fields[static_cast<std::size_t>(i)], kColumns[i], false, skip);
    }
    points.push_back(point);
  }
  if (reader.number() == 0) throw LoadError(path, "", "the file is empty");
  return points;
}

std::vector<Eigen::Vector3d> loadPcd(const std::string& text, const std::string& path) {
  LineReader reader(text, path);
  std::string line;
  std::vector<std::string> fields;
  std::vector<long> counts;
  long points_declared = -1;
  long width = -1;
  long height = 1;
  bool data = false;
  int fields_line = 0;
  while (!data && reader.next(line)) {
    // Blank by splitFields' notion of space (any isspace byte, e.g. a vertical tab), not only
    // spaces and tabs: a line of other white space has no key.
    const std::vector<std::string> tokens = splitFields(line, false);
    if (tokens.empty() || tokens[0].front() == '#') continue;
    const auto start = line.find_first_not_of(" \t");
    const std::string key = tokens[0];
    const std::vector<std::string> values(tokens.begin() + 1, tokens.end());
    if (key == "VERSION" || key == "SIZE" || key == "TYPE" || key == "VIEWPOINT") {
      continue;
    } else if (key == "FIELDS") {
      fields = values;
      fields_line = reader.number();
    } else if (key == "COUNT") {
      counts.clear();
      for (const std::string& value : values) {
        // A field of 0 elements has no column: x, y or z there would index past the row.
        const long count = readCount(reader, value, "COUNT");
        if (count < 1) {
          throw LoadError(path, reader.where(), "COUNT: every field has at least 1 element", value);
        }
        counts.push_back(count);
      }
    } else if (key == "WIDTH" && values.size() == 1) {
      width = readCount(reader, values[0], "WIDTH");
    } else if (key == "HEIGHT" && values.size() == 1) {
      height = readCount(reader, values[0], "HEIGHT");
    } else if (key == "POINTS" && values.size() == 1) {
      points_declared = readCount(reader, values[0], "POINTS");
    } else if (key == "DATA") {
      if (values.size() != 1 || values[0] != "ascii") {
        throw LoadError(path, reader.where(), "only 'DATA ascii' PCD files are supported",
                        line.substr(start));
      }
      data = true;
    } else {
      throw LoadError(path, reader.where(), "not a PCD header line", line.substr(start));
    }
  }
  if (reader.number() == 0) throw LoadError(path, "", "the file is empty");
  if (!data) throw LoadError(path, "header", "no 'DATA ascii' line: not a PCD file");
  if (fields.empty()) throw LoadError(path, "header", "no FIELDS line");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (counts.size() != fields.size()) {
    throw LoadError(path, "header",
                    "COUNT has " + std::to_string(counts.size()) + " entries, FIELDS " +
                        std::to_string(fields.size()));
  }
  // Column of x, y, z among the values of a row.
  long columns = 0;
  long column_of[3] = {-1, -1, -1};
  static const char* kAxes[] = {"x", "y", "z"};
  for (std::size_t f = 0; f < fields.size(); ++f) {
    for (int axis = 0; axis < 3; ++axis) {
      if (fields[f] == kAxes[axis]) column_of[axis] = columns;
    }
    columns += counts[f];
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (column_of[axis] < 0) {
      std::string list;
      for (const std::string& field : fields) list += (list.empty() ? "" : " ") + field;
      throw LoadError(path, "line " + std::to_string(fields_line),
                      std::string("FIELDS has no '") + kAxes[axis] + "'", list);
    }
  }
  const long expected = points_declared >= 0 ? points_declared : width * height;
  if (expected < 0) throw LoadError(path, "header", "neither POINTS nor WIDTH given");
  std::vector<Eigen::Vector3d> points;
  long rows = 0;
  while (reader.next(line)) {
    if (blank(line)) continue;
    const std::vector<std::string> values = splitFields(line, false);
    if (rows == expected) {
      throw LoadError(path, reader.where(),
                      "more rows than the header's " + std::to_string(expected) + " points", line);
    }
    if (static_cast<long>(values.size()) != columns) {
      throw LoadError(path, reader.where(),
                      "ragged row: " + std::to_string(values.size()) + " values, the header has " +
                          std::to_string(columns),
                      line);
    }
    ++rows;
    Eigen::Vector3d point;
    bool skip = false;
    for (int axis = 0; axis < 3; ++axis) {
      point(axis) = readCoordinate(reader, values[static_cast<std::size_t>(column_of[axis])],
                                   kAxes[axis], true, skip);
    }
    if (!skip) points.push_back(point);
  }
  if (rows != expected) {
    throw LoadError(path, "data",
                    "the header says " + std::to_string(expected) + " points, the file has " +
                        std::to_string(rows),
                    std::to_string(rows));
  }
  return points;
}

std::vector<Eigen::Vector3d> loadPly(const std::string& text, const std::string& path) {
  LineReader reader(text, path);
  std::string line;
  if (!reader.next(line)) throw LoadError(path, "", "the file is empty");
  if (line != "ply") throw LoadError(path, reader.where(), "not a PLY file (expected 'ply')", line);
  struct Element {
    std::string name;
    long count = 0;
    std::vector<std::string> properties;
    bool has_list = false;
    int line = 0;
  };
  std::vector<Element> elements;
  bool ascii = false;
  bool header_done = false;
  while (!header_done && reader.next(line)) {
    const std::vector<std::string> tokens = splitFields(line, false);
    if (tokens.empty()) continue;
    const std::string& key = tokens[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (tokens.size() != 3 || tokens[1] != "ascii") {
        throw LoadError(path, reader.where(), "only 'format ascii 1.0' PLY files are supported",
                        line);
      }
      ascii = true;
    } else if (key == "element" && tokens.size() == 3) {
      elements.push_back(
          {tokens[1], readCount(reader, tokens[2], "element count"), {}, false, reader.number()});
    } else if (key == "property" && !elements.empty() && tokens.size() >= 3) {
      if (tokens[1] == "list") {
        elements.back().has_list = true;
      }
      elements.back().properties.push_back(tokens.back());
    } else if (key == "end_header") {
      header_done = true;
    } else {
      throw LoadError(path, reader.where(), "not a PLY header line", line);
    }
  }
  if (!header_done) throw LoadError(path, "header", "no 'end_header' line");
  if (!ascii) throw LoadError(path, "header", "no 'format ascii 1.0' line");
  const auto vertex = std::find_if(elements.begin(), elements.end(),
                                   [](const Element& e) { return e.name == "vertex"; });
  if (vertex == elements.end()) throw LoadError(path, "header", "no 'element vertex'");
  if (vertex->has_list) {
    throw LoadError(path, "line " + std::to_string(vertex->line),
                    "list properties in the vertex element are not supported");
  }
  static const char* kAxes[] = {"x", "y", "z"};
  std::size_t column_of[3] = {0, 0, 0};
  for (int axis = 0; axis < 3; ++axis) {
    const auto found = std::find(vertex->properties.begin(), vertex->properties.end(), kAxes[axis]);
    if (found == vertex->properties.end()) {
      throw LoadError(path, "line " + std::to_string(vertex->line),
                      std::string("element vertex has no property '") + kAxes[axis] + "'");
    }
    column_of[axis] = static_cast<std::size_t>(found - vertex->properties.begin());
  }
  // Rows of the elements before the vertex element, then the vertex rows.
  long skip_rows = 0;
  for (auto e = elements.begin(); e != vertex; ++e) skip_rows += e->count;
  std::vector<Eigen::Vector3d> points;
  long rows = 0;
  while (rows < vertex->count && reader.next(line)) {
    if (blank(line)) continue;
    if (skip_rows > 0) {
      --skip_rows;
      continue;
    }
    const std::vector<std::string> values = splitFields(line, false);
    if (values.size() != vertex->properties.size()) {
      throw LoadError(path, reader.where(),
                      "ragged vertex row: " + std::to_string(values.size()) +
                          " values, the header has " + std::to_string(vertex->properties.size()),
                      line);
    }
    ++rows;
    Eigen::Vector3d point;
    bool skip = false;
    for (int axis = 0; axis < 3; ++axis) {
      point(axis) = readCoordinate(reader, values[column_of[axis]], kAxes[axis], true, skip);
    }
    if (!skip) points.push_back(point);
  }
  if (rows != vertex->count) {
    throw LoadError(path, "data",
                    "element vertex says " + std::to_string(vertex->count) +
                        " rows, the file has " + std::to_string(rows),
                    std::to_string(rows));
  }
  return points;
}

}  // namespace

std::vector<Eigen::Vector3d> parsePointCloud(const std::string& text,
                                             const std::string& source_name) {
  const std::string extension = lowerCase(std::filesystem::path(source_name).extension().string());
  if (extension == ".pcd") return loadPcd(text, source_name);
  if (extension == ".ply") return loadPly(text, source_name);
  if (extension == ".xyz" || extension == ".txt") return loadXyz(text, source_name);
  throw LoadError(source_name, "",
                  "unknown point cloud format (the extension must be .pcd, .ply, .xyz or .txt)",
                  extension);
}

std::vector<Eigen::Vector3d> loadPointCloud(const std::string& path) {
  // The format first: a file of an unknown kind is not read at all.
  const std::string extension = lowerCase(std::filesystem::path(path).extension().string());
  if (extension != ".pcd" && extension != ".ply" && extension != ".xyz" && extension != ".txt") {
    return parsePointCloud({}, path);
  }
  return parsePointCloud(readTextFile(path), path);
}

namespace {

// The body of a world (bounds, boxes, cylinders, points, point clouds) from the mapping `root`
// (a world file's document, or a scenario's `world:`); point cloud files are relative to `base`.
planning::World readWorld(const std::filesystem::path& base, const YamlField& root,
                          std::vector<std::string> allowed) {
  allowed.insert(allowed.end(), {"description", "bounds", "boxes", "cylinders", "points",
                                 "point_clouds", "unmapped"});
  root.checkKeys(allowed);
  planning::World world;
  const YamlField bounds = root.require("bounds");
  bounds.requireMap();
  bounds.checkKeys({"min", "max"});
  world.bounds_min = bounds.require("min").vector3();
  const YamlField max = bounds.require("max");
  world.bounds_max = max.vector3();
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const auto i = static_cast<Eigen::Index>(axis);
    if (!(world.bounds_max(i) > world.bounds_min(i))) {
      max[axis].fail("must be greater than " + bounds.path() + ".min[" + std::to_string(axis) +
                     "] (" + shortestNumberText(world.bounds_min(i)) + ")");
    }
  }

  if (const YamlField boxes = root["boxes"]; boxes.present()) {
    boxes.requireSequence();
    for (std::size_t i = 0; i < boxes.size(); ++i) world.boxes.push_back(readBox(boxes[i]));
  }
  if (const YamlField cylinders = root["cylinders"]; cylinders.present()) {
    cylinders.requireSequence();
    for (std::size_t i = 0; i < cylinders.size(); ++i) {
      world.cylinders.push_back(readCylinder(cylinders[i], world));
    }
  }
  if (const YamlField unmapped = root["unmapped"]; unmapped.present()) {
    unmapped.requireSequence();
    for (std::size_t i = 0; i < unmapped.size(); ++i) {
      world.unmapped.push_back(readUnmapped(unmapped[i], world));
    }
  }
  if (const YamlField points = root["points"]; points.present()) {
    points.requireSequence();
    world.points.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) world.points.push_back(points[i].vector3());
  }
  if (const YamlField clouds = root["point_clouds"]; clouds.present()) {
    clouds.requireSequence();
    for (std::size_t i = 0; i < clouds.size(); ++i) {
      const YamlField cloud = clouds[i];
      cloud.requireMap();
      cloud.checkKeys({"file"});
      const YamlField file = cloud.require("file");
      if (!file.isScalar() || file.node().Scalar().empty()) {
        file.fail("expected a file name", file.isScalar() ? file.text() : "not a scalar");
      }
      const std::filesystem::path written(file.node().Scalar());
      const std::string resolved = (written.is_absolute() ? written : base / written).string();
      if (!std::ifstream(resolved, std::ios::binary)) {
        file.fail("cannot open the point cloud file " + resolved);
      }
      const std::vector<Eigen::Vector3d> points = loadPointCloud(resolved);
      world.points.insert(world.points.end(), points.begin(), points.end());
    }
  }
  return world;
}

std::string numberList(std::initializer_list<double> values) {
  std::string text = "[";
  for (const double value : values) {
    if (text.size() > 1) text += ", ";
    text += shortestNumberText(value);
  }
  return text + "]";
}

// A box as a flow mapping: centre, size and its yaw (a turn about z) or else a unit quaternion.
std::string boxText(const planning::OrientedBox& box) {
  const Eigen::Vector3d size = 2.0 * box.half_extent;
  std::string entry = "{center: " + numberList({box.center.x(), box.center.y(), box.center.z()}) +
                      ", size: " + numberList({size.x(), size.y(), size.z()});
  const Eigen::Matrix3d& r = box.rotation;
  if (r != Eigen::Matrix3d::Identity()) {
    const bool about_z =
        r(2, 2) == 1.0 && r(0, 2) == 0.0 && r(1, 2) == 0.0 && r(2, 0) == 0.0 && r(2, 1) == 0.0;
    if (about_z) {
      entry += ", yaw: " + shortestNumberText(std::atan2(r(1, 0), r(0, 0)));
    } else {
      const Eigen::Quaterniond q(r);
      entry += ", rotation: " + numberList({q.w(), q.x(), q.y(), q.z()});
    }
  }
  return entry + "}";
}

std::string cylinderText(const planning::Cylinder& cylinder) {
  return "{center: " + numberList({cylinder.center.x(), cylinder.center.y()}) +
         ", radius: " + shortestNumberText(cylinder.radius) +
         ", z: " + numberList({cylinder.z_min, cylinder.z_max}) + "}";
}

std::filesystem::path folderOf(const std::string& path) {
  return std::filesystem::path(path).parent_path();
}

}  // namespace

planning::World parseWorld(const std::string& text, const std::string& path,
                           const std::string& base_directory) {
  const YamlReader reader(text, path);
  return YamlReader::guard(path, [&] {
    const YamlField root = reader.root();
    root.requireMap("a mapping of keys");
    root.checkKeys({"format", "version", "description", "bounds", "boxes", "cylinders", "points",
                    "point_clouds", "unmapped"});
    const YamlField format = root.require("format");
    if (!format.isScalar() || format.node().Scalar() != "cmpcc-world") {
      format.fail("not a world file (expected 'cmpcc-world')",
                  format.isScalar() ? format.text() : "not a scalar");
    }
    const YamlField version = root.require("version");
    if (!version.isScalar() || version.node().Scalar() != "1") {
      version.fail("unsupported version (this reader knows 1)",
                   version.isScalar() ? version.text() : "not a scalar");
    }
    return readWorld(base_directory, root, {"format", "version"});
  });
}

planning::World loadWorld(const std::string& path) {
  return parseWorld(readTextFile(path), path, folderOf(path).string());
}

planning::World parseInlineWorld(const std::string& text, const std::string& path,
                                 const std::string& key, const std::string& base_directory) {
  const YamlReader reader(text, path);
  return YamlReader::guard(path, [&] {
    const YamlField root = reader.root();
    root.requireMap("a mapping of keys");
    const YamlField world = root.require(key);
    world.requireMap();
    return readWorld(base_directory, world, {});
  });
}

planning::World loadInlineWorld(const std::string& path, const std::string& key) {
  return parseInlineWorld(readTextFile(path), path, key, folderOf(path).string());
}

std::string worldYaml(const planning::World& world, const std::string& indent) {
  std::string out;
  const auto line = [&](const std::string& text) { out += indent + text + "\n"; };
  const Eigen::Vector3d& lo = world.bounds_min;
  const Eigen::Vector3d& hi = world.bounds_max;
  line("bounds: {min: " + numberList({lo.x(), lo.y(), lo.z()}) +
       ", max: " + numberList({hi.x(), hi.y(), hi.z()}) + "}");
  if (!world.boxes.empty()) {
    line("boxes:");
    for (const planning::OrientedBox& box : world.boxes) line("  - " + boxText(box));
  }
  if (!world.cylinders.empty()) {
    line("cylinders:");
    for (const planning::Cylinder& cylinder : world.cylinders) {
      line("  - " + cylinderText(cylinder));
    }
  }
  if (!world.unmapped.empty()) {
    line("unmapped:");
    for (const planning::UnmappedObstacle& obstacle : world.unmapped) {
      std::string entry;
      switch (obstacle.shape) {
        case planning::UnmappedObstacle::Shape::box:
          entry = "  - box: " + boxText(obstacle.box);
          break;
        case planning::UnmappedObstacle::Shape::cylinder:
          entry = "  - cylinder: " + cylinderText(obstacle.cylinder);
          break;
        case planning::UnmappedObstacle::Shape::sphere: {
          const Eigen::Vector3d& c = obstacle.sphere.center;
          entry = "  - sphere: {center: " + numberList({c.x(), c.y(), c.z()}) +
                  ", radius: " + shortestNumberText(obstacle.sphere.radius) + "}";
          break;
        }
      }
      line(entry);
      const planning::ObstacleMotion& motion = obstacle.motion;
      if (motion.kind == planning::ObstacleMotion::Kind::constant_velocity) {
        const Eigen::Vector3d& v = motion.velocity;
        line("    velocity: " + numberList({v.x(), v.y(), v.z()}));
      } else if (motion.kind == planning::ObstacleMotion::Kind::waypoints) {
        line("    waypoints:");
        for (std::size_t k = 0; k < motion.times.size(); ++k) {
          const Eigen::Vector3d& d = motion.offsets[k];
          line("      - {t: " + shortestNumberText(motion.times[k]) +
               ", offset: " + numberList({d.x(), d.y(), d.z()}) + "}");
        }
      }
    }
  }
  if (!world.points.empty()) {
    line("points:");
    for (const Eigen::Vector3d& point : world.points) {
      line("  - " + numberList({point.x(), point.y(), point.z()}));
    }
  }
  return out;
}

void saveWorld(const std::string& path, const planning::World& world,
               const std::string& description) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << "format: cmpcc-world\nversion: 1\n";
  if (!description.empty()) out << "description: " << YAML::Node(description) << "\n";
  out << worldYaml(world, "");
  out.flush();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace cmpcc::io
