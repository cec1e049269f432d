#include "cmpcc/sim/flight_faults.hpp"

#include "cmpcc/sim/disturbance_fields.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "cmpcc/core/number_text.hpp"

namespace cmpcc::sim {
namespace {

void requireTime(const std::string& field, double value) {
  if (!std::isfinite(value) || value < 0.0) {
    std::ostringstream message;
    message << "FlightSettings.faults." << field << " = " << shortestNumberText(value)
            << ": must be finite and >= 0 s";
    throw std::invalid_argument(message.str());
  }
}

std::string entry(const char* list, std::size_t index, const char* field) {
  return std::string(list) + "[" + std::to_string(index) + "]." + field;
}

}  // namespace

const char* toString(OdometryFaultKind kind) {
  switch (kind) {
    case OdometryFaultKind::nan:
      return "nan";
    case OdometryFaultKind::inf:
      return "inf";
    case OdometryFaultKind::dropout:
      return "dropout";
    case OdometryFaultKind::frozen:
      return "frozen";
  }
  return "unknown";
}

OdometryFaultKind odometryFaultKindFrom(const std::string& text) {
  for (const OdometryFaultKind kind : {OdometryFaultKind::nan, OdometryFaultKind::inf,
                                       OdometryFaultKind::dropout, OdometryFaultKind::frozen}) {
    if (text == toString(kind)) return kind;
  }
  throw std::invalid_argument("odometry fault kind '" + text +
                              "': must be nan, inf, dropout or frozen");
}

void FlightFaults::validate() const {
  for (std::size_t i = 0; i < odometry.size(); ++i) {
    checkSettingFields(odometryFaultFields(), odometry[i],
                       ("FlightSettings.faults." + entry("odometry", i, "")).c_str());
  }
  for (std::size_t i = 0; i < corridor_swaps.size(); ++i) {
    requireTime(entry("corridor_swaps", i, "time"), corridor_swaps[i].time);
    if (corridor_swaps[i].corridor.empty()) {
      throw std::invalid_argument("FlightSettings.faults." +
                                  entry("corridor_swaps", i, "corridor") +
                                  ": the corridor has no polyhedra");
    }
  }
  for (std::size_t i = 0; i < reference_swaps.size(); ++i) {
    requireTime(entry("reference_swaps", i, "time"), reference_swaps[i].time);
  }
  checkSettingFields(flightFaultFields(), *this, "FlightSettings.faults.");
}

}  // namespace cmpcc::sim
