#pragma once
// A procedural test track for controller tests: the example figure-eight lap
// p(t) = (4 sin(w t), 2 sin(2 w t), 1.5 + 0.5 cos(w t)), w = 2 pi / 20, as quintic Hermite
// pieces, with a chain of oriented boxes around it as the corridor.

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/trajectory/interpolation.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::test {

struct FigureEight {
  static constexpr double kLap = 20.0;
  static double omega() { return 2.0 * M_PI / kLap; }
  static Eigen::Vector3d position(double t) {
    const double w = omega();
    return {4.0 * std::sin(w * t), 2.0 * std::sin(2.0 * w * t), 1.5 + 0.5 * std::cos(w * t)};
  }
  static Eigen::Vector3d velocity(double t) {
    const double w = omega();
    return {4.0 * w * std::cos(w * t), 4.0 * w * std::cos(2.0 * w * t), -0.5 * w * std::sin(w * t)};
  }
  static Eigen::Vector3d acceleration(double t) {
    const double w = omega();
    return {-4.0 * w * w * std::sin(w * t), -8.0 * w * w * std::sin(2.0 * w * t),
            -0.5 * w * w * std::cos(w * t)};
  }
};

inline Trajectory figureEightTrajectory(int segments = 80) {
  std::vector<PolynomialSegment> pieces;
  const double step = FigureEight::kLap / segments;
  for (int i = 0; i < segments; ++i) {
    const double t0 = i * step;
    const double t1 = (i + 1) * step;
    pieces.push_back(quinticHermiteSegment(
        step, FigureEight::position(t0), FigureEight::velocity(t0), FigureEight::acceleration(t0),
        FigureEight::position(t1), FigureEight::velocity(t1), FigureEight::acceleration(t1)));
  }
  return Trajectory(0.0, pieces, TrajectoryTopology::closed);
}

// One oriented box per chord of the lap sampled every `chord_time` s: long axis along the
// chord (extended by `margin` at both ends so consecutive boxes overlap), lateral half-width
// and vertical half-height around it.
inline Corridor figureEightCorridor(double chord_time = 0.5, double half_width = 0.5,
                                    double half_height = 0.35, double margin = 0.3) {
  std::vector<Polyhedron> boxes;
  const int chords = static_cast<int>(std::lround(FigureEight::kLap / chord_time));
  for (int i = 0; i < chords; ++i) {
    const Eigen::Vector3d a = FigureEight::position(i * chord_time);
    const Eigen::Vector3d b = FigureEight::position((i + 1) * chord_time);
    const Eigen::Vector3d centre = 0.5 * (a + b);
    const Eigen::Vector3d along = (b - a).normalized();
    const Eigen::Vector3d lateral = along.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d up = lateral.cross(along);
    const double half_length = 0.5 * (b - a).norm() + margin;
    Polyhedron::Normals normals(6, 3);
    Eigen::VectorXd offsets(6);
    const Eigen::Vector3d axes[3] = {along, lateral, up};
    const double half[3] = {half_length, half_width, half_height};
    for (int axis = 0; axis < 3; ++axis) {
      normals.row(2 * axis) = axes[axis].transpose();
      offsets(2 * axis) = axes[axis].dot(centre) + half[axis];
      normals.row(2 * axis + 1) = -axes[axis].transpose();
      offsets(2 * axis + 1) = -axes[axis].dot(centre) + half[axis];
    }
    boxes.emplace_back(normals, offsets);
  }
  return Corridor(boxes);
}

// Largest margin by which `point` is inside some polyhedron (> 0 inside, m).
inline double corridorClearance(const Corridor& corridor, const Eigen::Vector3d& point) {
  double best = -1e300;
  for (const Polyhedron& polyhedron : corridor.polyhedra()) {
    best = std::max(best, -polyhedron.signedDistance(point));
  }
  return best;
}

}  // namespace cmpcc::test
