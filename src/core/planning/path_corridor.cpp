#include "cmpcc/planning/path_corridor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "cmpcc/geometry/chebyshev_center.hpp"
#include "cmpcc/geometry/polyhedron_distance.hpp"
#include "cmpcc/planning/box_corridor.hpp"
#include "cmpcc/planning/polyhedron_corridor.hpp"

namespace cmpcc::planning {
namespace {

std::string pointText(const Eigen::Vector3d& p) {
  std::ostringstream text;
  text << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return text.str();
}

AxisBox cubeAround(const Eigen::Vector3d& center, double half) {
  const Eigen::Vector3d h = Eigen::Vector3d::Constant(half);
  return {center - h, center + h};
}

class ChainBuilder {
 public:
  ChainBuilder(const InflatedObstacles& obstacles, const TaughtPolyline& path,
               const PathCorridorSettings& settings)
      : obstacles_(obstacles), path_(path), settings_(settings) {
    arcs_ = path.sampleArcs(settings.sample_step);
    lap_samples_ = arcs_.size() - 1;  // index of the sample at the path's end
    if (path.closed()) {
      // A second lap, so the last polyhedra can be seeded across the seam.
      const std::size_t first_lap = arcs_.size();
      for (std::size_t j = 1; j < first_lap; ++j) arcs_.push_back(arcs_[j] + path.length());
    }
    for (double arc : arcs_) points_.push_back(path.point(arc));
    for (std::size_t j = 0; j <= lap_samples_; ++j) checkFree(j);
  }

  PathCorridor build() {
    PathCorridor result;
    std::vector<Polyhedron> polyhedra;
    std::vector<std::size_t> seed_begin;
    std::vector<std::size_t> exit_index;
    const double r0 = settings_.min_overlap;
    const std::size_t count = arcs_.size();
    std::size_t j0 = 0;
    while (true) {
      // Seed: the path from j0 forward, as far as its bounding box grown by min_overlap stays
      // free and within the size limit. Every seed sample then has a min_overlap ball inside.
      AxisBox seed = cubeAround(points_[j0], r0);
      if (!obstacles_.isBoxFree(seed)) {
        std::ostringstream message;
        message << "the free space around the path point " << pointText(points_[j0])
                << " (arc length " << wrappedArc(j0) << " m) is narrower than min_overlap = " << r0
                << " m: clearance to " << obstacles_.nearestObstacle(points_[j0]) << " is "
                << obstacles_.clearance(points_[j0]) << " m beyond vehicle_radius";
        throw std::invalid_argument(message.str());
      }
      std::size_t j1 = j0;
      while (j1 + 1 < count) {
        AxisBox candidate = seed;
        candidate.lower = candidate.lower.cwiseMin(points_[j1 + 1] - Eigen::Vector3d::Constant(r0));
        candidate.upper = candidate.upper.cwiseMax(points_[j1 + 1] + Eigen::Vector3d::Constant(r0));
        if ((candidate.halfExtent().array() > settings_.max_half_size).any()) break;
        if (!obstacles_.isBoxFree(candidate)) break;
        seed = candidate;
        ++j1;
      }
      Polyhedron polyhedron = grow(seed, j0, j1);
      std::size_t exit = j1 + 1;
      while (exit < count && polyhedron.contains(points_[exit], 1e-9)) ++exit;
      polyhedra.push_back(polyhedron);
      seed_begin.push_back(j0);
      exit_index.push_back(exit);
      // An open chain ends with a polyhedron holding a min_overlap ball around the last
      // waypoint, so the reference can come to rest there with room to spare.
      if (!path_.closed() && exit == count &&
          distanceToBoundary(polyhedron, points_.back()) >= r0 - 1e-12)
        break;
      if (path_.closed() && exit > lap_samples_ && polyhedra.size() > 1 &&
          distanceToBoundary(polyhedron, points_[lap_samples_]) >= r0 - 1e-12 &&
          chebyshevCenterOfIntersection(polyhedron, polyhedra.front()).radius >= r0 - 1e-9) {
        break;
      }
      // Next seed: the farthest sample before the exit with a ball of kDeepOverlap * min_overlap
      // inside this polyhedron, if that is not behind this seed's end; else the farthest with a
      // min_overlap ball. The next polyhedron contains that ball, so the two overlap by it. A
      // deeper overlap leaves the reference more room (and time) to pass from one to the next.
      constexpr double kDeepOverlap = 3.0;
      std::size_t next = j0;
      for (double depth : {kDeepOverlap * r0, r0}) {
        for (std::size_t j = exit; j-- > j0 + 1;) {
          if (distanceToBoundary(polyhedron, points_[j]) >= depth - 1e-12) {
            next = j;
            break;
          }
        }
        // A deep seed must still be at least halfway along the stretch this polyhedron covers,
        // so that the chain keeps moving on.
        if (next > j0 && arcs_[next] - arcs_[j0] >= 0.5 * (arcs_[exit - 1] - arcs_[j0])) break;
      }
      if (next == j0 || next + 1 >= count) {
        std::ostringstream message;
        const Eigen::Vector3d& stuck = points_[std::min(exit, count - 1)];
        message << "the corridor cannot cover the path beyond " << pointText(points_[j0])
                << " (arc length " << wrappedArc(j0)
                << " m): no polyhedron grown there reaches along the path with a "
                << "min_overlap = " << r0 << " m ball inside; the first point left out, "
                << pointText(stuck) << ", has a clearance of " << obstacles_.clearance(stuck)
                << " m beyond vehicle_radius to " << obstacles_.nearestObstacle(stuck);
        throw std::invalid_argument(message.str());
      }
      j0 = next;
    }
    // Handover from i to i + 1 at the sample deepest inside both.
    const std::size_t n = polyhedra.size();
    const std::size_t pairs = path_.closed() ? n : n - 1;
    std::size_t previous_handover = 0;
    for (std::size_t i = 0; i < pairs; ++i) {
      const std::size_t following = (i + 1) % n;
      const Polyhedron& a = polyhedra[i];
      const Polyhedron& b = polyhedra[following];
      std::size_t first = following == 0 ? seed_begin[i] : seed_begin[following];
      // Handovers must come in path order.
      if (i > 0) first = std::max(first, previous_handover + 1);
      double best = -std::numeric_limits<double>::infinity();
      std::size_t best_index = first;
      for (std::size_t j = first; j < exit_index[i]; ++j) {
        const Eigen::Vector3d& p = points_[j];
        const double depth = std::min(distanceToBoundary(a, p), distanceToBoundary(b, p));
        if (depth > best) {
          best = depth;
          best_index = j;
        }
      }
      previous_handover = best_index;
      result.handover_arc.push_back(arcs_[best_index]);
    }
    for (std::size_t j : seed_begin) result.seed_arc.push_back(arcs_[j]);
    result.corridor = Corridor(std::move(polyhedra));
    return result;
  }

