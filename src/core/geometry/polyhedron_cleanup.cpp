#include "cmpcc/geometry/polyhedron_cleanup.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cmpcc/geometry/chebyshev_center.hpp"
#include "cmpcc/geometry/linear_program.hpp"

namespace cmpcc {

namespace {

void requireTolerance(double value, const char* name) {
  if (!std::isfinite(value) || value < 0.0) {
    std::ostringstream message;
    message << "CleanupSettings: " << name << " must be finite and >= 0 (got " << value << ")";
    throw std::invalid_argument(message.str());
  }
}

std::string faceList(const std::vector<Eigen::Index>& faces,
                     const std::vector<Eigen::Index>& original_index) {
  std::ostringstream text;
  for (std::size_t k = 0; k < faces.size(); ++k) {
    text << (k == 0 ? "" : ", ") << original_index[static_cast<std::size_t>(faces[k])];
  }
  return text.str();
}

// Maximises direction . x over the faces listed in `rows`.
LpResult maximizeOver(const Polyhedron::Normals& normals, const Eigen::VectorXd& offsets,
                      const std::vector<Eigen::Index>& rows, const Eigen::Vector3d& direction) {
  Eigen::MatrixXd A(static_cast<Eigen::Index>(rows.size()), 3);
  Eigen::VectorXd b(A.rows());
  for (Eigen::Index k = 0; k < A.rows(); ++k) {
    A.row(k) = normals.row(rows[static_cast<std::size_t>(k)]);
    b(k) = offsets(rows[static_cast<std::size_t>(k)]);
  }
  return maximizeLinear(A, b, direction);
}

}  // namespace

void CleanupSettings::validate() const {
  requireTolerance(duplicate_tolerance, "duplicate_tolerance");
  requireTolerance(redundancy_tolerance, "redundancy_tolerance");
  requireTolerance(min_radius, "min_radius");
  requireTolerance(snap_tolerance, "snap_tolerance");
}

bool isBounded(const Polyhedron& polyhedron) {
  std::vector<Eigen::Index> rows;
  for (Eigen::Index face = 0; face < polyhedron.faceCount(); ++face) rows.push_back(face);
  // Bounded above and below along every axis means inside a box.
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      const Eigen::Vector3d direction = sign * Eigen::Vector3d::Unit(axis);
      const LpResult lp = maximizeOver(polyhedron.normals(), polyhedron.offsets(), rows, direction);
      if (lp.status != LpStatus::optimal) return false;
    }
  }
  return true;
}

