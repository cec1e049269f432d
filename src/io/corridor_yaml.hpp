#pragma once
// Helpers shared by the corridor loaders: reading a YAML document and its numbers with errors
// that name the file, the field path and the line.

#include <yaml-cpp/yaml.h>

#include <string>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/geometry/polyhedron.hpp"
#include "cmpcc/geometry/polyhedron_cleanup.hpp"
#include "cmpcc/io/corridor_file.hpp"

namespace cmpcc::io::detail {

/// "line 17, polyhedrons[3].normals[2].x" (the line is 1-based; left out when unknown).
std::string locate(const YAML::Node& node, const std::string& field);

/// Parses `text` (of `source_name`) as one YAML mapping; throws LoadError when it is empty, not
/// YAML or not a mapping, or when yaml-cpp gives up (e.g. nesting too deep).
YAML::Node parseYamlDocument(const std::string& text, const std::string& source_name);
/// parseYamlDocument() on the whole file (readTextFile).
YAML::Node readYamlDocument(const std::string& path);

/// The child `key` of the mapping `parent` (at `field`); throws LoadError when missing.
YAML::Node requireChild(const std::string& path, const YAML::Node& parent, const std::string& field,
                        const std::string& key);

/// A sequence node; throws LoadError naming the actual type otherwise.
void requireSequence(const std::string& path, const YAML::Node& node, const std::string& field);
void requireMap(const std::string& path, const YAML::Node& node, const std::string& field);

/// A finite number; throws LoadError on a non-scalar, text that is not a number, NaN or Inf.
double readNumber(const std::string& path, const YAML::Node& node, const std::string& field);

/// Builds and cleans one polyhedron from raw rows; a zero normal names `face_field(j)`, an
/// invalid polyhedron `polyhedron_field`.
Polyhedron buildPolyhedron(const std::string& path, const YAML::Node& node,
                           const std::string& polyhedron_field,
                           const std::vector<std::string>& normal_fields,
                           const std::vector<YAML::Node>& normal_nodes,
                           const Polyhedron::Normals& normals, const Eigen::VectorXd& offsets,
                           const CleanupSettings& cleanup, CleanupReport* report);

Corridor loadCmpccCorridor(const std::string& path, const YAML::Node& root,
                           const CleanupSettings& cleanup, CorridorLoadReport* report);
Corridor loadAuthorsCorridor(const std::string& path, const YAML::Node& root,
                             const CleanupSettings& cleanup, CorridorLoadReport* report);

}  // namespace cmpcc::io::detail
