#include "cmpcc/geometry/corridor_builder.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace cmpcc {

namespace {

bool positiveFinite(double value) { return std::isfinite(value) && value > 0.0; }

}  // namespace

void ChordBoxShape::validate() const {
  std::ostringstream message;
  if (!positiveFinite(half_width) || !positiveFinite(half_height) || !positiveFinite(margin)) {
    message << "ChordBoxShape: half_width, half_height and margin must be positive and finite (got "
            << half_width << ", " << half_height << ", " << margin << ")";
    throw std::invalid_argument(message.str());
  }
  const double smaller_section = std::min(half_width, half_height);
  if (!std::isfinite(edge_chamfer) || edge_chamfer < 0.0 || edge_chamfer >= smaller_section) {
    message << "ChordBoxShape: edge_chamfer must be in [0, " << smaller_section << ") m (got "
            << edge_chamfer << ")";
    throw std::invalid_argument(message.str());
  }
  // The end chamfer cuts along t (at least `margin` long) and along u.
  const double smaller_end = std::min(half_height, margin);
  if (!std::isfinite(end_chamfer) || end_chamfer < 0.0 || end_chamfer >= smaller_end) {
    message << "ChordBoxShape: end_chamfer must be in [0, " << smaller_end << ") m (got "
            << end_chamfer << ")";
    throw std::invalid_argument(message.str());
  }
}

Polyhedron chordBox(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                    const ChordBoxShape& shape) {
  shape.validate();
  const Eigen::Vector3d chord = to - from;
  const double length = chord.norm();
  if (!std::isfinite(length) || length < 1e-9) {
    throw std::invalid_argument("chordBox: the chord ends coincide or are not finite");
  }
  const Eigen::Vector3d t = chord / length;
  Eigen::Vector3d l = Eigen::Vector3d::UnitZ().cross(t);
  if (l.norm() < 1e-6) l = Eigen::Vector3d::UnitX().cross(t);
  l.normalize();
  const Eigen::Vector3d u = t.cross(l);
  const Eigen::Vector3d center = 0.5 * (from + to);
  const double half_length = 0.5 * length + shape.margin;
  const double w = shape.half_width;
  const double h = shape.half_height;

  std::vector<std::pair<Eigen::Vector3d, double>> faces = {
      {t, half_length}, {-t, half_length}, {l, w}, {-l, w}, {u, h}, {-u, h}};
  const double root_half = std::sqrt(0.5);
  if (shape.edge_chamfer > 0.0) {
    // The cut plane passes through the points at `edge_chamfer` from the edge on both faces.
    const double reach = (w + h - shape.edge_chamfer) * root_half;
    for (const auto& [sl, su] : {std::pair{1.0, 1.0}, {-1.0, 1.0}, {-1.0, -1.0}, {1.0, -1.0}}) {
      faces.emplace_back(root_half * (sl * l + su * u), reach);
    }
  }
  if (shape.end_chamfer > 0.0) {
    const double reach = (half_length + h - shape.end_chamfer) * root_half;
    for (const auto& [st, su] : {std::pair{1.0, 1.0}, {1.0, -1.0}, {-1.0, 1.0}, {-1.0, -1.0}}) {
      faces.emplace_back(root_half * (st * t + su * u), reach);
    }
  }
  Polyhedron::Normals normals(static_cast<Eigen::Index>(faces.size()), 3);
  Eigen::VectorXd offsets(normals.rows());
  for (std::size_t k = 0; k < faces.size(); ++k) {
    normals.row(static_cast<Eigen::Index>(k)) = faces[k].first.transpose();
    offsets(static_cast<Eigen::Index>(k)) = faces[k].first.dot(center) + faces[k].second;
  }
  return Polyhedron(normals, offsets);
}

Corridor corridorAroundPath(const std::vector<Eigen::Vector3d>& points, const ChordBoxShape& shape,
                            bool closed) {
  const std::size_t chords = points.size() < 2 ? 0 : (closed ? points.size() : points.size() - 1);
  return corridorAroundPath(points, std::vector<ChordBoxShape>(chords, shape), closed);
}

Corridor corridorAroundPath(const std::vector<Eigen::Vector3d>& points,
                            const std::vector<ChordBoxShape>& shapes, bool closed) {
  if (points.size() < 2) {
    throw std::invalid_argument("corridorAroundPath: need at least 2 points (got " +
                                std::to_string(points.size()) + ")");
  }
  const std::size_t chords = closed ? points.size() : points.size() - 1;
  if (shapes.size() != chords) {
    throw std::invalid_argument("corridorAroundPath: " + std::to_string(chords) + " chords but " +
                                std::to_string(shapes.size()) + " shapes");
  }
  std::vector<Polyhedron> boxes;
  boxes.reserve(chords);
  for (std::size_t k = 0; k < chords; ++k) {
    try {
      boxes.push_back(chordBox(points[k], points[(k + 1) % points.size()], shapes[k]));
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument("corridorAroundPath: chord " + std::to_string(k) + ": " +
                                  error.what());
    }
  }
  return Corridor(std::move(boxes));
}

}  // namespace cmpcc
