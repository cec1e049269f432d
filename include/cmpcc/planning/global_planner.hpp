#pragma once
/// @file
/// The global planner as one call: world + taught path -> corridor + minimum-jerk reference
/// (the paper's Teach-Repeat-Replan front end). Math only, no I/O.

#include <optional>
#include <string>

#include "cmpcc/core/setting_fields.hpp"
#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/planning/time_profile.hpp"
#include "cmpcc/planning/world.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::planning {

enum class CorridorKind {
  box,        ///< axis-aligned boxes grown face by face around path segments (the authors')
  polyhedron  ///< general convex polyhedra: separating half-spaces around a seed segment
};

struct PlannerSettings {
  /// Obstacles are inflated by this radius (m): the vehicle's size plus a margin.
  double vehicle_radius = 0.2;
  CorridorKind corridor_kind = CorridorKind::box;
  /// Largest half size a grown polyhedron may reach around its seed (m).
  double max_half_size = 3.0;
  /// Consecutive polyhedra overlap by a ball of at least this radius (m).
  double min_overlap = 0.1;
  /// Limits of the reference (m/s and m/s^2): hard bounds per axis on the continuous reference;
  /// the time refinement brings the peak speed |v| (or the acceleration) near its limit.
  double max_speed = 4.0;
  double max_acceleration = 5.0;
  /// Discretisation step of the reference optimisation (s).
  double dt = 0.02;
  /// Also optimise a separate time profile along the reference's path (piecewise-constant
  /// d2s/dt2, time_profile.hpp), as the authors' planner hands over; returned in
  /// PlannedTrack::time_profile. The reference itself keeps the optimiser's own (C2) timing.
  bool separate_time_profile = false;
  /// Hand over face to face: after planning, each consecutive pair is cut along one plane
  /// through the reference's hand-over point so that the two only touch (a shared face, zero
  /// overlap), as box-inflation planners hand corridors over (planning/face_cut.hpp). For
  /// flying the controller on such corridors. Default false (overlapping polyhedra).
  bool face_handovers = false;

  /// Throws std::invalid_argument naming the first bad field and its value ("PlannerSettings.dt:
  /// 1e-07 is not in [0.005, 0.1]"): corridor_kind, the ranges of plannerSettingFields(), then
  /// min_overlap < max_half_size and max_acceleration dt / 4 < max_speed.
  void validate() const;
};

/// The numeric and flag fields of PlannerSettings (all but corridor_kind) with their ranges, in
/// declaration order: what validate() checks, `cmpcc settings --planner` lists and the scenario
/// file's `planner:` block reads.
SettingFields<PlannerSettings> plannerSettingFields();

struct PlannedTrack {
  Corridor corridor;
  Trajectory reference;
  /// With PlannerSettings::separate_time_profile: the time profile along `reference`'s path.
  std::optional<TimeProfile> time_profile;
};

/// Throws std::invalid_argument (or a planner-specific exception derived from it) with a message
/// saying what failed: a waypoint inside an obstacle, a segment the corridor cannot cover, an
/// infeasible reference.
PlannedTrack planTrack(const World& world, const TaughtPath& path, const PlannerSettings& settings);

}  // namespace cmpcc::planning
