#pragma once
/// @file
/// The cmpcc piecewise-polynomial trajectory file (YAML), see docs/formats.md:
///
///     format: cmpcc-trajectory
///     version: 1
///     topology: closed          # open | closed
///     start_time: 0.0           # s, optional (default 0)
///     segments:
///       - duration: 0.25        # s, > 0
///         x: [0.0, 1.2566]      # m, ascending powers of local time s in [0, duration]
///         y: [0.0, 1.2566]
///         z: [2.0, 0.0, -0.0247]

#include <iosfwd>
#include <string>

#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::io {

/// Reads a trajectory file. Throws LoadError naming the file, the field (with its line) and the
/// offending value: unreadable or empty file, YAML syntax, wrong format/version, unknown or
/// missing fields, wrong types, non-finite numbers, non-positive durations, or a closed lap whose
/// end does not join its start in p, p', p''.
Trajectory loadTrajectoryYaml(const std::string& path);

/// Same as loadTrajectoryYaml on text in memory; `source_name` stands for the file in errors.
Trajectory parseTrajectoryYaml(const std::string& text, const std::string& source_name);

/// Writes `trajectory` in the format above. Numbers are written in their shortest exact form,
/// so loading the output gives back bit-identical coefficients.
void saveTrajectoryYaml(std::ostream& out, const Trajectory& trajectory);

}  // namespace cmpcc::io
