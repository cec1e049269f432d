// PlannerSettings::validate apart from the planner, so that the scenario file reader (and its
// fuzz target) can check planner settings without linking the planner.
#include <stdexcept>
#include <string>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/planning/global_planner.hpp"

namespace cmpcc::planning {
namespace {

using S = PlannerSettings;

// The ranges bound what a plan can cost on a world of a few tens of metres (the built-in ones):
// the reference optimisation's QP has one stage per dt of the reference's duration (about the
// path length / max_speed plus the time to accelerate, ~ sqrt(length / max_acceleration)), so
// dt, max_speed and max_acceleration are bounded from below; the corridor has about one
// polyhedron per max_half_size of path, each grown by 0.1 m per round up to max_half_size, so
// that is bounded on both sides. tests/planning/planner_settings_ranges.cpp plans at each end
// of each range and bounds the peak memory and time. A longer path (the world's size is not
// bounded here) meets kMaxReferenceStages in the optimiser instead.
constexpr SettingField<S> kFields[] = {
    realSetting<S>("vehicle_radius", &S::vehicle_radius, "m", closedRange(0.0, 5.0),
                   "Obstacles (and the world's walls) are inflated by this radius: the vehicle's "
                   "size plus a margin. 0 plans for a point; above 5 m no free space is left in "
                   "a room-sized world (and the obstacle grid's cells, 2 radii wide, hold the "
                   "whole cloud)."),
    realSetting<S>("max_half_size", &S::max_half_size, "m", closedRange(0.25, 50.0),
                   "Largest half size a corridor polyhedron may grow to around its seed (above "
                   "min_overlap): smaller gives more, tighter polyhedra (about one per "
                   "max_half_size of path, each needing a reference stage, hence >= 0.25 m); "
                   "box faces grow 0.1 m per round, so 50 m is at most 500 rounds a face."),
    realSetting<S>("min_overlap", &S::min_overlap, "m", closedRange(0.01, 5.0),
                   "Consecutive polyhedra overlap by a ball of at least this radius, where the "
                   "reference hands over from one to the next (below max_half_size): larger "
                   "gives roomier handovers and fails in narrower passages; below 1 cm a "
                   "handover stage has no room to be placed."),
    realSetting<S>("max_speed", &S::max_speed, "m/s", closedRange(0.5, 50.0),
                   "Speed limit of the reference (a hard bound per axis; the time refinement "
                   "brings the peak |v| near it). The reference's stage count grows as "
                   "1 / max_speed (0.5 m/s: 4000 stages, 80 MB on a 30 m room path; 0.1 m/s "
                   "took 490 MB and 64 s), hence >= 0.5 m/s; above 50 m/s no quadrotor "
                   "follows."),
    realSetting<S>("max_acceleration", &S::max_acceleration, "m/s^2", closedRange(0.1, 100.0),
                   "Acceleration limit of the reference (a hard bound per axis). The time to "
                   "reach speed, and with it the stage count, grows as 1 / sqrt(max_acceleration), "
                   "hence >= 0.1 m/s^2; 100 m/s^2 is about 10 g."),
    realSetting<S>("dt", &S::dt, "s", closedRange(0.005, 0.1),
                   "Stage step of the reference optimisation: the QP has duration / dt stages "
                   "(memory and time grow as 1 / dt, hence >= 5 ms); the corridor margins grow as "
                   "max_acceleration dt^2 / 8, hence <= 0.1 s, and max_acceleration dt / 4 must "
                   "stay below max_speed."),
    flagSetting<S>("separate_time_profile", &S::separate_time_profile,
                   "Also optimise a separate time profile along the reference's path "
                   "(piecewise-constant d2s/dt2), as the authors' planner hands over; the "
                   "reference keeps its own timing."),
    flagSetting<S>("face_handovers", &S::face_handovers,
                   "Hand over face to face: cut each consecutive pair of polyhedra along one "
                   "plane through the reference's hand-over point, so that they only touch "
                   "(zero overlap), as box-inflation planners hand corridors over."),
};

}  // namespace

SettingFields<PlannerSettings> plannerSettingFields() {
  return {kFields, sizeof(kFields) / sizeof(kFields[0])};
}

void PlannerSettings::validate() const {
  if (corridor_kind != CorridorKind::box && corridor_kind != CorridorKind::polyhedron) {
    throw std::invalid_argument(
        "PlannerSettings.corridor_kind: " + std::to_string(static_cast<int>(corridor_kind)) +
        " is not a CorridorKind");
  }
  checkSettingFields(plannerSettingFields(), *this, "PlannerSettings.");
  if (!(min_overlap < max_half_size)) {
    throw std::invalid_argument("PlannerSettings.min_overlap: " + shortestNumberText(min_overlap) +
                                " is not < max_half_size (" + shortestNumberText(max_half_size) +
                                ")");
  }
  if (!(0.25 * max_acceleration * dt < max_speed)) {
    throw std::invalid_argument("PlannerSettings.dt: " + shortestNumberText(dt) +
                                " is too long for max_speed (" + shortestNumberText(max_speed) +
                                ") and max_acceleration (" + shortestNumberText(max_acceleration) +
                                "): max_acceleration dt / 4 must be < max_speed");
  }
}

}  // namespace cmpcc::planning
