#include "cmpcc/scenario/scenario_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/io/corridor_file.hpp"
#include "cmpcc/io/load_error.hpp"
#include "cmpcc/io/trajectory_file.hpp"
#include "cmpcc/io/world_file.hpp"
#include "cmpcc/io/yaml_reader.hpp"
#include "cmpcc/sim/disturbance_fields.hpp"
#include "cmpcc/sim/local_cloud_settings.hpp"
#include "cmpcc/sim/range_sensor_settings.hpp"

namespace cmpcc::scenario {
namespace {

using io::LoadError;
using io::YamlField;

// Reads the fields a table describes from the mapping `node` into `spec`: a field the file
// leaves out keeps the struct's default unless the table requires it, a value outside its range
// fails at its line, and a key neither in the table nor in `other_keys` is an error.
template <class Spec>
void readFields(const YamlField& node, const SettingFields<Spec>& fields, Spec& spec,
                std::vector<std::string> other_keys = {}) {
  node.requireMap();
  for (const SettingField<Spec>& field : fields) other_keys.push_back(field.description.key);
  node.checkKeys(other_keys);
  for (const SettingField<Spec>& field : fields) {
    const SettingDescription& setting = field.description;
    const YamlField value = node[setting.key];
    if (!value.present()) {
      if (setting.required) node.require(setting.key);
      continue;
    }
    double values[3] = {0.0, 0.0, 0.0};
    if (setting.kind == SettingKind::vector3) {
      const Eigen::Vector3d vector = value.vector3();
      for (int axis = 0; axis < 3; ++axis) values[axis] = vector(axis);
    } else if (setting.kind == SettingKind::flag) {
      values[0] = value.boolean() ? 1.0 : 0.0;
    } else {
      values[0] = value.number();
    }
    const std::string problem =
        settingValueProblem("", setting, values, settingValueCount(setting.kind));
    // settingValueProblem's message starts with the name given it (here none) and ": ".
    if (!problem.empty()) value.fail(problem.substr(2));
    writeSettingField(field, spec, values);
  }
}

sim::Region readRegion(const YamlField& node) {
  sim::Region region;
  if (node["box"].node().IsDefined()) {
    region.shape = sim::RegionShape::box;
    readFields(node["box"], sim::boxRegionFields(), region);
  } else if (node["cylinder"].node().IsDefined()) {
    region.shape = sim::RegionShape::cylinder;
    readFields(node["cylinder"], sim::cylinderRegionFields(), region);
  } else {
    node.fail("a fan needs a region: 'box' or 'cylinder'", "");
  }
  try {
    region.validate();
  } catch (const std::invalid_argument& error) {
    node.fail(error.what(), "");
  }
  return region;
}

// A list field that may be absent (then empty).
void requireListIfPresent(const YamlField& list) {
  if (list.present()) list.requireSequence("a list");
}

// An optional block read whole by its table, then checked by its own validate() (the rules
// between fields) at the block's line.
template <class Spec>
Spec readSpec(const YamlField& node, const SettingFields<Spec>& fields, Spec spec) {
  if (!node.present()) return spec;
  readFields(node, fields, spec);
  try {
    spec.validate();
  } catch (const std::invalid_argument& error) {
    node.fail(error.what(), "");
  }
  return spec;
}

sim::FlightFaults readFaults(const YamlField& node) {
  sim::FlightFaults faults;
  if (!node.present()) return faults;
  readFields(node, sim::flightFaultFields(), faults, {"odometry"});
  const YamlField odometry = node["odometry"];
  requireListIfPresent(odometry);
  for (std::size_t i = 0; i < odometry.size(); ++i) {
    const YamlField entry = odometry[i];
    sim::OdometryFault fault;
    readFields(entry, sim::odometryFaultFields(), fault, {"kind"});
    const YamlField kind = entry.require("kind");
    try {
      fault.kind = sim::odometryFaultKindFrom(kind.string());
    } catch (const std::invalid_argument&) {
      kind.fail("must be nan, inf, dropout or frozen");
    }
    faults.odometry.push_back(fault);
  }
  return faults;
}

// A seed: decimal digits, read exactly up to 2^64 - 1; or a number such as 1e3 that is an
// integer below 2^53 (where a double holds every integer, so the cast is exact and defined).
std::uint64_t readSeed(const YamlField& node) {
  const double seed = node.number();
  const std::string& text = node.node().Scalar();
  if (text.find_first_not_of("0123456789") == std::string::npos) {
    std::uint64_t exact = 0;
    if (!parseUnsigned(text, exact)) node.fail("must be an integer in [0, 2^64)");
    return exact;
  }
  constexpr double kExactIntegers = 9007199254740992.0;  // 2^53
  if (!(seed >= 0.0 && seed < kExactIntegers && seed == std::floor(seed))) {
    node.fail("must be a non-negative integer (below 2^53 unless written in digits)");
  }
  return static_cast<std::uint64_t>(seed);
}

sim::DisturbanceSpec readDisturbances(const YamlField& node) {
  sim::DisturbanceSpec spec;
  if (!node.present()) return spec;
  readFields(node, sim::disturbanceSpecFields(), spec,
             {"seed", "impulses", "fans", "gusts", "mismatch"});
  if (node["seed"].node().IsDefined()) spec.seed = readSeed(node["seed"]);
  // Each entry of the list `key` read by `read` into a new element of `list`.
  const auto readList = [&node](const char* key, auto& list, const auto& read) {
    const YamlField entries = node[key];
    requireListIfPresent(entries);
    for (std::size_t i = 0; i < entries.size(); ++i) {
      list.emplace_back();
      read(entries[i], list.back());
    }
  };
  readList("impulses", spec.impulses, [](const YamlField& entry, sim::ImpulseDisturbance& hit) {
    readFields(entry, sim::impulseFields(), hit);
  });
  readList("fans", spec.fans, [](const YamlField& entry, sim::FanDisturbance& fan) {
    readFields(entry, sim::fanFields(), fan, {"box", "cylinder"});
    fan.region = readRegion(entry);
  });
  readList("gusts", spec.gusts, [](const YamlField& entry, sim::GustDisturbance& gust) {
    readFields(entry, sim::gustFields(), gust);
  });
  if (node["mismatch"].node().IsDefined()) {
    readFields(node["mismatch"], sim::mismatchFields(), spec.mismatch);
  }
  try {
    spec.validate();
  } catch (const std::invalid_argument& error) {
    node.fail(error.what(), "");
  }
  return spec;
}

DirectionDistribution readDirection(const YamlField& node) {
  const std::string value = node.string();
  if (value == "horizontal") return DirectionDistribution::horizontal;
  if (value == "sphere") return DirectionDistribution::sphere;
  node.fail("expected horizontal or sphere");
}

// A range is [min, max], one number (fixed) or `off`.
DrawRange readRange(const YamlField& node) {
  DrawRange range;
  if (node.isScalar() && node.node().Scalar() == "off") {
    range.enabled = false;
    return range;
  }
  if (node.isScalar()) {
    range.min = range.max = node.number();
    return range;
  }
  if (!node.isSequence() || node.size() != 2) node.fail("expected [min, max], a number or off");
  range.min = node[std::size_t{0}].number();
  range.max = node[std::size_t{1}].number();
  return range;
}

MonteCarloSettings readMonteCarlo(const YamlField& node) {
  MonteCarloSettings settings;
  if (!node.present()) return settings;
  node.requireMap();
  std::vector<std::string> allowed = {"hit_duration", "hit_direction", "wind_direction",
                                      "gust_correlation_time", "scenario_disturbances"};
  for (const DrawRangeField& field : monteCarloRangeFields()) {
    allowed.emplace_back(field.description.key);
  }
  node.checkKeys(allowed);
  for (const DrawRangeField& field : monteCarloRangeFields()) {
    const char* key = field.description.key;
    if (node[key].node().IsDefined()) settings.*field.range = readRange(node[key]);
  }
  settings.hit_duration = node.number("hit_duration", settings.hit_duration);
  settings.gust_correlation_time =
      node.number("gust_correlation_time", settings.gust_correlation_time);
  if (node["hit_direction"].node().IsDefined()) {
    settings.hit_direction = readDirection(node["hit_direction"]);
  }
  if (node["wind_direction"].node().IsDefined()) {
    settings.wind_direction = readDirection(node["wind_direction"]);
  }
  if (node["scenario_disturbances"].node().IsDefined()) {
    settings.keep_scenario_disturbances = node["scenario_disturbances"].boolean();
  }
  try {
    settings.validate();
  } catch (const std::invalid_argument& error) {
    node.fail(error.what(), "");
  }
  return settings;
}

planning::TaughtPath readPath(const YamlField& node) {
  if (!node.present()) node.fail("missing (a world needs a path)", "");
  node.requireMap();
  node.checkKeys({"waypoints", "closed"});
  planning::TaughtPath path;
  const YamlField waypoints = node.require("waypoints");
  waypoints.requireSequence("a list of [x, y, z]");
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    path.waypoints.push_back(waypoints[i].vector3());
  }
  if (path.waypoints.size() < 2) {
    waypoints.fail("needs at least 2 waypoints", std::to_string(path.waypoints.size()));
  }
  if (node["closed"].node().IsDefined()) path.closed = node["closed"].boolean();
  return path;
}

planning::PlannerSettings readPlanner(const YamlField& node) {
  planning::PlannerSettings settings;
  if (!node.present()) return settings;
  node.requireMap();
  node.checkKeys({"vehicle_radius", "corridor", "max_half_size", "min_overlap", "max_speed",
                  "max_acceleration", "dt", "time_profile", "face_handovers"});
  // The numeric fields by their PlannerSettings table (the same keys): a value out of its range
  // fails at its line with the field and the value.
  for (const SettingField<planning::PlannerSettings>& entry : planning::plannerSettingFields()) {
    const SettingDescription& setting = entry.description;
    const YamlField field = node[setting.key];
    if (setting.kind != SettingKind::real || !field.node().IsDefined()) continue;
    const double value = field.number();
    if (!settingValueAllowed(setting, value)) {
      field.fail(shortestNumberText(value) + " is not in " + settingRuleText(setting) +
                 " (`cmpcc settings --planner`)");
    }
    settings.*entry.real = value;
  }
  if (const YamlField corridor = node["corridor"]; corridor.node().IsDefined()) {
    const std::string kind = corridor.string();
    if (kind == "box") {
      settings.corridor_kind = planning::CorridorKind::box;
    } else if (kind == "polyhedron") {
      settings.corridor_kind = planning::CorridorKind::polyhedron;
    } else {
      corridor.fail("expected box or polyhedron");
    }
  }
  if (node["time_profile"].node().IsDefined()) {
    settings.separate_time_profile = node["time_profile"].boolean();
  }
  if (node["face_handovers"].node().IsDefined()) {
    settings.face_handovers = node["face_handovers"].boolean();
  }
  try {
    settings.validate();
  } catch (const std::invalid_argument& error) {
    node.fail(error.what(), "");
  }
  return settings;
}

ScenarioFileContents readScenario(const std::string& text, const std::string& path,
                                  const std::string& base_directory) {
  const io::YamlReader reader(text, path);
  const YamlField root = reader.root();
  root.requireMap();
  const YamlField format = root.require("format");
  if (format.string() != "cmpcc-scenario") format.fail("expected 'cmpcc-scenario'");
  const YamlField version = root.require("version");
  if (version.number() != 1.0) version.fail("only version 1 is known");

  root.checkKeys({"format", "version", "name", "description", "reference", "corridor", "world",
                  "path", "planner", "laps", "jerk_limit", "disturbances", "montecarlo", "faults",
                  "range_sensor", "local_cloud"});

  const std::filesystem::path base(base_directory);
  const auto resolve = [&](const YamlField& field) {
    const std::filesystem::path file(field.string());
    return (file.is_absolute() ? file : base / file).string();
  };
  ScenarioFileContents contents;
  contents.name = root["name"].node().IsDefined() ? root["name"].string()
                                                  : std::filesystem::path(path).stem().string();
  contents.description = root["description"].node().IsDefined() ? root["description"].string() : "";
  const bool has_files =
      root["reference"].node().IsDefined() || root["corridor"].node().IsDefined();
  const bool has_world = root["world"].node().IsDefined() || root["path"].node().IsDefined();
  if (has_files && has_world) {
    root["world"].fail("give either reference + corridor or world + path, not both", "");
  }
  if (has_world) {
    const YamlField world = root["world"];
    if (!world.present()) world.fail("missing (a path needs a world)", "");
    // A file name, or the world's fields inline.
    if (world.isMap()) {
      contents.world = io::parseInlineWorld(text, path, "world", base_directory);
    } else {
      const std::string file = resolve(world);
      if (!std::ifstream(file, std::ios::binary)) {
        world.fail("cannot open the world file " + file);
      }
      contents.world = io::loadWorld(file);
    }
    contents.path = readPath(root["path"]);
    contents.planner = readPlanner(root["planner"]);
  } else {
    if (root["planner"].node().IsDefined()) {
      root["planner"].fail("planner settings need a world and a path", "");
    }
    if (!root["reference"].node().IsDefined()) {
      root["reference"].fail("missing: give reference + corridor files, or world + path", "");
    }
    contents.reference = io::loadTrajectory(resolve(root["reference"]));
    contents.corridor = io::loadCorridor(resolve(root["corridor"]));
  }
  contents.disturbances = readDisturbances(root["disturbances"]);
  contents.montecarlo = readMonteCarlo(root["montecarlo"]);
  contents.faults = readFaults(root["faults"]);
  contents.range_sensor =
      readSpec(root["range_sensor"], sim::rangeSensorSettingFields(), contents.range_sensor);
  contents.local_cloud =
      readSpec(root["local_cloud"], sim::localCloudSettingFields(), contents.local_cloud);
  contents.laps = root.number("laps", 1.0);
  if (!(contents.laps > 0.0)) root["laps"].fail("must be > 0");
  contents.jerk_limit = root.number("jerk_limit", 0.0);
  if (!(contents.jerk_limit >= 0.0)) {
    root["jerk_limit"].fail("must be a finite number >= 0 (0: the default)");
  }
  return contents;
}

}  // namespace