 private:
  double wrappedArc(std::size_t j) const {
    return path_.closed() ? std::fmod(arcs_[j], path_.length()) : arcs_[j];
  }

  void checkFree(std::size_t j) const {
    const Eigen::Vector3d& p = points_[j];
    if (!obstacles_.freeBounds().contains(p)) {
      std::ostringstream message;
      message << "the path leaves the world bounds (shrunk by vehicle_radius = "
              << obstacles_.radius() << " m) at " << pointText(p) << " (arc length "
              << wrappedArc(j) << " m)";
      throw std::invalid_argument(message.str());
    }
    if (!obstacles_.isPointFree(p)) {
      std::ostringstream message;
      message << "the path passes through " << obstacles_.nearestObstacle(p)
              << " inflated by vehicle_radius = " << obstacles_.radius() << " m at " << pointText(p)
              << " (arc length " << wrappedArc(j) << " m, clearance " << obstacles_.clearance(p)
              << " m)";
      throw std::invalid_argument(message.str());
    }
  }

  Polyhedron grow(const AxisBox& seed, std::size_t j0, std::size_t j1) const {
    if (settings_.kind == CorridorKind::box) {
      BoxGrowthSettings growth;
      growth.max_half_size = settings_.max_half_size;
      growth.step = settings_.growth_step;
      return growBox(obstacles_, seed, growth).toPolyhedron();
    }
    PolyhedronGrowthSettings growth;
    growth.max_half_size = settings_.max_half_size;
    const std::vector<Eigen::Vector3d> seed_points(
        points_.begin() + static_cast<std::ptrdiff_t>(j0),
        points_.begin() + static_cast<std::ptrdiff_t>(j1) + 1);
    return growPolyhedron(obstacles_, seed, seed_points, growth);
  }

  const InflatedObstacles& obstacles_;
  const TaughtPolyline& path_;
  PathCorridorSettings settings_;
  std::vector<double> arcs_;
  std::vector<Eigen::Vector3d> points_;
  std::size_t lap_samples_ = 0;
};

}  // namespace

PathCorridor buildPathCorridor(const InflatedObstacles& obstacles, const TaughtPolyline& path,
                               const PathCorridorSettings& settings) {
  return ChainBuilder(obstacles, path, settings).build();
}

std::size_t activePolyhedron(const PathCorridor& corridor, double arc, double path_length,
                             bool closed) {
  const std::vector<double>& handovers = corridor.handover_arc;
  const std::size_t n = corridor.corridor.size();
  if (!closed) {
    return static_cast<std::size_t>(std::upper_bound(handovers.begin(), handovers.end(), arc) -
                                    handovers.begin());
  }
  arc = std::fmod(arc, path_length);
  if (arc < 0.0) arc += path_length;
  // The last handover at or before `arc` among the handovers unrolled one lap either way.
  double best = -std::numeric_limits<double>::infinity();
  std::size_t best_index = n - 1;
  for (int lap = -1; lap <= 1; ++lap) {
    for (std::size_t i = 0; i < handovers.size(); ++i) {
      const double h = handovers[i] + lap * path_length;
      if (h <= arc && h > best) {
        best = h;
        best_index = i;
      }
    }
  }
  return (best_index + 1) % n;
}

}  // namespace cmpcc::planning
