#include "cmpcc/geometry/face_handover.hpp"

#include <cmath>
#include <stdexcept>

#include "cmpcc/geometry/chebyshev_center.hpp"
#include "cmpcc/geometry/polyhedron_cleanup.hpp"

namespace cmpcc {
namespace {

/// Faces of `polyhedron` except `skipped`, appended to normals/offsets from row `row` on.
void appendFaces(const Polyhedron& polyhedron, Eigen::Index skipped, Polyhedron::Normals& normals,
                 Eigen::VectorXd& offsets, Eigen::Index& row) {
  for (Eigen::Index face = 0; face < polyhedron.faceCount(); ++face) {
    if (face == skipped) continue;
    normals.row(row) = polyhedron.normals().row(face);
    offsets(row) = polyhedron.offset(face);
    ++row;
  }
}

/// The face of `a` and the face of `b` on one plane, facing each other; false if none.
bool sharedPlane(const Polyhedron& a, const Polyhedron& b, const FaceHandoverSettings& settings,
                 Eigen::Index& face_a, Eigen::Index& face_b) {
  for (Eigen::Index i = 0; i < a.faceCount(); ++i) {
    for (Eigen::Index j = 0; j < b.faceCount(); ++j) {
      const bool opposite = (a.normals().row(i) + b.normals().row(j)).cwiseAbs().maxCoeff() <=
                            settings.normal_tolerance;
      if (opposite && std::abs(a.offset(i) + b.offset(j)) <= settings.offset_tolerance) {
        face_a = i;
        face_b = j;
        return true;
      }
    }
  }
  return false;
}

}  // namespace

Eigen::Index FaceHandovers::maxFaceCount() const {
  Eigen::Index faces = 0;
  for (const FaceHandover& handover : handovers) {
    faces = handover.bridge.faceCount() > faces ? handover.bridge.faceCount() : faces;
  }
  return faces;
}

FaceHandovers findFaceHandovers(const Corridor& corridor, const FaceHandoverSettings& settings,
                                Eigen::Index max_faces) {
  FaceHandovers result;
  const int size = static_cast<int>(corridor.size());
  const int pairs = size >= 3 ? size : size - 1;
  for (int first = 0; first < pairs; ++first) {
    const int second = (first + 1) % size;
    const Polyhedron& a = corridor.polyhedron(static_cast<std::size_t>(first));
    const Polyhedron& b = corridor.polyhedron(static_cast<std::size_t>(second));
    Eigen::Index face_a = -1;
    Eigen::Index face_b = -1;
    if (!sharedPlane(a, b, settings, face_a, face_b)) continue;
    const Eigen::Index faces = a.faceCount() + b.faceCount() - 2;
    Polyhedron::Normals normals(faces + 2, 3);
    Eigen::VectorXd offsets(faces + 2);
    Eigen::Index row = 0;
    appendFaces(a, face_a, normals, offsets, row);
    appendFaces(b, face_b, normals, offsets, row);
    const Eigen::Vector3d normal = a.normal(face_a);
    const double offset = a.offset(face_a);
    // The shared face holds a disc of radius r iff K within a slab of half-thickness h about H
    // holds a ball of radius min(r, h) (K is bounded on both sides by the same walls near F).
    normals.row(row) = normal.transpose();
    offsets(row) = offset + settings.min_face_radius;
    normals.row(row + 1) = -normal.transpose();
    offsets(row + 1) = -offset + settings.min_face_radius;
    const ChebyshevBall face_ball = chebyshevCenter(Polyhedron(normals, offsets));
    if (face_ball.status != LpStatus::optimal ||
        !(face_ball.radius >= settings.min_face_radius * (1.0 - 1e-9))) {
      continue;
    }
    Polyhedron bridge;
    try {
      bridge = cleanPolyhedron(Polyhedron(normals.topRows(faces), offsets.head(faces)));
    } catch (const std::invalid_argument&) {
      continue;  // flat or unbounded (A or B unbounded): no bridge to slice
    }
    if (bridge.faceCount() > max_faces) continue;
    result.handovers.push_back({first, second, std::move(bridge), normal, offset});
  }
  return result;
}

}  // namespace cmpcc