Polyhedron cleanPolyhedron(const Polyhedron& polyhedron, const CleanupSettings& settings,
                           CleanupReport* report) {
  settings.validate();
  CleanupReport local;
  CleanupReport& out = report != nullptr ? *report : local;
  out = CleanupReport{};

  // Snap round-off components to zero (this also turns -0.0 into +0.0), then renormalise.
  Polyhedron::Normals normals = polyhedron.normals();
  Eigen::VectorXd offsets = polyhedron.offsets();
  for (Eigen::Index face = 0; face < normals.rows(); ++face) {
    for (int axis = 0; axis < 3; ++axis) {
      if (std::abs(normals(face, axis)) < settings.snap_tolerance) normals(face, axis) = 0.0;
    }
    if (std::abs(offsets(face)) < settings.snap_tolerance) offsets(face) = 0.0;
  }
  const Polyhedron snapped(normals, offsets);

  // Duplicates: keep the first copy.
  std::vector<Eigen::Index> unique;
  for (Eigen::Index face = 0; face < snapped.faceCount(); ++face) {
    bool duplicate = false;
    for (Eigen::Index kept : unique) {
      if ((snapped.normal(face) - snapped.normal(kept)).cwiseAbs().maxCoeff() <=
              settings.duplicate_tolerance &&
          std::abs(snapped.offset(face) - snapped.offset(kept)) <= settings.duplicate_tolerance) {
        duplicate = true;
        break;
      }
    }
    if (duplicate) {
      out.duplicate_faces.push_back(face);
    } else {
      unique.push_back(face);
    }
  }
  Polyhedron::Normals unique_normals(static_cast<Eigen::Index>(unique.size()), 3);
  Eigen::VectorXd unique_offsets(unique_normals.rows());
  for (std::size_t k = 0; k < unique.size(); ++k) {
    unique_normals.row(static_cast<Eigen::Index>(k)) = snapped.normals().row(unique[k]);
    unique_offsets(static_cast<Eigen::Index>(k)) = snapped.offset(unique[k]);
  }
  const Polyhedron deduplicated(unique_normals, unique_offsets);

  if (deduplicated.faceCount() < 4) {
    throw std::invalid_argument("unbounded: " + std::to_string(deduplicated.faceCount()) +
                                " distinct faces cannot enclose a volume (at least 4 needed)");
  }
  const ChebyshevBall ball = chebyshevCenter(deduplicated);
  if (ball.status == LpStatus::unbounded) {
    throw std::invalid_argument("unbounded: balls of any radius fit inside");
  }
  if (ball.status != LpStatus::optimal) {
    throw std::invalid_argument(std::string("Chebyshev centre LP failed: ") +
                                toString(ball.status));
  }
  std::ostringstream radius_text;
  radius_text << ball.radius;
  if (ball.radius < -settings.min_radius) {
    throw std::invalid_argument("empty: faces " + faceList(ball.touching_faces, unique) +
                                " have no common point (Chebyshev radius " + radius_text.str() +
                                " m)");
  }
  if (ball.radius <= settings.min_radius) {
    throw std::invalid_argument("flat: faces " + faceList(ball.touching_faces, unique) +
                                " leave no interior (Chebyshev radius " + radius_text.str() +
                                " m)");
  }
  static const char* const kAxisNames[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  std::vector<Eigen::Index> all;
  for (Eigen::Index face = 0; face < deduplicated.faceCount(); ++face) all.push_back(face);
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d direction = (k % 2 == 0 ? 1.0 : -1.0) * Eigen::Vector3d::Unit(k / 2);
    const LpResult lp =
        maximizeOver(deduplicated.normals(), deduplicated.offsets(), all, direction);
    if (lp.status != LpStatus::optimal) {
      throw std::invalid_argument(std::string("unbounded: extends without limit along ") +
                                  kAxisNames[k]);
    }
  }

  // Redundant faces, one at a time against the faces still kept, so that of two faces that
  // make each other redundant only one goes.
  std::vector<Eigen::Index> kept = all;
  for (Eigen::Index face = 0; face < deduplicated.faceCount(); ++face) {
    std::vector<Eigen::Index> others;
    for (Eigen::Index k : kept) {
      if (k != face) others.push_back(k);
    }
    const LpResult lp = maximizeOver(deduplicated.normals(), deduplicated.offsets(), others,
                                     deduplicated.normal(face));
    if (lp.status == LpStatus::optimal &&
        lp.value <= deduplicated.offset(face) + settings.redundancy_tolerance) {
      out.redundant_faces.push_back(unique[static_cast<std::size_t>(face)]);
      kept = others;
    }
  }

  Polyhedron::Normals clean_normals(static_cast<Eigen::Index>(kept.size()), 3);
  Eigen::VectorXd clean_offsets(clean_normals.rows());
  for (std::size_t k = 0; k < kept.size(); ++k) {
    clean_normals.row(static_cast<Eigen::Index>(k)) = deduplicated.normals().row(kept[k]);
    clean_offsets(static_cast<Eigen::Index>(k)) = deduplicated.offset(kept[k]);
    out.kept_faces.push_back(unique[static_cast<std::size_t>(kept[k])]);
  }
  out.chebyshev_radius = ball.radius;
  out.chebyshev_center = ball.center;
  return Polyhedron(clean_normals, clean_offsets);
}

}  // namespace cmpcc
