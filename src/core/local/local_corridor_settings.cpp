#include "cmpcc/local/local_corridor_settings.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/geometry/polygon_tube.hpp"

namespace cmpcc::local {
namespace {

using S = LocalCorridorSettings;

// The ranges bound the memory set up once: the map's cells (29 bytes each of search and
// point-index state: at most 16 million cells), the points (60 bytes each: sorted copy, cell,
// cut candidate), the polyhedra (max_faces * 32 bytes each, 2 (max_stages + 1) + 4 map sides
// of them) and the search heap (26 entries of 8 bytes per expanded cell).
constexpr SettingField<S> kFields[] = {
    integerSetting<S>("max_stages", &S::max_stages, closedRange(1, 400),
                      "Most stages a seed may have beyond the first: the controller's horizon "
                      "(mpc.horizon is at most 400)."),
    integerSetting<S>("max_points", &S::max_points, closedRange(1, 5e6),
                      "Most points (cloud plus map points) one update may pass; more is "
                      "reported as too_many_points and nothing is cut. 60 bytes a point are "
                      "set up (30 MB at the default)."),
    realSetting<S>("voxel_size", &S::voxel_size, "m", closedRange(0.05, 2.0),
                   "Cell edge of the local map: the path search's resolution around a blocked "
                   "reference (a detour keeps half a cell diagonal more clearance) and the "
                   "point index's cell."),
    vector3Setting<S>("map_half_size", &S::map_half_size, "m", closedRange(0.5, 50.0),
                      "Half size of the local map box around the seed's centre: points outside "
                      "are ignored and the polyhedra stay inside it, so it must hold the horizon "
                      "with room for a detour."),
    realSetting<S>("robot_radius", &S::robot_radius, "m", closedRange(0.0, 5.0),
                   "Every cloud point is kept at least this far from every polyhedron: the "
                   "vehicle's size plus a margin."),
    realSetting<S>("fallback_robot_radius", &S::fallback_robot_radius, "m", closedRange(0.0, 5.0),
                   "When the vehicle itself is within robot_radius + min_overlap of a point, the "
                   "cut is tried again keeping this radius instead (the vehicle's own size: "
                   "what robot_radius adds for the points' motion is used up), so the vehicle "
                   "steers away rather than stopping blind; 0: none (an immediate stop). At "
                   "most robot_radius."),
    realSetting<S>("min_overlap", &S::min_overlap, "m", closedRange(0.01, 5.0),
                   "Consecutive polyhedra share a ball of this radius around their common spine "
                   "vertex; the spine keeps robot_radius + min_overlap from every point (a seed "
                   "stage closer than that is not free)."),
    realSetting<S>("max_half_size", &S::max_half_size, "m", closedRange(0.1, 50.0),
                   "A polyhedron stays inside its piece of spine's bounding box grown by this: "
                   "smaller is cheaper (fewer points to cut against), larger gives the plan "
                   "more room."),
    integerSetting<S>("stages_per_polyhedron", &S::stages_per_polyhedron, closedRange(1, 100),
                      "Seed segments one polyhedron covers (a piece that cannot be cut in one "
                      "is halved): fewer polyhedra are cheaper, shorter pieces follow a curved "
                      "seed more closely."),
    integerSetting<S>("max_faces", &S::max_faces, closedRange(8, PolygonTube::kMaxFaces),
                      "Face capacity of each polyhedron (6 box faces and the cuts; unused ones "
                      "repeat a box face); a piece needing more is halved. At most the polygon "
                      "tube's capacity."),
    integerSetting<S>("max_search_nodes", &S::max_search_nodes, closedRange(1, 1e6),
                      "Cells the path search around a blocked reference may expand before the "
                      "reference is reported blocked: bounds the time of one update."),
    realSetting<S>("z_min", &S::z_min, "m", closedRange(-1e4, 1e4),
                   "Height of a known floor: the local map ends there, so the polyhedra and a "
                   "detour keep robot_radius above it (a sensor that sees little of the floor "
                   "near the vehicle would let a detour pass under an obstacle). -10000: none."),
    realSetting<S>("z_max", &S::z_max, "m", closedRange(-1e4, 1e4),
                   "Height of a known ceiling, likewise (10000: none)."),
};

}  // namespace

SettingFields<LocalCorridorSettings> localCorridorSettingFields() {
  return {kFields, sizeof(kFields) / sizeof(kFields[0])};
}

void LocalCorridorSettings::validate() const {
  checkSettingFields(localCorridorSettingFields(), *this, "LocalCorridorSettings.");
  if (fallback_robot_radius > robot_radius) {
    throw std::invalid_argument("LocalCorridorSettings.fallback_robot_radius: " +
                                shortestNumberText(fallback_robot_radius) +
                                " is above robot_radius (" + shortestNumberText(robot_radius) +
                                ")");
  }
  if (!(min_overlap < max_half_size)) {
    throw std::invalid_argument(
        "LocalCorridorSettings.min_overlap: " + shortestNumberText(min_overlap) +
        " is not < max_half_size (" + shortestNumberText(max_half_size) + ")");
  }
  if (!(z_min < z_max)) {
    throw std::invalid_argument("LocalCorridorSettings.z_min: " + shortestNumberText(z_min) +
                                " is not < z_max (" + shortestNumberText(z_max) + ")");
  }
  double cells = 1.0;
  for (int axis = 0; axis < 3; ++axis) cells *= std::ceil(2.0 * map_half_size(axis) / voxel_size);
  if (cells > 16e6) {
    throw std::invalid_argument(
        "LocalCorridorSettings.voxel_size: " + shortestNumberText(voxel_size) + " gives " +
        shortestNumberText(cells) + " cells over map_half_size, more than 16 million");
  }
}

}  // namespace cmpcc::local
