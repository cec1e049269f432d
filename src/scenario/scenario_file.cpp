#include "cmpcc/scenario/scenario_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cmpcc/io/corridor_file.hpp"
#include "cmpcc/io/load_error.hpp"
#include "cmpcc/io/number_text.hpp"
#include "cmpcc/io/trajectory_file.hpp"
#include "cmpcc/io/world_file.hpp"
#include "cmpcc/sim/disturbance_fields.hpp"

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

  /// As fail(), with the node's line ("line 7, planner.dt").
  [[noreturn]] void failAt(const YAML::Node& node, const std::string& field,
                           const std::string& message, const std::string& value = {}) const {
    const YAML::Mark mark = node.Mark();
    const std::string where =
        mark.line >= 0 ? "line " + std::to_string(mark.line + 1) + ", " + field : field;
    throw LoadError(file_, where, message, value);
  }

  bool boolean(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) failAt(node, field, "expected true or false", text(node));
    const std::string& value = node.Scalar();
    if (value == "true") return true;
    if (value == "false") return false;
    failAt(node, field, "expected true or false", value);
  }

  /// Every key of the mapping `node` must be one of `allowed` (a misspelt field is an error).
  void checkKeys(const YAML::Node& node, const std::string& prefix,
                 const std::vector<std::string>& allowed) const {
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        failAt(entry.first, prefix.empty() ? key : prefix + "." + key, "unknown field", key);
      }
    }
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

// Reads the fields a table describes from the mapping `node` (at `path`) into `spec`: a field
// the file leaves out keeps the struct's default unless the table requires it, a value outside
// its range fails at its line, and a key neither in the table nor in `other_keys` is an error.
template <class Spec>
void readFields(const Reader& reader, const YAML::Node& node, const std::string& path,
                const SettingFields<Spec>& fields, Spec& spec,
                std::vector<std::string> other_keys = {}) {
  reader.requireMap(node, path);
  for (const SettingField<Spec>& field : fields) other_keys.push_back(field.description.key);
  reader.checkKeys(node, path, other_keys);
  for (const SettingField<Spec>& field : fields) {
    const SettingDescription& setting = field.description;
    const std::string name = path + "." + setting.key;
    const YAML::Node value = node[setting.key];
    if (!value.IsDefined() || value.IsNull()) {
      if (setting.required) {
        reader.fail(name,
                    setting.kind == SettingKind::vector3 ? "missing [x, y, z]" : "missing number");
      }
      continue;
    }
    double values[3] = {0.0, 0.0, 0.0};
    if (setting.kind == SettingKind::vector3) {
      const Eigen::Vector3d vector = reader.vector(value, name);
      for (int axis = 0; axis < 3; ++axis) values[axis] = vector(axis);
    } else if (setting.kind == SettingKind::flag) {
      values[0] = reader.boolean(value, name) ? 1.0 : 0.0;
    } else {
      values[0] = reader.number(value, name);
    }
    const std::string problem =
        settingValueProblem("", setting, values, settingValueCount(setting.kind));
    // settingValueProblem's message starts with the name given it (here none) and ": ".
    if (!problem.empty()) reader.failAt(value, name, problem.substr(2), Reader::text(value));
    writeSettingField(field, spec, values);
  }
}

