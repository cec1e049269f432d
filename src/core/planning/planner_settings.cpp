// PlannerSettings::validate apart from the planner, so that the scenario file reader (and its
// fuzz target) can check planner settings without linking the planner.
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "cmpcc/planning/global_planner.hpp"

namespace cmpcc::planning {
namespace {

template <class T>
[[noreturn]] void badSetting(const char* field, T value, const char* requirement) {
  std::ostringstream message;
  message << "PlannerSettings." << field << " = " << value << ": " << requirement;
  throw std::invalid_argument(message.str());
}

void checkPositive(const char* field, double value) {
  if (!(value > 0.0) || !std::isfinite(value))
    badSetting(field, value, "must be positive and finite");
}

}  // namespace

void PlannerSettings::validate() const {
  if (!(vehicle_radius >= 0.0) || !std::isfinite(vehicle_radius)) {
    badSetting("vehicle_radius", vehicle_radius, "must be finite and >= 0");
  }
  if (corridor_kind != CorridorKind::box && corridor_kind != CorridorKind::polyhedron) {
    badSetting("corridor_kind", static_cast<int>(corridor_kind), "is not a CorridorKind");
  }
  checkPositive("max_half_size", max_half_size);
  checkPositive("min_overlap", min_overlap);
  if (min_overlap >= max_half_size)
    badSetting("min_overlap", min_overlap, "must be below max_half_size");
  checkPositive("max_speed", max_speed);
  checkPositive("max_acceleration", max_acceleration);
  checkPositive("dt", dt);
  if (dt > 0.1) badSetting("dt", dt, "must be at most 0.1 s (the corridor margins grow with dt^2)");
  if (0.25 * max_acceleration * dt >= max_speed) {
    badSetting(
        "dt", dt,
        "too long for max_speed and max_acceleration (max_acceleration dt / 4 >= max_speed)");
  }
}

}  // namespace cmpcc::planning