ScenarioFileContents parseScenarioFile(const std::string& text, const std::string& path,
                                       const std::string& base_directory) {
  return io::YamlReader::guard(path, [&] { return readScenario(text, path, base_directory); });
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
  out += "  vehicle_radius: " + shortestNumberText(planner.vehicle_radius) + "\n";
  out += std::string("  corridor: ") +
         (planner.corridor_kind == planning::CorridorKind::box ? "box" : "polyhedron") + "\n";
  out += "  max_half_size: " + shortestNumberText(planner.max_half_size) + "\n";
  out += "  min_overlap: " + shortestNumberText(planner.min_overlap) + "\n";
  out += "  max_speed: " + shortestNumberText(planner.max_speed) + "\n";
  out += "  max_acceleration: " + shortestNumberText(planner.max_acceleration) + "\n";
  out += "  dt: " + shortestNumberText(planner.dt) + "\n";
  out +=
      std::string("  time_profile: ") + (planner.separate_time_profile ? "true" : "false") + "\n";
  // Written only when set, so that the files of overlapping corridors stay as they were.
  if (planner.face_handovers) out += "  face_handovers: true\n";
  out += "path:\n";
  out += std::string("  closed: ") + (path.closed ? "true" : "false") + "\n";
  out += "  waypoints:\n";
  for (const Eigen::Vector3d& p : path.waypoints) {
    out += "    - [" + shortestNumberText(p.x()) + ", " + shortestNumberText(p.y()) + ", " +
           shortestNumberText(p.z()) + "]\n";
  }
  out += "world:\n" + io::worldYaml(world, "  ");
  return out;
}

}  // namespace cmpcc::scenario