sim::Region readRegion(const Reader& reader, const YAML::Node& node, const std::string& field) {
  sim::Region region;
  if (node["box"].IsDefined()) {
    region.shape = sim::RegionShape::box;
    readFields(reader, node["box"], field + ".box", sim::boxRegionFields(), region);
  } else if (node["cylinder"].IsDefined()) {
    region.shape = sim::RegionShape::cylinder;
    readFields(reader, node["cylinder"], field + ".cylinder", sim::cylinderRegionFields(), region);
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

sim::FlightFaults readFaults(const Reader& reader, const YAML::Node& node) {
  sim::FlightFaults faults;
  if (!node.IsDefined() || node.IsNull()) return faults;
  readFields(reader, node, "faults", sim::flightFaultFields(), faults, {"odometry"});
  const YAML::Node odometry = node["odometry"];
  if (odometry.IsDefined() && !odometry.IsNull() && !odometry.IsSequence()) {
    reader.fail("faults.odometry", "expected a list", Reader::text(odometry));
  }
  for (std::size_t i = 0; odometry.IsDefined() && i < odometry.size(); ++i) {
    const std::string field = "faults.odometry[" + std::to_string(i) + "]";
    sim::OdometryFault fault;
    readFields(reader, odometry[i], field, sim::odometryFaultFields(), fault, {"kind"});
    const std::string kind = reader.string(odometry[i]["kind"], field + ".kind");
    try {
      fault.kind = sim::odometryFaultKindFrom(kind);
    } catch (const std::invalid_argument&) {
      reader.fail(field + ".kind", "must be nan, inf, dropout or frozen", kind);
    }
    faults.odometry.push_back(fault);
  }
  return faults;
}

// A seed: decimal digits, read exactly up to 2^64 - 1; or a number such as 1e3 that is an
// integer below 2^53 (where a double holds every integer, so the cast is exact and defined).
std::uint64_t readSeed(const Reader& reader, const YAML::Node& node) {
  const std::string field = "disturbances.seed";
  const double seed = reader.number(node, field);
  const std::string& text = node.Scalar();
  if (text.find_first_not_of("0123456789") == std::string::npos) {
    errno = 0;
    const unsigned long long exact = std::strtoull(text.c_str(), nullptr, 10);
    if (errno == ERANGE) reader.fail(field, "must be an integer in [0, 2^64)", text);
    return exact;
  }
  constexpr double kExactIntegers = 9007199254740992.0;  // 2^53
  if (!(seed >= 0.0 && seed < kExactIntegers && seed == std::floor(seed))) {
    reader.fail(field, "must be a non-negative integer (below 2^53 unless written in digits)",
                text);
  }
  return static_cast<std::uint64_t>(seed);
}

sim::DisturbanceSpec readDisturbances(const Reader& reader, const YAML::Node& node) {
  sim::DisturbanceSpec spec;
  if (!node.IsDefined() || node.IsNull()) return spec;
  readFields(reader, node, "disturbances", sim::disturbanceSpecFields(), spec,
             {"seed", "impulses", "fans", "gusts", "mismatch"});
  if (node["seed"].IsDefined()) spec.seed = readSeed(reader, node["seed"]);
  // Each entry of the list `key` read by `read` into a new element of `list`.
  const auto readList = [&](const char* key, auto& list, const auto& read) {
    const YAML::Node entries = node[key];
    const std::string field = std::string("disturbances.") + key;
    if (!entries.IsDefined() || entries.IsNull()) return;
    if (!entries.IsSequence()) reader.fail(field, "expected a list", Reader::text(entries));
    for (std::size_t i = 0; i < entries.size(); ++i) {
      list.emplace_back();
      read(entries[i], field + "[" + std::to_string(i) + "]", list.back());
    }
  };
  readList("impulses", spec.impulses,
           [&](const YAML::Node& entry, const std::string& field, sim::ImpulseDisturbance& hit) {
             readFields(reader, entry, field, sim::impulseFields(), hit);
           });
  readList("fans", spec.fans,
           [&](const YAML::Node& entry, const std::string& field, sim::FanDisturbance& fan) {
             readFields(reader, entry, field, sim::fanFields(), fan, {"box", "cylinder"});
             fan.region = readRegion(reader, entry, field);
           });
  readList("gusts", spec.gusts,
           [&](const YAML::Node& entry, const std::string& field, sim::GustDisturbance& gust) {
             readFields(reader, entry, field, sim::gustFields(), gust);
           });
  if (node["mismatch"].IsDefined()) {
    readFields(reader, node["mismatch"], "disturbances.mismatch", sim::mismatchFields(),
               spec.mismatch);
  }
  try {
    spec.validate();
  } catch (const std::invalid_argument& error) {
    reader.fail("disturbances", error.what());
  }
  return spec;
}

DirectionDistribution readDirection(const Reader& reader, const YAML::Node& node,
                                    const std::string& field) {
  const std::string value = reader.string(node, field);
  if (value == "horizontal") return DirectionDistribution::horizontal;
  if (value == "sphere") return DirectionDistribution::sphere;
  reader.failAt(node, field, "expected horizontal or sphere", value);
}

// A range is [min, max], one number (fixed) or `off`.
DrawRange readRange(const Reader& reader, const YAML::Node& node, const std::string& field) {
  DrawRange range;
  if (node.IsScalar() && node.Scalar() == "off") {
    range.enabled = false;
    return range;
  }
  if (node.IsScalar()) {
    range.min = range.max = reader.number(node, field);
    return range;
  }
  if (!node.IsSequence() || node.size() != 2) {
    reader.failAt(node, field, "expected [min, max], a number or off", Reader::text(node));
  }
  range.min = reader.number(node[0], field + "[0]");
  range.max = reader.number(node[1], field + "[1]");
  return range;
}

MonteCarloSettings readMonteCarlo(const Reader& reader, const YAML::Node& node) {
  MonteCarloSettings settings;
  if (!node.IsDefined() || node.IsNull()) return settings;
  reader.requireMap(node, "montecarlo");
  std::vector<std::string> allowed = {"hit_duration", "hit_direction", "wind_direction",
                                      "gust_correlation_time", "scenario_disturbances"};
  for (const DrawRangeField& field : monteCarloRangeFields()) {
    allowed.emplace_back(field.description.key);
  }
  reader.checkKeys(node, "montecarlo", allowed);
  for (const DrawRangeField& field : monteCarloRangeFields()) {
    const char* key = field.description.key;
    if (node[key].IsDefined()) {
      settings.*field.range = readRange(reader, node[key], std::string("montecarlo.") + key);
    }
  }
  settings.hit_duration =
      reader.number(node, "hit_duration", "montecarlo.hit_duration", settings.hit_duration);
  settings.gust_correlation_time =
      reader.number(node, "gust_correlation_time", "montecarlo.gust_correlation_time",
                    settings.gust_correlation_time);
  if (node["hit_direction"].IsDefined()) {
    settings.hit_direction =
        readDirection(reader, node["hit_direction"], "montecarlo.hit_direction");
  }
  if (node["wind_direction"].IsDefined()) {
    settings.wind_direction =
        readDirection(reader, node["wind_direction"], "montecarlo.wind_direction");
  }
  if (node["scenario_disturbances"].IsDefined()) {
    settings.keep_scenario_disturbances =
        reader.boolean(node["scenario_disturbances"], "montecarlo.scenario_disturbances");
  }
  try {
    settings.validate();
  } catch (const std::invalid_argument& error) {
    reader.fail("montecarlo", error.what());
  }
  return settings;
}

planning::TaughtPath readPath(const Reader& reader, const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) reader.fail("path", "missing (a world needs a path)");
  reader.requireMap(node, "path");
  reader.checkKeys(node, "path", {"waypoints", "closed"});
  planning::TaughtPath path;
  const YAML::Node waypoints = node["waypoints"];
  if (!waypoints.IsDefined() || waypoints.IsNull()) reader.fail("path.waypoints", "missing");
  if (!waypoints.IsSequence()) {
    reader.failAt(waypoints, "path.waypoints", "expected a list of [x, y, z]",
                  Reader::text(waypoints));
  }
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    path.waypoints.push_back(
        reader.vector(waypoints[i], "path.waypoints[" + std::to_string(i) + "]"));
  }
  if (path.waypoints.size() < 2) {
    reader.failAt(waypoints, "path.waypoints", "needs at least 2 waypoints",
                  std::to_string(path.waypoints.size()));
  }
  if (node["closed"].IsDefined()) path.closed = reader.boolean(node["closed"], "path.closed");
  return path;
}

