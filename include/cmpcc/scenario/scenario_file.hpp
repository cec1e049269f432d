#pragma once
/// @file
/// Scenario files (YAML, documented in docs/formats.md "Scenario"): a reference file, a corridor
/// file (paths relative to the scenario file), the disturbances and the laps.

#include <cstdint>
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

}  // namespace cmpcc::scenario
