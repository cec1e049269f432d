#pragma once
/// @file
/// Random worlds with a taught path through them, from a seed: test tracks nobody designed.

#include <cstdint>
#include <optional>
#include <string>

#include "cmpcc/planning/global_planner.hpp"
#include "cmpcc/planning/world.hpp"

namespace cmpcc::planning {

enum class WorldKind {
  forest,  ///< vertical pillars scattered in a field, an open path through them
  room,    ///< a cluttered room (boxes, shelves), an open path around the clutter
  window,  ///< a wall with a narrow window to pass
  lap      ///< a closed path around obstacles
};

struct RandomWorld {
  World world;
  TaughtPath path;
};

/// Same seed and kind, same world and path, bit for bit (a self-contained splitmix64 generator,
/// no std:: distributions). The path is collision-free with the inflation `vehicle_radius` and
/// is plannable by planTrack with default settings (and that vehicle_radius): each candidate
/// is planned, and a candidate that fails is replaced by the next one drawn from the same
/// stream. `planned`, when given, receives that plan (saves planning twice). Throws
/// std::invalid_argument on a vehicle_radius outside [0, 0.5] m.
RandomWorld randomWorld(std::uint64_t seed, WorldKind kind, double vehicle_radius = 0.2,
                        std::optional<PlannedTrack>* planned = nullptr);

/// "forest", "room", "window", "lap"; throws std::invalid_argument naming the value otherwise.
WorldKind parseWorldKind(const std::string& name);
const char* toString(WorldKind kind);

}  // namespace cmpcc::planning