planning::PlannerSettings readPlanner(const Reader& reader, const YAML::Node& node) {
  planning::PlannerSettings settings;
  if (!node.IsDefined() || node.IsNull()) return settings;
  reader.requireMap(node, "planner");
  reader.checkKeys(node, "planner",
                   {"vehicle_radius", "corridor", "max_half_size", "min_overlap", "max_speed",
                    "max_acceleration", "dt", "time_profile", "face_handovers"});
  // The numeric fields by their PlannerSettings table (the same keys): a value out of its range
  // fails at its line with the field and the value.
  for (const SettingField<planning::PlannerSettings>& entry : planning::plannerSettingFields()) {
    const SettingDescription& setting = entry.description;
    if (setting.kind != SettingKind::real || !node[setting.key].IsDefined()) continue;
    const std::string field = std::string("planner.") + setting.key;
    const double value = reader.number(node[setting.key], field);
    if (!settingValueAllowed(setting, value)) {
      reader.failAt(node[setting.key], field,
                    io::shortestNumberText(value) + " is not in " + settingRuleText(setting) +
                        " (`cmpcc settings --planner`)",
                    node[setting.key].Scalar());
    }
    settings.*entry.real = value;
  }
  if (node["corridor"].IsDefined()) {
    const std::string kind = reader.string(node["corridor"], "planner.corridor");
    if (kind == "box") {
      settings.corridor_kind = planning::CorridorKind::box;
    } else if (kind == "polyhedron") {
      settings.corridor_kind = planning::CorridorKind::polyhedron;
    } else {
      reader.failAt(node["corridor"], "planner.corridor", "expected box or polyhedron", kind);
    }
  }
  if (node["time_profile"].IsDefined()) {
    settings.separate_time_profile = reader.boolean(node["time_profile"], "planner.time_profile");
  }
  if (node["face_handovers"].IsDefined()) {
    settings.face_handovers = reader.boolean(node["face_handovers"], "planner.face_handovers");
  }
  try {
    settings.validate();
  } catch (const std::invalid_argument& error) {
    reader.fail("planner", error.what());
  }
  return settings;
}

