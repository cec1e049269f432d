// The authors' corridor.yaml: polyhedrons[i].points[j] / .normals[j] as {x, y, z}; face j is
// normal_j . (q - point_j) <= 0.
#include <string>
#include <vector>

#include "cmpcc/io/load_error.hpp"
#include "corridor_yaml.hpp"

namespace cmpcc::io::detail {

namespace {

Eigen::Vector3d readXyz(const std::string& path, const YAML::Node& node, const std::string& field) {
  requireMap(path, node, field);
  Eigen::Vector3d value;
  const char* const keys[] = {"x", "y", "z"};
  for (int axis = 0; axis < 3; ++axis) {
    const YAML::Node component = requireChild(path, node, field, keys[axis]);
    value(axis) = readNumber(path, component, field + "." + keys[axis]);
  }
  return value;
}

}  // namespace

Corridor loadAuthorsCorridor(const std::string& path, const YAML::Node& root,
                             const CleanupSettings& cleanup, CorridorLoadReport* report) {
  const YAML::Node list = requireChild(path, root, "", "polyhedrons");
  requireSequence(path, list, "polyhedrons");
  if (list.size() == 0) throw LoadError(path, locate(list, "polyhedrons"), "no polyhedra");
  std::vector<Polyhedron> polyhedra;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string field = "polyhedrons[" + std::to_string(i) + "]";
    const YAML::Node entry = list[i];
    requireMap(path, entry, field);
    const YAML::Node points = requireChild(path, entry, field, "points");
    const YAML::Node normals = requireChild(path, entry, field, "normals");
    requireSequence(path, points, field + ".points");
    requireSequence(path, normals, field + ".normals");
    if (points.size() != normals.size()) {
      throw LoadError(path, locate(entry, field),
                      std::to_string(points.size()) + " points but " +
                          std::to_string(normals.size()) + " normals (one point per face)");
    }
    const auto faces = static_cast<Eigen::Index>(normals.size());
    Polyhedron::Normals face_normals(faces, 3);
    Eigen::VectorXd offsets(faces);
    std::vector<std::string> normal_fields;
    std::vector<YAML::Node> normal_nodes;
    for (std::size_t j = 0; j < normals.size(); ++j) {
      const std::string suffix = "[" + std::to_string(j) + "]";
      const Eigen::Vector3d point = readXyz(path, points[j], field + ".points" + suffix);
      const Eigen::Vector3d normal = readXyz(path, normals[j], field + ".normals" + suffix);
      face_normals.row(static_cast<Eigen::Index>(j)) = normal.transpose();
      offsets(static_cast<Eigen::Index>(j)) = normal.dot(point);
      normal_fields.push_back(field + ".normals" + suffix);
      normal_nodes.push_back(normals[j]);
    }
    CleanupReport cleanup_report;
    polyhedra.push_back(buildPolyhedron(path, entry, field, normal_fields, normal_nodes,
                                        face_normals, offsets, cleanup, &cleanup_report));
    if (report != nullptr) report->polyhedra.push_back(cleanup_report);
  }
  if (report != nullptr) report->format = CorridorFormat::authors_yaml;
  return Corridor(std::move(polyhedra));
}

}  // namespace cmpcc::io::detail
