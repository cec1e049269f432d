#include "cmpcc/scenario/scenario.hpp"

#include <utility>

#include "cmpcc/planning/retimed_reference.hpp"

namespace cmpcc::scenario {

Scenario plannedTrackScenario(std::string name, std::string description,
                              planning::PlannedTrack track) {
  if (!track.time_profile) {
    return Scenario{std::move(name),
                    std::move(description),
                    std::move(track.reference),
                    std::move(track.corridor),
                    {},
                    1.0};
  }
  Scenario scenario{std::move(name),
                    std::move(description),
                    planning::retimedReference(track.reference, *track.time_profile),
                    std::move(track.corridor),
                    {},
                    1.0};
  scenario.path_reference = std::move(track.reference);
  scenario.time_profile = std::move(track.time_profile);
  return scenario;
}

}  // namespace cmpcc::scenario
