#pragma once
/// @file
/// Procedural corridors: a chain of oriented boxes, one per chord of a sampled path, for test
/// tracks and examples.

#include <Eigen/Core>
#include <vector>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/geometry/polyhedron.hpp"

namespace cmpcc {

/// Shape of the box around one chord, in the chord frame: t along the chord, l = z x t
/// normalised (lateral, horizontal; x x t if the chord is vertical), u = t x l (up-ish).
struct ChordBoxShape {
  double half_width = 0.5;    ///< m, along l
  double half_height = 0.35;  ///< m, along u
  /// m, how far the box reaches past each chord end along t, so that consecutive boxes
  /// overlap around their shared sample. Default 0.3.
  double margin = 0.3;
  /// m, cut of each of the 4 edges parallel to the chord (each cut removes a right isosceles
  /// prism with legs of this length); 0 keeps the edges. Adds 4 faces.
  double edge_chamfer = 0.0;
  /// m, cut of the 4 edges where the end faces meet the top and bottom faces; adds 4 faces.
  double end_chamfer = 0.0;

  /// Throws std::invalid_argument unless the half sizes and margin are positive and finite and
  /// each chamfer is in [0, the smaller of the two sizes it cuts).
  void validate() const;
};

/// The box around the chord from `from` to `to` (distinct points, m). Faces in the order +t,
/// -t, +l, -l, +u, -u, then edge chamfers (+l+u, -l+u, -l-u, +l-u), then end chamfers
/// (+t+u, +t-u, -t+u, -t-u), present only when non-zero. Throws std::invalid_argument on
/// coincident points or an invalid shape.
Polyhedron chordBox(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                    const ChordBoxShape& shape);

/// One box per consecutive pair of `points` (and, when `closed`, one from the last point back
/// to the first), all of the same shape. Throws std::invalid_argument on fewer than 2 points,
/// coincident consecutive points or an invalid shape.
Corridor corridorAroundPath(const std::vector<Eigen::Vector3d>& points, const ChordBoxShape& shape,
                            bool closed = false);

/// As above with one shape per chord (`shapes.size()` = number of chords).
Corridor corridorAroundPath(const std::vector<Eigen::Vector3d>& points,
                            const std::vector<ChordBoxShape>& shapes, bool closed = false);

}  // namespace cmpcc
