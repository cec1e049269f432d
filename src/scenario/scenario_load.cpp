// Loading a scenario file: reading it (scenario_file.cpp) and planning a world + path scenario.
// Kept apart from the reader so that the reader links without the planner (fuzz/).

#include <exception>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/io/load_error.hpp"
#include "cmpcc/io/text_file.hpp"
#include "cmpcc/planning/global_planner.hpp"
#include "cmpcc/planning/random_world.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/scenario/scenario_file.hpp"
#include "cmpcc/sim/random.hpp"

namespace cmpcc::scenario {

Scenario planScenarioFile(ScenarioFileContents contents, const std::string& source_name) {
  std::optional<Scenario> made;
  if (contents.world) {
    // Planned last, once everything else has been read: a bad field is reported before a
    // planning run, and the planner's message says what failed.
    std::optional<planning::PlannedTrack> track;
    try {
      track = planning::planTrack(*contents.world, *contents.path, *contents.planner);
    } catch (const std::exception& error) {
      throw io::LoadError(source_name, "world + path",
                          std::string("planning failed: ") + error.what());
    }
    made = plannedTrackScenario(std::move(contents.name), std::move(contents.description),
                                std::move(*track));
  } else {
    made = Scenario{std::move(contents.name),
                    std::move(contents.description),
                    std::move(*contents.reference),
                    std::move(contents.corridor),
                    {},
                    1.0};
  }
  Scenario scenario = std::move(*made);
  scenario.disturbances = contents.disturbances;
  scenario.laps = contents.laps;
  scenario.jerk_limit = contents.jerk_limit;
  scenario.faults = std::move(contents.faults);
  scenario.montecarlo = contents.montecarlo;
  scenario.range_sensor = contents.range_sensor;
  scenario.local_cloud = contents.local_cloud;
  scenario.world = std::move(contents.world);
  scenario.path = std::move(contents.path);
  scenario.planner = contents.planner;
  return scenario;
}

Scenario loadScenario(const std::string& path) {
  const std::string base = std::filesystem::path(path).parent_path().string();
  return planScenarioFile(parseScenarioFile(io::readTextFile(path), path, base), path);
}

std::string randomScenarioYaml(std::uint64_t seed, planning::WorldKind kind) {
  const planning::PlannerSettings planner;
  const planning::RandomWorld random = planning::randomWorld(seed, kind, planner.vehicle_radius);
  const std::string kind_name = planning::toString(kind);
  const std::string name = "random-" + kind_name + "-" + std::to_string(seed);
  return "# written by: cmpcc scenario random --seed " + std::to_string(seed) + " --kind " +
         kind_name + "\n" +
         worldScenarioYaml(name,
                           "random " + kind_name + " world, seed " + std::to_string(seed) +
                               " (planning::randomWorld)",
                           random.world, random.path, planner);
}

std::string randomCrossingScenarioYaml(std::uint64_t seed) {
  const planning::PlannerSettings planner;
  std::optional<planning::PlannedTrack> track;
  planning::RandomWorld random =
      planning::randomWorld(seed, planning::WorldKind::forest, planner.vehicle_radius, &track);
  const Scenario planned = plannedTrackScenario("", "", std::move(*track));
  // Its own stream of the seed, so the forest is the one `--kind forest` gives.
  sim::GaussianSampler draw(sim::deriveSeed(seed, kCrossingStream));
  const double fraction =
      kCrossingFractions[0] + (kCrossingFractions[1] - kCrossingFractions[0]) * draw.uniform();
  const double speed =
      kCrossingSpeeds[0] + (kCrossingSpeeds[1] - kCrossingSpeeds[0]) * draw.uniform();
  random.world.unmapped.push_back(
      crossingBall(planned.reference, fraction, speed, kUnmappedBallRadius));
  const std::string name = "random-crossing-" + std::to_string(seed);
  return "# written by: cmpcc scenario random --seed " + std::to_string(seed) +
         " --kind crossing\n" +
         worldScenarioYaml(name,
                           "random forest world, seed " + std::to_string(seed) +
                               ", a ball not in the map crossing the reference at " +
                               shortestNumberText(speed) + " m/s at " +
                               shortestNumberText(fraction) + " of its duration",
                           random.world, random.path, planner);
}

}  // namespace cmpcc::scenario
