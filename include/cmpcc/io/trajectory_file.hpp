#pragma once
/// @file
/// Loading a reference trajectory from a file of either supported format.

#include <string>

#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::io {

/// Dispatches on the extension (case-insensitive): .yaml / .yml -> loadTrajectoryYaml,
/// .csv -> loadTrajectoryCsv with default options. Throws LoadError for any other extension,
/// and whatever LoadError the format's loader throws.
Trajectory loadTrajectory(const std::string& path);

}  // namespace cmpcc::io
