#pragma once
// Planner-made test tracks for any test: track i is random world (kind i % 4, seed i / 4 + 1)
// planned with default settings. Planned once per process and cached (about 0.1 to 0.4 s each).
//
//   const cmpcc::test::PlannerTrack& track = cmpcc::test::plannerTrack(5);  // room, seed 2
//   track.reference, track.corridor, track.world

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "cmpcc/planning/global_planner.hpp"
#include "cmpcc/planning/random_world.hpp"
#include "cmpcc/planning/retimed_reference.hpp"
#include "cmpcc/planning/time_profile.hpp"

namespace cmpcc::test {

struct PlannerTrack {
  planning::WorldKind kind;
  std::uint64_t seed;
  planning::RandomWorld world;  ///< the world and the taught path
  Corridor corridor;
  Trajectory reference;
  std::string name() const {
    return std::string(planning::toString(kind)) + " seed " + std::to_string(seed);
  }
};

inline planning::WorldKind plannerTrackKind(std::size_t index) {
  constexpr planning::WorldKind kinds[4] = {planning::WorldKind::forest, planning::WorldKind::room,
                                            planning::WorldKind::window, planning::WorldKind::lap};
  return kinds[index % 4];
}

/// Track `index`: kind plannerTrackKind(index), seed index / 4 + 1. Cached per process.
inline const PlannerTrack& plannerTrack(std::size_t index) {
  static std::map<std::size_t, PlannerTrack> cache;
  auto found = cache.find(index);
  if (found != cache.end()) return found->second;
  const planning::WorldKind kind = plannerTrackKind(index);
  const std::uint64_t seed = index / 4 + 1;
  std::optional<planning::PlannedTrack> planned;
  planning::RandomWorld world = planning::randomWorld(seed, kind, 0.2, &planned);
  PlannerTrack track{kind, seed, std::move(world), planned->corridor, planned->reference};
  return cache.emplace(index, std::move(track)).first->second;
}

/// The track's path re-timed by a separate time profile (planning::optimizeTimeProfile: piecewise-
/// constant d2s/dt2, per-axis limits), as the authors' planner hands over
/// (planning::retimedReference).
inline Trajectory retimedReference(const PlannerTrack& track, double max_speed_per_axis,
                                   double max_acceleration_per_axis) {
  planning::TimeProfileSettings settings;
  settings.max_speed = max_speed_per_axis;
  settings.max_acceleration = max_acceleration_per_axis;
  return planning::retimedReference(track.reference,
                                    planning::optimizeTimeProfile(track.reference, settings));
}

}  // namespace cmpcc::test
