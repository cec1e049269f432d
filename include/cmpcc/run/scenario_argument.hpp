#pragma once
/// @file
/// `--scenario NAME|FILE` (the CLI's fly, plan, check and montecarlo, and the Python package): a
/// built-in scenario by name, else a scenario file.

#include <string>

#include "cmpcc/scenario/scenario.hpp"

namespace cmpcc::run {

/// A built-in scenario by name, else a scenario file (scenario::loadScenario; a world + path
/// scenario is planned). Throws std::invalid_argument listing the built-in names when
/// `name_or_file` is neither, io::LoadError on a bad file.
scenario::Scenario loadScenarioArgument(const std::string& name_or_file);

/// The built-in scenario names, comma-separated, for help texts and errors.
std::string builtinScenarioList();

}  // namespace cmpcc::run
