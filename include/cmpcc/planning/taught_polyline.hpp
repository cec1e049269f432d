#pragma once
/// @file
/// A taught path as a polyline parametrised by arc length, with repeated waypoints removed.

#include <Eigen/Core>
#include <vector>

#include "cmpcc/planning/world.hpp"

namespace cmpcc::planning {

/// Consecutive waypoints closer than this (m) are one waypoint (a repeated waypoint, a
/// zero-length segment); for a closed path the last waypoint repeating the first is dropped.
inline constexpr double kRepeatedWaypointTolerance = 1e-9;

class TaughtPolyline {
 public:
  /// Throws std::invalid_argument on a non-finite waypoint (naming path.waypoints[i]) or fewer
  /// than 2 distinct waypoints (3 for a closed path).
  explicit TaughtPolyline(const TaughtPath& path);

  bool closed() const { return closed_; }
  /// The distinct waypoints (a closed path does not repeat the first at the end).
  const std::vector<Eigen::Vector3d>& vertices() const { return vertices_; }
  /// Arc length at each vertex, plus the total length at the end (closed: back at vertex 0).
  const std::vector<double>& vertexArc() const { return vertex_arc_; }
  double length() const { return vertex_arc_.back(); }
  std::size_t segmentCount() const { return vertex_arc_.size() - 1; }

  /// The point at arc length s: clamped to [0, length] (open), wrapped modulo length (closed).
  Eigen::Vector3d point(double s) const;
  /// Unit direction of the segment holding arc length s.
  Eigen::Vector3d direction(double s) const;

  /// Arc lengths of samples at most `step` apart along every segment, every vertex included
  /// (so the chord between two consecutive samples lies on the path), from 0 to length().
  std::vector<double> sampleArcs(double step) const;

 private:
  std::size_t segmentAt(double s) const;
  Eigen::Vector3d segmentEnd(std::size_t segment) const;

  bool closed_ = false;
  std::vector<Eigen::Vector3d> vertices_;
  std::vector<double> vertex_arc_;
};

}  // namespace cmpcc::planning
