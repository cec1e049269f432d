#pragma once
/// @file
/// Scenario files (YAML, documented in docs/formats.md "Scenario"): a reference file, a corridor
/// file (paths relative to the scenario file), the disturbances and the laps.

#include <string>

#include "cmpcc/scenario/scenario.hpp"

namespace cmpcc::scenario {

/// Throws cmpcc::io::LoadError naming the file, the field (e.g. "disturbances.fans[1].wind")
/// and the value, on unreadable or invalid input, including errors of the referenced files.
Scenario loadScenario(const std::string& path);

}  // namespace cmpcc::scenario
