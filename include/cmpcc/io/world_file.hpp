#pragma once
/// @file
/// World files for the global planner: a YAML world (bounds, boxes, vertical cylinders, point
/// clouds referenced by path) and ASCII point clouds (PCD, PLY, XYZ text). See docs/formats.md,
/// "World (cmpcc YAML)" and "Point clouds".

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cmpcc/planning/world.hpp"

namespace cmpcc::io {

/// Loads a `format: cmpcc-world` file. Point cloud paths are relative to the world file's
/// folder (absolute paths are kept); their points are appended to World::points in the order
/// of the files. Throws LoadError naming the file, the field (with its line) and the value on
/// unreadable or invalid input, the world file's field when a point cloud cannot be opened, and
/// the point cloud file for errors inside it. Nothing is returned on error.
planning::World loadWorld(const std::string& path);

/// Same as loadWorld on text in memory; `source_name` stands for the file in errors and point
/// cloud paths are relative to `base_directory` (empty: the working directory).
planning::World parseWorld(const std::string& text, const std::string& source_name,
                           const std::string& base_directory);

/// Loads a world written inline in another YAML file: the mapping under the top-level key `key`
/// of `path` (a scenario's `world:`), with the fields of a world file except `format` and
/// `version`. Errors name `path` and the field as `key.boxes[2].size[0]`; point cloud files are
/// relative to `path`'s folder. Throws LoadError as loadWorld().
planning::World loadInlineWorld(const std::string& path, const std::string& key);

/// Same as loadInlineWorld on text in memory (see parseWorld).
planning::World parseInlineWorld(const std::string& text, const std::string& source_name,
                                 const std::string& key, const std::string& base_directory);

/// The fields of `world` (bounds, boxes, cylinders, inline points) as block YAML, every line
/// prefixed by `indent`; no `format` / `version`. Numbers in their shortest exact form, so the
/// text reads back to the same values (a box turned about z is written as its yaw, which reads
/// back within an ulp of the rotation; other rotations as quaternions).
std::string worldYaml(const planning::World& world, const std::string& indent = {});

/// A world file (`format: cmpcc-world`) with worldYaml()'s fields. Throws std::runtime_error
/// naming the path when it cannot be written.
void saveWorld(const std::string& path, const planning::World& world,
               const std::string& description = {});

/// Loads an ASCII point cloud, the format chosen by the extension (any case): `.pcd` (PCL's
/// PCD, `DATA ascii`), `.ply` (`format ascii 1.0`, the `vertex` element's x, y, z) or `.xyz` /
/// `.txt` (one point per line). In PCD and PLY a point whose x, y or z is NaN is skipped (their
/// "no return" marker); NaN in XYZ text and infinite values anywhere are errors. Throws
/// LoadError as loadWorld().
std::vector<Eigen::Vector3d> loadPointCloud(const std::string& path);

/// Same as loadPointCloud on text in memory; the format is chosen by `source_name`'s extension
/// and `source_name` stands for the file in errors.
std::vector<Eigen::Vector3d> parsePointCloud(const std::string& text,
                                             const std::string& source_name);

}  // namespace cmpcc::io
