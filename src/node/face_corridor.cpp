#include "cmpcc/node/face_corridor.hpp"

#include <stdexcept>
#include <string>

#include "cmpcc/geometry/polyhedron_cleanup.hpp"

namespace cmpcc::node {

Corridor corridorFromFaces(const std::vector<FacePolyhedron>& polyhedra) {
  if (polyhedra.empty()) throw std::invalid_argument("corridor: no polyhedra");
  std::vector<Polyhedron> cleaned;
  cleaned.reserve(polyhedra.size());
  for (std::size_t i = 0; i < polyhedra.size(); ++i) {
    const FacePolyhedron& faces = polyhedra[i];
    const std::string where = "corridor: polyhedron " + std::to_string(i);
    if (faces.points.size() != faces.normals.size()) {
      throw std::invalid_argument(where + ": " + std::to_string(faces.points.size()) +
                                  " points but " + std::to_string(faces.normals.size()) +
                                  " normals");
    }
    if (faces.points.size() < 4) {
      throw std::invalid_argument(where + ": " + std::to_string(faces.points.size()) +
                                  " faces, a bounded polyhedron needs at least 4");
    }
    Polyhedron::Normals normals(static_cast<Eigen::Index>(faces.points.size()), 3);
    Eigen::VectorXd offsets(normals.rows());
    for (std::size_t j = 0; j < faces.points.size(); ++j) {
      const Eigen::Vector3d& point = faces.points[j];
      const Eigen::Vector3d& normal = faces.normals[j];
      if (!point.allFinite() || !normal.allFinite()) {
        throw std::invalid_argument(where + ", face " + std::to_string(j) + ": not finite");
      }
      if (normal.squaredNorm() == 0.0) {
        throw std::invalid_argument(where + ", face " + std::to_string(j) + ": zero normal");
      }
      const auto row = static_cast<Eigen::Index>(j);
      normals.row(row) = normal.transpose();
      offsets(row) = normal.dot(point);
    }
    try {
      cleaned.push_back(cleanPolyhedron(Polyhedron(normals, offsets)));
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument(where + ": " + error.what());
    }
  }
  return Corridor(std::move(cleaned));
}

}  // namespace cmpcc::node
