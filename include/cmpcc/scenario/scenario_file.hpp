#pragma once
/// @file
/// Scenario files (YAML, documented in docs/formats.md "Scenario"): a reference file, a corridor
/// file (paths relative to the scenario file), the disturbances and the laps.

#include <cstdint>
#include <optional>
#include <string>

#include "cmpcc/planning/random_world.hpp"
#include "cmpcc/scenario/scenario.hpp"

namespace cmpcc::scenario {

/// Throws cmpcc::io::LoadError naming the file, the field (e.g. "disturbances.fans[1].wind")
/// and the value, on unreadable or invalid input, including errors of the referenced files.
/// A scenario file is either `reference:` + `corridor:` files, or `world:` (a world file or the
/// world inline) + `path:` + optional `planner:` settings, which are planned here
/// (planning::planTrack); a planner failure is a LoadError naming the file ("world + path:
/// planning failed: ...").
Scenario loadScenario(const std::string& path);

/// A scenario file read and checked but not planned: `reference` and `corridor` are set for a
/// reference + corridor scenario, `world`, `path` and `planner` for a world + path one.
struct ScenarioFileContents {
  std::string name;
  std::string description;
  std::optional<Trajectory> reference;
  Corridor corridor;
  sim::DisturbanceSpec disturbances;
  double laps = 1.0;
  double jerk_limit = 0.0;
  MonteCarloSettings montecarlo;
  sim::FlightFaults faults;
  sim::RangeSensorSettings range_sensor;
  sim::LocalCloudSettings local_cloud;
  std::optional<planning::World> world;
  std::optional<planning::TaughtPath> path;
  std::optional<planning::PlannerSettings> planner;
};

/// The reading half of loadScenario on text in memory: `source_name` stands for the file in
/// errors (and gives the default name), referenced files are relative to `base_directory`.
/// Throws LoadError as loadScenario; does not plan.
ScenarioFileContents parseScenarioFile(const std::string& text, const std::string& source_name,
                                       const std::string& base_directory);

/// The planning half of loadScenario: a world + path is planned (planning::planTrack; a failure
/// is a LoadError naming `source_name`), a reference + corridor taken as they are.
Scenario planScenarioFile(ScenarioFileContents contents, const std::string& source_name);

/// The text of a world + path scenario file (docs/formats.md) for `world`, `path` and
/// `planner`, the world inline, every number in its shortest exact form. Deterministic: the same
/// arguments give the same bytes.
std::string worldScenarioYaml(const std::string& name, const std::string& description,
                              const planning::World& world, const planning::TaughtPath& path,
                              const planning::PlannerSettings& planner);

/// `cmpcc scenario random`: planning::randomWorld(seed, kind) with the default planner settings
/// as a scenario file's text (worldScenarioYaml), named "random-KIND-SEED". The world is
/// plannable (randomWorld checks it); the same seed and kind give the same bytes.
std::string randomScenarioYaml(std::uint64_t seed, planning::WorldKind kind);

/// The ranges `cmpcc scenario random --kind crossing` draws from (uniformly): when the ball
/// crosses (fraction of the reference's duration) and its speed (m/s).
inline constexpr double kCrossingFractions[2] = {0.3, 0.8};
inline constexpr double kCrossingSpeeds[2] = {0.5, 2.0};
/// The stream of the seed (sim::deriveSeed) the crossing is drawn from.
inline constexpr std::uint64_t kCrossingStream = 25;

/// `cmpcc scenario random --kind crossing`: the random forest of `seed` (as --kind forest) with a
/// ball (scenario::kUnmappedBallRadius) not in its map crossing the planned reference
/// (scenario::crossingBall) at a time and speed drawn from the seed, named
/// "random-crossing-SEED". The same seed gives the same bytes.
std::string randomCrossingScenarioYaml(std::uint64_t seed);

}  // namespace cmpcc::scenario