ScenarioFileContents readScenario(const std::string& text, const std::string& path,
                                  const std::string& base_directory) {
  const Reader reader(path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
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

  reader.checkKeys(
      root, "",
      {"format", "version", "name", "description", "reference", "corridor", "world", "path",
       "planner", "laps", "jerk_limit", "disturbances", "montecarlo", "faults"});

  const std::filesystem::path base(base_directory);
  const auto resolve = [&](const std::string& field) {
    const std::filesystem::path file(reader.string(root[field], field));
    return (file.is_absolute() ? file : base / file).string();
  };
  ScenarioFileContents contents;
  contents.name = root["name"].IsDefined() ? reader.string(root["name"], "name")
                                           : std::filesystem::path(path).stem().string();
  contents.description =
      root["description"].IsDefined() ? reader.string(root["description"], "description") : "";
  const bool has_files = root["reference"].IsDefined() || root["corridor"].IsDefined();
  const bool has_world = root["world"].IsDefined() || root["path"].IsDefined();
  if (has_files && has_world) {
    reader.fail("world", "give either reference + corridor or world + path, not both");
  }
  if (has_world) {
    const YAML::Node node = root["world"];
    if (!node.IsDefined() || node.IsNull()) reader.fail("world", "missing (a path needs a world)");
    // A file name, or the world's fields inline.
    if (node.IsMap()) {
      contents.world = io::parseInlineWorld(text, path, "world", base_directory);
    } else {
      const std::string file = resolve("world");
      if (!std::ifstream(file, std::ios::binary)) {
        reader.failAt(node, "world", "cannot open the world file " + file, node.Scalar());
      }
      contents.world = io::loadWorld(file);
    }
    contents.path = readPath(reader, root["path"]);
    contents.planner = readPlanner(reader, root["planner"]);
  } else {
    if (root["planner"].IsDefined()) {
      reader.fail("planner", "planner settings need a world and a path");
    }
    if (!root["reference"].IsDefined()) {
      reader.fail("reference", "missing: give reference + corridor files, or world + path");
    }
    contents.reference = io::loadTrajectory(resolve("reference"));
    contents.corridor = io::loadCorridor(resolve("corridor"));
  }
  contents.disturbances = readDisturbances(reader, root["disturbances"]);
  contents.montecarlo = readMonteCarlo(reader, root["montecarlo"]);
  contents.faults = readFaults(reader, root["faults"]);
  contents.laps = reader.number(root, "laps", "laps", 1.0);
  if (!(contents.laps > 0.0)) reader.fail("laps", "must be > 0", std::to_string(contents.laps));
  contents.jerk_limit = reader.number(root, "jerk_limit", "jerk_limit", 0.0);
  if (!(std::isfinite(contents.jerk_limit) && contents.jerk_limit >= 0.0)) {
    reader.fail("jerk_limit", "must be a finite number >= 0 (0: the default)",
                root["jerk_limit"].Scalar());
  }
  return contents;
}

}  // namespace

