#include "cmpcc/planning/box_corridor.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace cmpcc::planning {

void BoxGrowthSettings::validate() const {
  const auto check = [](const char* field, double value) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      std::ostringstream message;
      message << "BoxGrowthSettings." << field << " = " << value << ": must be positive and finite";
      throw std::invalid_argument(message.str());
    }
  };
  check("max_half_size", max_half_size);
  check("step", step);
  check("resolution", resolution);
  if (resolution > step) {
    std::ostringstream message;
    message << "BoxGrowthSettings.resolution = " << resolution
            << ": must not exceed step = " << step;
    throw std::invalid_argument(message.str());
  }
}

namespace {

/// The slab face `face` (axis = face / 2, upper side when face is even) sweeps when it moves
/// out by `distance`.
AxisBox sweptSlab(const AxisBox& box, int face, double distance) {
  AxisBox slab = box;
  const int axis = face / 2;
  if (face % 2 == 0) {
    slab.lower(axis) = box.upper(axis);
    slab.upper(axis) = box.upper(axis) + distance;
  } else {
    slab.upper(axis) = box.lower(axis);
    slab.lower(axis) = box.lower(axis) - distance;
  }
  return slab;
}

void moveFace(AxisBox& box, int face, double distance) {
  const int axis = face / 2;
  if (face % 2 == 0) {
    box.upper(axis) += distance;
  } else {
    box.lower(axis) -= distance;
  }
}

}  // namespace

AxisBox growBox(const InflatedObstacles& obstacles, const AxisBox& seed,
                const BoxGrowthSettings& settings) {
  settings.validate();
  if (!obstacles.isBoxFree(seed)) {
    throw std::invalid_argument("growBox: the seed box is not free");
  }
  const Eigen::Vector3d center = seed.center();
  const AxisBox& bounds = obstacles.freeBounds();
  // Where each face must stop at the latest: the size limit or the free bounds, whichever is
  // nearer (a face reaching it is set to it exactly, so that rounding cannot leave the bounds).
  std::array<double, 6> limit{};
  for (int axis = 0; axis < 3; ++axis) {
    limit[2 * axis] = std::max(seed.upper(axis),
                               std::min(center(axis) + settings.max_half_size, bounds.upper(axis)));
    limit[2 * axis + 1] = std::min(
        seed.lower(axis), std::max(center(axis) - settings.max_half_size, bounds.lower(axis)));
  }
  AxisBox box = seed;
  const auto coordinate = [&box](int face) -> double& {
    return face % 2 == 0 ? box.upper(face / 2) : box.lower(face / 2);
  };
  std::array<bool, 6> active{};
  for (int face = 0; face < 6; ++face) active[face] = coordinate(face) != limit[face];
  while (std::any_of(active.begin(), active.end(), [](bool a) { return a; })) {
    for (int face = 0; face < 6; ++face) {
      if (!active[face]) continue;
      const double room = std::abs(limit[face] - coordinate(face));
      const bool last_step = room <= settings.step;
      const double distance = last_step ? room : settings.step;
      if (obstacles.isBoxFree(sweptSlab(box, face, distance))) {
        if (last_step) {
          coordinate(face) = limit[face];
          active[face] = false;
        } else {
          moveFace(box, face, distance);
        }
        continue;
      }
      // Blocked within this step: bisect the free part of it, then stop the face.
      double free_distance = 0.0;
      double blocked_distance = distance;
      while (blocked_distance - free_distance > settings.resolution) {
        const double middle = 0.5 * (free_distance + blocked_distance);
        if (obstacles.isBoxFree(sweptSlab(box, face, middle))) {
          free_distance = middle;
        } else {
          blocked_distance = middle;
        }
      }
      moveFace(box, face, free_distance);
      active[face] = false;
    }
  }
  return box;
}

}  // namespace cmpcc::planning
