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

namespace cmpcc::scenario {
namespace {

using io::LoadError;
using io::YamlField;

sim::Region readRegion(const YamlField& node) {
  sim::Region region;
  if (node["box"].node().IsDefined()) {
    const YamlField box = node["box"];
    box.requireMap();
    region.shape = sim::RegionShape::box;
    region.box_min = box.require("min").vector3();
    region.box_max = box.require("max").vector3();
  } else if (node["cylinder"].node().IsDefined()) {
    const YamlField cylinder = node["cylinder"];
    cylinder.requireMap();
    region.shape = sim::RegionShape::cylinder;
    region.axis_point = cylinder.require("point").vector3();
    region.axis_direction = cylinder.require("direction").vector3();
    region.radius = cylinder.require("radius").number();
    region.length = cylinder.require("length").number();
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

sim::FlightFaults readFaults(const YamlField& node) {
  sim::FlightFaults faults;
  if (!node.present()) return faults;
  node.requireMap();
  node.checkKeys({"odometry", "solve_latency"});
  const YamlField odometry = node["odometry"];
  requireListIfPresent(odometry);
  for (std::size_t i = 0; i < odometry.size(); ++i) {
    const YamlField entry = odometry[i];
    entry.requireMap();
    entry.checkKeys({"kind", "start", "duration"});
    sim::OdometryFault fault;
    const YamlField kind = entry.require("kind");
    try {
      fault.kind = sim::odometryFaultKindFrom(kind.string());
    } catch (const std::invalid_argument&) {
      kind.fail("must be nan, inf, dropout or frozen");
    }
    const YamlField start = entry.require("start");
    fault.start_time = start.number();
    fault.duration = entry.number("duration", 0.0);
    if (fault.start_time < 0.0) start.fail("must be >= 0 s");
    if (fault.duration < 0.0) entry["duration"].fail("must be >= 0 s");
    faults.odometry.push_back(fault);
  }
  faults.solve_latency = node.number("solve_latency", 0.0);
  if (faults.solve_latency < 0.0) node["solve_latency"].fail("must be >= 0 s");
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
  node.requireMap();
  node.checkKeys({"seed", "constant_wind", "impulses", "fans", "gusts", "mismatch"});
  if (node["seed"].node().IsDefined()) spec.seed = readSeed(node["seed"]);
  if (node["constant_wind"].node().IsDefined()) {
    spec.constant_wind = node["constant_wind"].vector3();
  }
  const YamlField impulses = node["impulses"];
  requireListIfPresent(impulses);
  for (std::size_t i = 0; i < impulses.size(); ++i) {
    const YamlField entry = impulses[i];
    entry.requireMap();
    sim::ImpulseDisturbance impulse;
    impulse.force = entry.require("force").vector3();
    impulse.start_time = entry.require("start").number();
    impulse.duration = entry.require("duration").number();
    spec.impulses.push_back(impulse);
  }
  const YamlField fans = node["fans"];
  requireListIfPresent(fans);
  for (std::size_t i = 0; i < fans.size(); ++i) {
    const YamlField entry = fans[i];
    entry.requireMap();
    sim::FanDisturbance fan;
    fan.region = readRegion(entry);
    fan.wind = entry.require("wind").vector3();
    spec.fans.push_back(fan);
  }
  const YamlField gusts = node["gusts"];
  requireListIfPresent(gusts);
  for (std::size_t i = 0; i < gusts.size(); ++i) {
    const YamlField entry = gusts[i];
    entry.requireMap();
    sim::GustDisturbance gust;
    gust.intensity = entry.require("intensity").number();
    gust.correlation_time = entry.number("correlation_time", 0.5);
    spec.gusts.push_back(gust);
  }
  if (node["mismatch"].node().IsDefined()) {
    const YamlField mismatch = node["mismatch"];
    mismatch.requireMap();
    spec.mismatch.mass_factor = mismatch.number("mass_factor", 1.0);
    spec.mismatch.drag_factor = mismatch.number("drag_factor", 1.0);
    spec.mismatch.motor_factor = mismatch.number("motor_factor", 1.0);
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
  const std::vector<std::pair<const char*, DrawRange*>> ranges = {
      {"hit_impulse", &settings.hit_impulse},       {"hit_time", &settings.hit_time},
      {"wind_speed", &settings.wind_speed},         {"gust_intensity", &settings.gust_intensity},
      {"position_noise", &settings.position_noise}, {"velocity_noise", &settings.velocity_noise},
      {"odometry_delay", &settings.odometry_delay}, {"mass_factor", &settings.mass_factor},
      {"drag_factor", &settings.drag_factor},       {"motor_factor", &settings.motor_factor},
      {"start_offset", &settings.start_offset}};
  std::vector<std::string> allowed = {"hit_duration", "hit_direction", "wind_direction",
                                      "gust_correlation_time", "scenario_disturbances"};
  for (const auto& entry : ranges) allowed.emplace_back(entry.first);
  node.checkKeys(allowed);
  for (const auto& [key, range] : ranges) {
    if (node[key].node().IsDefined()) *range = readRange(node[key]);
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
                  "path", "planner", "laps", "jerk_limit", "disturbances", "montecarlo", "faults"});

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
