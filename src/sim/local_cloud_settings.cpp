#include "cmpcc/sim/local_cloud_settings.hpp"

namespace cmpcc::sim {
namespace {

using S = LocalCloudSettings;

constexpr SettingField<S> kFields[] = {
    realSetting<S>("known_map_band", &S::known_map_band, "m", closedRange(0.0, 1.0),
                   "Intersected mode: returns this close to a mapped solid or the floor are left "
                   "out of the local cloud (the global corridor bounds them); 0 keeps them. "
                   "Above the range noise, below the room the planner leaves beside obstacles."),
    realSetting<S>("obstacle_speed", &S::obstacle_speed, "m/s", closedRange(0.0, 10.0),
                   "Fastest unmapped obstacle the local corridor's clearance covers: the cutter's "
                   "robot_radius = vehicle_radius + obstacle_speed x (1 / rate + latency)."),
    flagSetting<S>("match_robot_radius", &S::match_robot_radius,
                   "Set the cutter's robot_radius by the obstacle_speed rule (false: keep "
                   "local_corridor.robot_radius)."),
    flagSetting<S>("steer_within_allowance", &S::steer_within_allowance,
                   "With match_robot_radius: the cutter's fallback_robot_radius is the vehicle's "
                   "radius, so a vehicle inside the allowance for the points' motion steers away "
                   "keeping its own size (false, default: it holds position)."),
    realSetting<S>("prediction_time", &S::prediction_time, "s", closedRange(0.0, 10.0),
                   "Intersected mode: a cluster of returns moving faster than moving_speed is "
                   "swept along its velocity this far ahead (0: no tracking); about the "
                   "horizon's length."),
    flagSetting<S>("moving_obstacles", &S::moving_obstacles,
                   "Intersected mode: clusters are tracked, and a moving one is handed to the "
                   "controller as a ball with its velocity (each stage kept clear of where it "
                   "will be then) instead of being swept into the cloud along its path; false "
                   "(default) sweeps."),
    realSetting<S>("cluster_distance", &S::cluster_distance, "m", closedRange(0.05, 5.0),
                   "Returns closer than this belong to one cluster (one obstacle)."),
    realSetting<S>("moving_speed", &S::moving_speed, "m/s", closedRange(0.0, 10.0),
                   "A cluster whose centroid moves faster than this from one scan to the next is "
                   "swept; slower is the drift of a static obstacle's visible side."),
    integerSetting<S>("accumulated_scans", &S::accumulated_scans, closedRange(1, 100),
                      "Intersected mode: the cloud holds the returns of clusters that do not "
                      "move from this many latest scans (what was seen from afar and is below "
                      "the lowest ray near it still counts); moving ones from the latest only."),
};

}  // namespace

SettingFields<LocalCloudSettings> localCloudSettingFields() {
  return {kFields, sizeof(kFields) / sizeof(kFields[0])};
}

void LocalCloudSettings::validate() const {
  checkSettingFields(localCloudSettingFields(), *this, "LocalCloudSettings.");
}

}  // namespace cmpcc::sim
