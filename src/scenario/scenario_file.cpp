#include "cmpcc/scenario/scenario_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "cmpcc/io/corridor_file.hpp"
#include "cmpcc/io/load_error.hpp"
#include "cmpcc/io/trajectory_file.hpp"

namespace cmpcc::scenario {
namespace {

using io::LoadError;

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& message,
                         const std::string& value = {}) const {
    throw LoadError(file_, field, message, value);
  }

  static std::string text(const YAML::Node& node) {
    if (!node.IsDefined() || node.IsNull()) return "";
    if (node.IsScalar()) return node.Scalar();
    std::ostringstream out;
    out << node;
    return out.str();
  }

  double number(const YAML::Node& node, const std::string& field) const {
    if (!node.IsDefined() || node.IsNull()) fail(field, "missing number");
    if (!node.IsScalar()) fail(field, "expected a number", text(node));
    double value = 0.0;
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(field, "expected a number", node.Scalar());
    }
    if (!std::isfinite(value)) fail(field, "must be finite", node.Scalar());
    return value;
  }

  double number(const YAML::Node& parent, const std::string& key, const std::string& field,
                double fallback) const {
    const YAML::Node node = parent[key];
    if (!node.IsDefined() || node.IsNull()) return fallback;
    return number(node, field);
  }

  Eigen::Vector3d vector(const YAML::Node& node, const std::string& field) const {
    if (!node.IsDefined() || node.IsNull()) fail(field, "missing [x, y, z]");
    if (!node.IsSequence() || node.size() != 3) fail(field, "expected [x, y, z]", text(node));
    return {number(node[0], field + "[0]"), number(node[1], field + "[1]"),
            number(node[2], field + "[2]")};
  }

  std::string string(const YAML::Node& node, const std::string& field) const {
    if (!node.IsDefined() || node.IsNull()) fail(field, "missing");
    if (!node.IsScalar()) fail(field, "expected a string", text(node));
    return node.Scalar();
  }

  void requireMap(const YAML::Node& node, const std::string& field) const {
    if (!node.IsMap()) fail(field, "expected a mapping", text(node));
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

sim::Region readRegion(const Reader& reader, const YAML::Node& node, const std::string& field) {
  sim::Region region;
  if (node["box"].IsDefined()) {
    const YAML::Node box = node["box"];
    reader.requireMap(box, field + ".box");
    region.shape = sim::RegionShape::box;
    region.box_min = reader.vector(box["min"], field + ".box.min");
    region.box_max = reader.vector(box["max"], field + ".box.max");
  } else if (node["cylinder"].IsDefined()) {
    const YAML::Node cylinder = node["cylinder"];
    reader.requireMap(cylinder, field + ".cylinder");
    region.shape = sim::RegionShape::cylinder;
    region.axis_point = reader.vector(cylinder["point"], field + ".cylinder.point");
    region.axis_direction = reader.vector(cylinder["direction"], field + ".cylinder.direction");
    region.radius = reader.number(cylinder["radius"], field + ".cylinder.radius");
    region.length = reader.number(cylinder["length"], field + ".cylinder.length");
  } else {
    reader.fail(field, "a fan needs a region: 'box' or 'cylinder'");
  }
  try {
    region.validate();
  } catch (const std::invalid_argument& error) {
    reader.fail(field, error.what());
  }
  return region;
}

sim::DisturbanceSpec readDisturbances(const Reader& reader, const YAML::Node& node) {
  sim::DisturbanceSpec spec;
  if (!node.IsDefined() || node.IsNull()) return spec;
  reader.requireMap(node, "disturbances");
  if (node["seed"].IsDefined()) {
    const double seed = reader.number(node["seed"], "disturbances.seed");
    if (seed < 0 || seed != std::floor(seed)) {
      reader.fail("disturbances.seed", "must be a non-negative integer", node["seed"].Scalar());
    }
    spec.seed = static_cast<std::uint64_t>(seed);
  }
  if (node["constant_wind"].IsDefined()) {
    spec.constant_wind = reader.vector(node["constant_wind"], "disturbances.constant_wind");
  }
  const auto sequence = [&](const char* key) {
    const YAML::Node list = node[key];
    const std::string field = std::string("disturbances.") + key;
    if (list.IsDefined() && !list.IsNull() && !list.IsSequence()) {
      reader.fail(field, "expected a list", Reader::text(list));
    }
    return list;
  };
  const YAML::Node impulses = sequence("impulses");
  for (std::size_t i = 0; impulses.IsDefined() && i < impulses.size(); ++i) {
    const std::string field = "disturbances.impulses[" + std::to_string(i) + "]";
    reader.requireMap(impulses[i], field);
    sim::ImpulseDisturbance impulse;
    impulse.force = reader.vector(impulses[i]["force"], field + ".force");
    impulse.start_time = reader.number(impulses[i]["start"], field + ".start");
    impulse.duration = reader.number(impulses[i]["duration"], field + ".duration");
    spec.impulses.push_back(impulse);
  }
  const YAML::Node fans = sequence("fans");
  for (std::size_t i = 0; fans.IsDefined() && i < fans.size(); ++i) {
    const std::string field = "disturbances.fans[" + std::to_string(i) + "]";
    reader.requireMap(fans[i], field);
    sim::FanDisturbance fan;
    fan.region = readRegion(reader, fans[i], field);
    fan.wind = reader.vector(fans[i]["wind"], field + ".wind");
    spec.fans.push_back(fan);
  }
  const YAML::Node gusts = sequence("gusts");
  for (std::size_t i = 0; gusts.IsDefined() && i < gusts.size(); ++i) {
    const std::string field = "disturbances.gusts[" + std::to_string(i) + "]";
    reader.requireMap(gusts[i], field);
    sim::GustDisturbance gust;
    gust.intensity = reader.number(gusts[i]["intensity"], field + ".intensity");
    gust.correlation_time =
        reader.number(gusts[i], "correlation_time", field + ".correlation_time", 0.5);
    spec.gusts.push_back(gust);
  }
  if (node["mismatch"].IsDefined()) {
    const YAML::Node mismatch = node["mismatch"];
    reader.requireMap(mismatch, "disturbances.mismatch");
    spec.mismatch.mass_factor =
        reader.number(mismatch, "mass_factor", "disturbances.mismatch.mass_factor", 1.0);
    spec.mismatch.drag_factor =
        reader.number(mismatch, "drag_factor", "disturbances.mismatch.drag_factor", 1.0);
  }
  try {
    spec.validate();
  } catch (const std::invalid_argument& error) {
    reader.fail("disturbances", error.what());
  }
  return spec;
}

}  // namespace

