#include "cmpcc/run/monte_carlo.hpp"

#include <optional>
#include <stdexcept>
#include <string>

#include "cmpcc/run/resolve_flight_settings.hpp"

namespace cmpcc::run {

sim::FlightSettings studyFlightSettings(const scenario::Scenario& scenario, const StudySpec& spec,
                                        const MonteCarloDraw* draw) {
  FlightOverrides overrides;
  overrides.laps = spec.laps;
  overrides.duration = spec.duration;
  overrides.plan_snapshot_every = 0;
  overrides.controller = spec.controller;
  if (draw == nullptr) return resolveFlightSettings(scenario, overrides);
  const DrawStep step{*draw, spec.ranges};
  return resolveFlightSettings(scenario, overrides, &step);
}

MonteCarloDraw studyDraw(const StudySpec& spec, std::uint64_t index, double nominal_duration_s) {
  if (index >= spec.totalRuns()) {
    throw std::invalid_argument("run " + std::to_string(index) + " is not in the study (runs 0.." +
                                std::to_string(spec.totalRuns() - 1) + ")");
  }
  std::optional<FixedQuantity> fixed;
  if (spec.sweep) {
    fixed =
        FixedQuantity{spec.sweep->quantity, spec.sweep->value(static_cast<int>(index / spec.runs))};
  }
  const std::uint64_t draw_index = spec.sweep ? index % spec.runs : index;
  return drawRun(spec.seed, draw_index, spec.ranges, fixed, nominal_duration_s);
}

}  // namespace cmpcc::run