ScenarioFileContents parseScenarioFile(const std::string& text, const std::string& path,
                                       const std::string& base_directory) {
  try {
    return readScenario(text, path, base_directory);
  } catch (const YAML::Exception& error) {
    // Structural surprises yaml-cpp reports itself (e.g. a key that is a mapping).
    throw LoadError(path, "line " + std::to_string(error.mark.line + 1),
                    "unexpected structure: " + error.msg);
  }
}

namespace {

std::string quoted(const std::string& text) {
  YAML::Emitter out;
  out << YAML::DoubleQuoted << text;
  return out.c_str();
}

}  // namespace

std::string worldScenarioYaml(const std::string& name, const std::string& description,
                              const planning::World& world, const planning::TaughtPath& path,
                              const planning::PlannerSettings& planner) {
  std::string out = "format: cmpcc-scenario\nversion: 1\n";
  out += "name: " + quoted(name) + "\n";
  if (!description.empty()) out += "description: " + quoted(description) + "\n";
  out += "planner:\n";
  out += "  vehicle_radius: " + io::shortestNumberText(planner.vehicle_radius) + "\n";
  out += std::string("  corridor: ") +
         (planner.corridor_kind == planning::CorridorKind::box ? "box" : "polyhedron") + "\n";
  out += "  max_half_size: " + io::shortestNumberText(planner.max_half_size) + "\n";
  out += "  min_overlap: " + io::shortestNumberText(planner.min_overlap) + "\n";
  out += "  max_speed: " + io::shortestNumberText(planner.max_speed) + "\n";
  out += "  max_acceleration: " + io::shortestNumberText(planner.max_acceleration) + "\n";
  out += "  dt: " + io::shortestNumberText(planner.dt) + "\n";
  out +=
      std::string("  time_profile: ") + (planner.separate_time_profile ? "true" : "false") + "\n";
  // Written only when set, so that the files of overlapping corridors stay as they were.
  if (planner.face_handovers) out += "  face_handovers: true\n";
  out += "path:\n";
  out += std::string("  closed: ") + (path.closed ? "true" : "false") + "\n";
  out += "  waypoints:\n";
  for (const Eigen::Vector3d& p : path.waypoints) {
    out += "    - [" + io::shortestNumberText(p.x()) + ", " + io::shortestNumberText(p.y()) + ", " +
           io::shortestNumberText(p.z()) + "]\n";
  }
  out += "world:\n" + io::worldYaml(world, "  ");
  return out;
}

}  // namespace cmpcc::scenario
