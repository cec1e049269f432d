#pragma once
/// @file
/// A convex polyhedron in H-representation: { x : n_i . x <= d_i } with unit outward normals n_i.

#include <Eigen/Core>

namespace cmpcc {

/// Face normals are stored one per row (unit length), offsets d_i alongside.
/// Construction normalises each row; it does not remove redundant faces or check the interior:
/// see geometry/polyhedron_cleanup.hpp for cleaning and validation.
class Polyhedron {
 public:
  using Normals = Eigen::Matrix<double, Eigen::Dynamic, 3>;

  Polyhedron() = default;
  /// Rows of `normals` need not be unit; each row and its offset are scaled together.
  /// Throws std::invalid_argument on mismatched sizes, non-finite data or a zero normal.
  Polyhedron(const Normals& normals, const Eigen::VectorXd& offsets);

  Eigen::Index faceCount() const { return normals_.rows(); }
  const Normals& normals() const { return normals_; }
  const Eigen::VectorXd& offsets() const { return offsets_; }
  Eigen::Vector3d normal(Eigen::Index face) const { return normals_.row(face).transpose(); }
  double offset(Eigen::Index face) const { return offsets_(face); }

  /// max_i (n_i . x - d_i): negative inside, zero on the boundary, positive outside.
  /// For an inside point its negation is the distance to the boundary.
  double signedDistance(const Eigen::Vector3d& point) const;
  /// True when every face holds within `tolerance` (m): n_i . x <= d_i + tolerance.
  bool contains(const Eigen::Vector3d& point, double tolerance = 0.0) const;

  /// Overwrites one existing face in place, normalising it like the constructor, without
  /// allocating: polyhedra of a fixed face count refilled every control step. Returns false
  /// (and changes nothing) for a face out of range, a non-finite or a zero normal.
  bool setFace(Eigen::Index face, const Eigen::Vector3d& normal, double offset);

 private:
  Normals normals_;
  Eigen::VectorXd offsets_;
};

}  // namespace cmpcc
