#pragma once
/// @file
/// Cleaning and validation of an H-representation: duplicated and redundant faces removed;
/// empty, flat or unbounded polyhedra rejected. Every loader passes its polyhedra through here.

#include <Eigen/Core>
#include <vector>

#include "cmpcc/geometry/polyhedron.hpp"

namespace cmpcc {

struct CleanupSettings {
  /// Two faces are duplicates when their unit normals agree componentwise and their offsets
  /// agree within this (unitless for normals, m for offsets). Default 1e-9.
  double duplicate_tolerance = 1e-9;
  /// A face is redundant when the polyhedron without it does not reach beyond its plane by
  /// more than this (m). Default 1e-9.
  double redundancy_tolerance = 1e-9;
  /// The polyhedron must contain a ball of radius greater than this (m), else it is empty
  /// (radius < -min_radius) or flat. Default 1e-6.
  double min_radius = 1e-6;
  /// Normal components of magnitude below this are set to zero before renormalising (they are
  /// round-off from the tools that wrote the file: 2.2e-16 and the like). Default 1e-12.
  double snap_tolerance = 1e-12;

  /// Throws std::invalid_argument when a tolerance is negative or not finite.
  void validate() const;
};

/// What cleanPolyhedron removed, by face index of its input.
struct CleanupReport {
  std::vector<Eigen::Index> duplicate_faces;
  std::vector<Eigen::Index> redundant_faces;
  /// For each face of the cleaned polyhedron, its index in the input.
  std::vector<Eigen::Index> kept_faces;
  double chebyshev_radius = 0.0;  ///< m
  Eigen::Vector3d chebyshev_center = Eigen::Vector3d::Zero();
};

/// Returns the polyhedron with duplicated faces (later copy dropped) and redundant faces
/// removed, faces kept in input order. Throws std::invalid_argument whose message starts with
/// "empty", "flat" or "unbounded" (then names the faces or direction responsible) when the
/// polyhedron has no interior or is not bounded. `report`, when given, receives the details.
Polyhedron cleanPolyhedron(const Polyhedron& polyhedron, const CleanupSettings& settings = {},
                           CleanupReport* report = nullptr);

/// True when the polyhedron lies within some finite box. Assumes it is not empty.
bool isBounded(const Polyhedron& polyhedron);

}  // namespace cmpcc
