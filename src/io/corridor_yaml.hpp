#pragma once
// Shared by the corridor loaders (private to cmpcc_io): the polyhedron a loader read, cleaned,
// and the two formats' readers of a parsed document (io::YamlReader).

#include <string>
#include <vector>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/geometry/polyhedron.hpp"
#include "cmpcc/geometry/polyhedron_cleanup.hpp"
#include "cmpcc/io/corridor_file.hpp"
#include "cmpcc/io/yaml_reader.hpp"

namespace cmpcc::io::detail {

/// Builds and cleans one polyhedron from raw rows; a zero normal names its face's field
/// (`faces[j]`), an invalid polyhedron the `polyhedron` field.
Polyhedron buildPolyhedron(const YamlField& polyhedron, const std::vector<YamlField>& faces,
                           const Polyhedron::Normals& normals, const Eigen::VectorXd& offsets,
                           const CleanupSettings& cleanup, CleanupReport* report);

Corridor loadCmpccCorridor(const YamlField& root, const CleanupSettings& cleanup,
                           CorridorLoadReport* report);
Corridor loadAuthorsCorridor(const YamlField& root, const CleanupSettings& cleanup,
                             CorridorLoadReport* report);

}  // namespace cmpcc::io::detail
