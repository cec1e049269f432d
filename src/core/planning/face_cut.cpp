#include "cmpcc/planning/face_cut.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cmpcc/geometry/corridor_validation.hpp"
#include "cmpcc/geometry/face_handover.hpp"
#include "cmpcc/geometry/polyhedron_cleanup.hpp"

namespace cmpcc::planning {
namespace {

// s: the reference is searched for its deepest point in both polyhedra at this step.
constexpr double kSampleStep = 0.005;
// s: a cut is kept when the reference sampled at this step stays covered (the corridor
// validation then bisects between its own samples; a 1 ms step found every gap it did on the
// random worlds of the test, 5 ms missed a 3 ms one).
constexpr double kCoverageStep = 0.001;

Polyhedron withFace(const Polyhedron& polyhedron, const Eigen::Vector3d& normal, double offset) {
  Polyhedron::Normals normals(polyhedron.faceCount() + 1, 3);
  Eigen::VectorXd offsets(polyhedron.faceCount() + 1);
  normals.topRows(polyhedron.faceCount()) = polyhedron.normals();
  offsets.head(polyhedron.faceCount()) = polyhedron.offsets();
  normals.row(polyhedron.faceCount()) = normal.transpose();
  offsets(polyhedron.faceCount()) = offset;
  return Polyhedron(normals, offsets);
}

/// True when the pairs (0, 1) .. (last, last + 1) of `polyhedra` all meet face to face (a
/// cut can shrink an earlier pair's face to an edge, or a polyhedron cut twice to a sliver).
bool handsOverByFaces(const std::vector<Polyhedron>& polyhedra, std::size_t last) {
  const std::size_t size = polyhedra.size();
  for (std::size_t first = 0; first <= last; ++first) {
    const std::size_t second = (first + 1) % size;
    try {
      const Corridor pair({cleanPolyhedron(polyhedra[first]), cleanPolyhedron(polyhedra[second])});
      if (findFaceHandovers(pair).empty()) return false;
    } catch (const std::invalid_argument&) {
      return false;  // flat: cut to nothing between two planes
    }
  }
  return true;
}

}  // namespace

Corridor cutToFaceHandovers(const Corridor& corridor, const Trajectory& reference,
                            CorridorKind kind) {
  std::vector<Polyhedron> polyhedra = corridor.polyhedra();
  const std::size_t size = polyhedra.size();
  const std::size_t pairs = reference.isClosed() ? (size >= 2 ? size : 0) : size - 1;
  const int samples = static_cast<int>(std::ceil(reference.duration() / kSampleStep - 1e-9));
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k <= samples; ++k) {
    points.push_back(
        reference.position(std::min(reference.startTime() + k * kSampleStep, reference.endTime())));
  }
  std::vector<Eigen::Vector3d> checked;
  const int checks = static_cast<int>(std::ceil(reference.duration() / kCoverageStep - 1e-9));
  for (int k = 0; k <= checks; ++k) {
    checked.push_back(reference.position(
        std::min(reference.startTime() + k * kCoverageStep, reference.endTime())));
  }
  // Every check point inside some polyhedron (the tolerance of corridor validation).
  const auto covered = [&](const std::vector<Polyhedron>& candidate) {
    for (const Eigen::Vector3d& p : checked) {
      bool inside = false;
      for (const Polyhedron& polyhedron : candidate) {
        if (polyhedron.contains(p, 1e-6)) {
          inside = true;
          break;
        }
      }
      if (!inside) return false;
    }
    return true;
  };
  for (std::size_t first = 0; first < pairs; ++first) {
    const std::size_t second = (first + 1) % size;
    // Depth in the original polyhedra: the cuts made so far do not move this pair's hand-over.
    const Polyhedron& a = corridor.polyhedron(first);
    const Polyhedron& b = corridor.polyhedron(second);
    std::vector<std::pair<double, int>> candidates;  // (-depth, sample): deepest first
    for (int k = 0; k <= samples; ++k) {
      const Eigen::Vector3d& p = points[static_cast<std::size_t>(k)];
      const double depth = -std::max(a.signedDistance(p), b.signedDistance(p));
      if (depth > 0.0) candidates.emplace_back(-depth, k);
    }
    if (candidates.empty()) {
      std::ostringstream message;
      message << "face_handovers: the reference is never inside both polyhedrons[" << first
              << "] and polyhedrons[" << second << "], so there is no hand-over to cut there";
      throw std::invalid_argument(message.str());
    }
    std::sort(candidates.begin(), candidates.end());
    // The deepest point whose plane keeps the reference covered: a plane through a deep point
    // can still cut away a stretch the reference makes in the first polyhedron beyond it (a
    // turn of more than 90 degrees inside one polyhedron).
    bool cut = false;
    double tried_time = 0.0;
    for (const std::pair<double, int>& candidate : candidates) {
      const double t =
          std::min(reference.startTime() + candidate.second * kSampleStep, reference.endTime());
      tried_time = t;
      const Eigen::Vector3d point = reference.position(t);
      Eigen::Vector3d normal = reference.velocity(t);
      if (kind == CorridorKind::box) {
        Eigen::Index axis = 0;
        normal.cwiseAbs().maxCoeff(&axis);
        normal = Eigen::Vector3d::Unit(axis) * (normal(axis) >= 0.0 ? 1.0 : -1.0);
      } else {
        normal.normalize();
      }
      const double offset = normal.dot(point);
      std::vector<Polyhedron> trial = polyhedra;
      trial[first] = withFace(polyhedra[first], normal, offset);
      trial[second] = withFace(polyhedra[second], -normal, -offset);
      if (covered(trial) && handsOverByFaces(trial, first)) {
        polyhedra = std::move(trial);
        cut = true;
        break;
      }
    }
    if (!cut) {
      std::ostringstream message;
      message << "face_handovers: no plane through the reference where it is inside both "
                 "polyhedrons["
              << first << "] and polyhedrons[" << second
              << "] keeps the reference covered and every pair meeting face to face (the "
                 "last tried at t = "
              << tried_time << " s)";
      throw std::invalid_argument(message.str());
    }
  }
  for (std::size_t i = 0; i < size; ++i) polyhedra[i] = cleanPolyhedron(polyhedra[i]);
  Corridor result(std::move(polyhedra));
  const CorridorValidation validation = validateCorridor(result, reference);
  if (!validation.covered()) {
    std::ostringstream message;
    message << "face_handovers: cutting the polyhedra at their hand-overs leaves the reference "
               "uncovered from t = "
            << validation.gaps.front().begin << " s to " << validation.gaps.front().end
            << " s (between two check points 1 ms apart)";
    throw std::invalid_argument(message.str());
  }
  return result;
}

}  // namespace cmpcc::planning
