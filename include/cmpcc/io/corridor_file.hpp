#pragma once
/// @file
/// Corridor files: the project's own YAML format and the authors' corridor.yaml, loaded into a
/// cleaned, validated Corridor. See docs/formats.md for both formats.

#include <iosfwd>
#include <string>
#include <vector>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/geometry/polyhedron_cleanup.hpp"

namespace cmpcc::io {

enum class CorridorFormat {
  cmpcc_yaml,   ///< `format: cmpcc-corridor`, faces as [nx, ny, nz, d]
  authors_yaml  ///< the original release's corridor.yaml: `polyhedrons` with points/normals
};

/// What loading did to each polyhedron (duplicated and redundant faces removed).
struct CorridorLoadReport {
  CorridorFormat format = CorridorFormat::cmpcc_yaml;
  std::vector<CleanupReport> polyhedra;
};

/// Loads either format, detected by content: a top-level key `polyhedrons` is the authors'
/// format, `format: cmpcc-corridor` ours. Every polyhedron goes through cleanPolyhedron().
/// Throws LoadError naming the file, the field (e.g. `polyhedrons[3].normals[2].x`, with its
/// line) and the value on unreadable or invalid input, including empty, flat or unbounded
/// polyhedra (location `polyhedrons[i]` / `polyhedra[i]`).
Corridor loadCorridor(const std::string& path, const CleanupSettings& cleanup = {},
                      CorridorLoadReport* report = nullptr);

/// Same as loadCorridor on text in memory; `source_name` stands for the file in errors.
Corridor parseCorridor(const std::string& text, const std::string& source_name,
                       const CleanupSettings& cleanup = {}, CorridorLoadReport* report = nullptr);

/// Writes the corridor in the project's format (`format: cmpcc-corridor`, version 1) with
/// round-trip precision (17 significant digits), so that loading it back gives the same
/// polyhedra bit for bit.
void writeCorridor(std::ostream& out, const Corridor& corridor,
                   const std::string& description = {});

/// writeCorridor() to a file; throws std::runtime_error naming the path when it cannot be
/// written.
void saveCorridor(const std::string& path, const Corridor& corridor,
                  const std::string& description = {});

}  // namespace cmpcc::io
