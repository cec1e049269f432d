#include "cmpcc/geometry/polyhedron_vertices.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace cmpcc {

void VertexSettings::validate() const {
  for (const auto& [value, name] :
       {std::pair<double, const char*>{feasibility_tolerance, "feasibility_tolerance"},
        {merge_tolerance, "merge_tolerance"},
        {determinant_tolerance, "determinant_tolerance"}}) {
    if (!std::isfinite(value) || value < 0.0) {
      std::ostringstream message;
      message << "VertexSettings: " << name << " must be finite and >= 0 (got " << value << ")";
      throw std::invalid_argument(message.str());
    }
  }
}

std::vector<Eigen::Vector3d> polyhedronVertices(const Polyhedron& polyhedron,
                                                const VertexSettings& settings) {
  settings.validate();
  std::vector<Eigen::Vector3d> vertices;
  const Eigen::Index faces = polyhedron.faceCount();
  for (Eigen::Index i = 0; i < faces; ++i) {
    for (Eigen::Index j = i + 1; j < faces; ++j) {
      for (Eigen::Index k = j + 1; k < faces; ++k) {
        Eigen::Matrix3d planes;
        planes.row(0) = polyhedron.normals().row(i);
        planes.row(1) = polyhedron.normals().row(j);
        planes.row(2) = polyhedron.normals().row(k);
        if (std::abs(planes.determinant()) < settings.determinant_tolerance) continue;
        const Eigen::Vector3d point = planes.partialPivLu().solve(
            Eigen::Vector3d(polyhedron.offset(i), polyhedron.offset(j), polyhedron.offset(k)));
        if (!polyhedron.contains(point, settings.feasibility_tolerance)) continue;
        const bool known = std::any_of(vertices.begin(), vertices.end(), [&](const auto& v) {
          return (v - point).norm() <= settings.merge_tolerance;
        });
        if (!known) vertices.push_back(point);
      }
    }
  }
  return vertices;
}

std::vector<FacePolygon> polyhedronFacePolygons(const Polyhedron& polyhedron,
                                                const VertexSettings& settings) {
  const std::vector<Eigen::Vector3d> vertices = polyhedronVertices(polyhedron, settings);
  std::vector<FacePolygon> polygons;
  // Vertices are found to within the feasibility tolerance of their planes; allow a little more
  // for the solve's round-off.
  const double on_plane = 10.0 * settings.feasibility_tolerance + 1e-12;
  for (Eigen::Index face = 0; face < polyhedron.faceCount(); ++face) {
    const Eigen::Vector3d normal = polyhedron.normal(face);
    std::vector<Eigen::Vector3d> on_face;
    for (const Eigen::Vector3d& v : vertices) {
      if (std::abs(normal.dot(v) - polyhedron.offset(face)) <= on_plane) on_face.push_back(v);
    }
    if (on_face.size() < 3) continue;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& v : on_face) centroid += v;
    centroid /= static_cast<double>(on_face.size());
    // (u, w, normal) right-handed: increasing angle in (u, w) is counter-clockwise seen from
    // the tip of the normal, i.e. from outside.
    const Eigen::Vector3d helper =
        std::abs(normal.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d u = normal.cross(helper).normalized();
    const Eigen::Vector3d w = normal.cross(u);
    std::vector<std::pair<double, Eigen::Vector3d>> by_angle;
    for (const Eigen::Vector3d& v : on_face) {
      const Eigen::Vector3d r = v - centroid;
      by_angle.emplace_back(std::atan2(r.dot(w), r.dot(u)), v);
    }
    std::sort(by_angle.begin(), by_angle.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    FacePolygon polygon;
    polygon.face = face;
    for (const auto& entry : by_angle) polygon.vertices.push_back(entry.second);
    polygons.push_back(std::move(polygon));
  }
  return polygons;
}

}  // namespace cmpcc