Scenario loadScenario(const std::string& path) {
  const Reader reader(path);
  std::ifstream stream(path);
  if (!stream) throw LoadError(path, "", "cannot open file");
  YAML::Node root;
  try {
    root = YAML::Load(stream);
  } catch (const YAML::Exception& error) {
    throw LoadError(path, "line " + std::to_string(error.mark.line + 1), "not valid YAML",
                    error.msg);
  }
  if (!root.IsDefined() || root.IsNull()) throw LoadError(path, "", "empty file");
  reader.requireMap(root, "(top level)");
  const std::string format = reader.string(root["format"], "format");
  if (format != "cmpcc-scenario") {
    reader.fail("format", "expected 'cmpcc-scenario'", format);
  }
  const double version = reader.number(root["version"], "version");
  if (version != 1.0) reader.fail("version", "only version 1 is known", root["version"].Scalar());

  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  const auto resolve = [&](const std::string& field) {
    const std::filesystem::path file(reader.string(root[field], field));
    return (file.is_absolute() ? file : base / file).string();
  };
  Trajectory reference = io::loadTrajectory(resolve("reference"));
  Corridor corridor = io::loadCorridor(resolve("corridor"));
  Scenario scenario{root["name"].IsDefined() ? reader.string(root["name"], "name")
                                             : std::filesystem::path(path).stem().string(),
                    root["description"].IsDefined()
                        ? reader.string(root["description"], "description")
                        : std::string(),
                    std::move(reference),
                    std::move(corridor),
                    readDisturbances(reader, root["disturbances"]),
                    reader.number(root, "laps", "laps", 1.0)};
  if (!(scenario.laps > 0.0)) {
    reader.fail("laps", "must be > 0", std::to_string(scenario.laps));
  }
  scenario.jerk_limit = reader.number(root, "jerk_limit", "jerk_limit", 0.0);
  if (!(std::isfinite(scenario.jerk_limit) && scenario.jerk_limit >= 0.0)) {
    reader.fail("jerk_limit", "must be a finite number >= 0 (0: the default)",
                root["jerk_limit"].Scalar());
  }
  return scenario;
}

}  // namespace cmpcc::scenario
