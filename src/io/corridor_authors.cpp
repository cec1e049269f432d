// The authors' corridor.yaml: polyhedrons[i].points[j] / .normals[j] as {x, y, z}; face j is
// normal_j . (q - point_j) <= 0.
#include <string>
#include <vector>

#include "cmpcc/io/load_error.hpp"
#include "corridor_yaml.hpp"

namespace cmpcc::io::detail {

namespace {

Eigen::Vector3d readXyz(const YamlField& field) {
  field.requireMap();
  return {field.require("x").number(), field.require("y").number(), field.require("z").number()};
}

}  // namespace

Corridor loadAuthorsCorridor(const YamlField& root, const CleanupSettings& cleanup,
                             CorridorLoadReport* report) {
  const YamlField list = root.require("polyhedrons");
  list.requireSequence();
  if (list.size() == 0) list.fail("no polyhedra", "");
  std::vector<Polyhedron> polyhedra;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlField entry = list[i];
    entry.requireMap();
    const YamlField points = entry.require("points");
    const YamlField normals = entry.require("normals");
    points.requireSequence();
    normals.requireSequence();
    if (points.size() != normals.size()) {
      entry.fail(std::to_string(points.size()) + " points but " + std::to_string(normals.size()) +
                     " normals (one point per face)",
                 "");
    }
    const auto faces = static_cast<Eigen::Index>(normals.size());
    Polyhedron::Normals face_normals(faces, 3);
    Eigen::VectorXd offsets(faces);
    std::vector<YamlField> normal_fields;
    for (std::size_t j = 0; j < normals.size(); ++j) {
      const Eigen::Vector3d point = readXyz(points[j]);
      const Eigen::Vector3d normal = readXyz(normals[j]);
      face_normals.row(static_cast<Eigen::Index>(j)) = normal.transpose();
      offsets(static_cast<Eigen::Index>(j)) = normal.dot(point);
      normal_fields.push_back(normals[j]);
    }
    CleanupReport cleanup_report;
    polyhedra.push_back(
        buildPolyhedron(entry, normal_fields, face_normals, offsets, cleanup, &cleanup_report));
    if (report != nullptr) report->polyhedra.push_back(cleanup_report);
  }
  if (report != nullptr) report->format = CorridorFormat::authors_yaml;
  return Corridor(std::move(polyhedra));
}

}  // namespace cmpcc::io::detail
