#include "cmpcc/planning/global_planner.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/planning/face_cut.hpp"
#include "cmpcc/planning/obstacle_inflation.hpp"
#include "cmpcc/planning/path_corridor.hpp"
#include "cmpcc/planning/reference_optimizer.hpp"
#include "cmpcc/planning/taught_polyline.hpp"

namespace cmpcc::planning {

PlannedTrack planTrack(const World& world, const TaughtPath& path,
                       const PlannerSettings& settings) {
  settings.validate();
  const InflatedObstacles obstacles(world, settings.vehicle_radius);
  // Name the waypoint itself (by its index in the input) before the polyline drops repeats.
  for (std::size_t i = 0; i < path.waypoints.size(); ++i) {
    const Eigen::Vector3d& waypoint = path.waypoints[i];
    if (!waypoint.allFinite())
      throw std::invalid_argument("path.waypoints[" + std::to_string(i) + "] is not finite");
    std::ostringstream where;
    where << "path.waypoints[" << i << "] = (" << waypoint.x() << ", " << waypoint.y() << ", "
          << waypoint.z() << ")";
    if (!obstacles.freeBounds().contains(waypoint)) {
      throw std::invalid_argument(where.str() +
                                  " is outside the world bounds shrunk by vehicle_radius = " +
                                  shortestNumberText(settings.vehicle_radius) + " m");
    }
    if (!obstacles.isPointFree(waypoint)) {
      throw std::invalid_argument(
          where.str() + " is inside " + obstacles.nearestObstacle(waypoint) +
          " inflated by vehicle_radius = " + shortestNumberText(settings.vehicle_radius) + " m");
    }
  }
  const TaughtPolyline polyline(path);
  PathCorridorSettings corridor_settings;
  corridor_settings.kind = settings.corridor_kind;
  corridor_settings.max_half_size = settings.max_half_size;
  corridor_settings.min_overlap = settings.min_overlap;
  const PathCorridor corridor = buildPathCorridor(obstacles, polyline, corridor_settings);
  ReferenceSettings reference_settings;
  reference_settings.max_speed = settings.max_speed;
  reference_settings.max_acceleration = settings.max_acceleration;
  reference_settings.dt = settings.dt;
  PlannedTrack planned{corridor.corridor, optimizeReference(corridor, polyline, reference_settings),
                       std::nullopt};
  if (settings.face_handovers) {
    planned.corridor =
        cutToFaceHandovers(planned.corridor, planned.reference, settings.corridor_kind);
  }
  if (settings.separate_time_profile) {
    TimeProfileSettings profile_settings;
    profile_settings.max_speed = settings.max_speed;
    profile_settings.max_acceleration = settings.max_acceleration;
    planned.time_profile = optimizeTimeProfile(planned.reference, profile_settings);
  }
  return planned;
}

}  // namespace cmpcc::planning
