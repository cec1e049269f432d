#include "cmpcc/planning/taught_polyline.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cmpcc/core/number_text.hpp"

namespace cmpcc::planning {

TaughtPolyline::TaughtPolyline(const TaughtPath& path) : closed_(path.closed) {
  for (std::size_t i = 0; i < path.waypoints.size(); ++i) {
    const Eigen::Vector3d& waypoint = path.waypoints[i];
    if (!waypoint.allFinite()) {
      throw std::invalid_argument("path.waypoints[" + std::to_string(i) + "] is not finite");
    }
    if (!vertices_.empty() && (waypoint - vertices_.back()).norm() <= kRepeatedWaypointTolerance)
      continue;
    vertices_.push_back(waypoint);
  }
  if (closed_ && vertices_.size() > 1 &&
      (vertices_.back() - vertices_.front()).norm() <= kRepeatedWaypointTolerance) {
    vertices_.pop_back();
  }
  const std::size_t needed = closed_ ? 3 : 2;
  if (vertices_.size() < needed) {
    throw std::invalid_argument("path.waypoints: " + std::to_string(vertices_.size()) +
                                " distinct waypoints; a" +
                                std::string(closed_ ? " closed" : "n open") +
                                " path needs at least " + std::to_string(needed));
  }
  vertex_arc_.push_back(0.0);
  const std::size_t segments = closed_ ? vertices_.size() : vertices_.size() - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    vertex_arc_.push_back(vertex_arc_.back() + (segmentEnd(i) - vertices_[i]).norm());
  }
}

Eigen::Vector3d TaughtPolyline::segmentEnd(std::size_t segment) const {
  return vertices_[(segment + 1) % vertices_.size()];
}

std::size_t TaughtPolyline::segmentAt(double s) const {
  const auto upper = std::upper_bound(vertex_arc_.begin(), vertex_arc_.end(), s);
  const std::size_t index =
      upper == vertex_arc_.begin() ? 0 : static_cast<std::size_t>(upper - vertex_arc_.begin()) - 1;
  return std::min(index, segmentCount() - 1);
}

Eigen::Vector3d TaughtPolyline::point(double s) const {
  if (closed_) {
    s = std::fmod(s, length());
    if (s < 0.0) s += length();
  } else {
    s = std::clamp(s, 0.0, length());
  }
  const std::size_t segment = segmentAt(s);
  const double begin = vertex_arc_[segment];
  const double span = vertex_arc_[segment + 1] - begin;
  const double fraction = std::clamp((s - begin) / span, 0.0, 1.0);
  return vertices_[segment] + fraction * (segmentEnd(segment) - vertices_[segment]);
}

Eigen::Vector3d TaughtPolyline::direction(double s) const {
  if (closed_) {
    s = std::fmod(s, length());
    if (s < 0.0) s += length();
  }
  const std::size_t segment = segmentAt(std::clamp(s, 0.0, length()));
  return (segmentEnd(segment) - vertices_[segment]).normalized();
}

std::vector<double> TaughtPolyline::sampleArcs(double step) const {
  if (!(step > 0.0) || !std::isfinite(step)) {
    throw std::invalid_argument("TaughtPolyline::sampleArcs: step = " + shortestNumberText(step) +
                                ": must be positive and finite");
  }
  std::vector<double> arcs;
  for (std::size_t segment = 0; segment < segmentCount(); ++segment) {
    const double begin = vertex_arc_[segment];
    const double span = vertex_arc_[segment + 1] - begin;
    const int pieces = std::max(1, static_cast<int>(std::ceil(span / step - 1e-9)));
    for (int i = 0; i < pieces; ++i) arcs.push_back(begin + span * i / pieces);
  }
  arcs.push_back(length());
  return arcs;
}

}  // namespace cmpcc::planning
