// `cmpcc check --reference FILE --corridor FILE`: does the corridor contain the reference, and
// how close does the reference come to the corridor's boundary?
// Exit 0 when covered everywhere (and, with --min-clearance D, the clearance never below D), 1
// when not, 2 on unreadable or invalid input.

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cmpcc/geometry/corridor_validation.hpp"
#include "cmpcc/io/corridor_file.hpp"
#include "cmpcc/io/trajectory_file.hpp"
#include "cmpcc/mpc/mpc_settings.hpp"
#include "commands.hpp"
#include "option_checks.hpp"

namespace cmpcc::cli {

namespace {

// Local minima of the clearance printed (the smallest).
constexpr std::size_t kPrintedMinima = 10;

struct CheckOptions {
  std::string reference;
  std::string corridor;
  std::string scenario;
  CorridorValidationSettings settings;
  // m, the controller's tube safety margin (MpcSettings::tube_margin) unless given.
  double margin = MpcSettings().tube_margin;
  bool json = false;
  bool has_min_clearance = false;
  double min_clearance_value = 0.0;
};

std::string formatDistance(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

std::string formatTime(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6f", t);
  return text;
}

std::string formatInterval(const TimeInterval& interval) {
  return "[" + formatTime(interval.begin) + ", " + formatTime(interval.end) + "]";
}

std::string describe(const ClearancePoint& point) {
  std::string text = "polyhedron " + std::to_string(point.polyhedron);
  if (point.face >= 0) text += " face " + std::to_string(point.face);
  if (!point.exact) text += ", lower bound";
  return text;
}

bool belowRequired(const CheckOptions& options, const CorridorValidation& result) {
  return options.has_min_clearance && result.min_clearance < options.min_clearance_value;
}

nlohmann::json toJson(const ClearancePoint& point) {
  return {{"t", point.time},
          {"clearance_m", point.clearance},
          {"polyhedron", point.polyhedron},
          {"face", point.face},
          {"exact", point.exact}};
}

nlohmann::json toJson(const TimeInterval& interval) {
  return nlohmann::json::array({interval.begin, interval.end});
}

std::string jsonReport(const CheckOptions& options, const Trajectory& reference,
                       const Corridor& corridor, const CorridorValidation& result) {
  nlohmann::json out;
  if (!options.scenario.empty()) out["scenario"] = options.scenario;
  out["reference"] = {{"file", options.reference},
                      {"closed", reference.isClosed()},
                      {"start_time", reference.startTime()},
                      {"end_time", reference.endTime()}};
  out["corridor"] = {{"file", options.corridor}, {"polyhedra", corridor.size()}};
  out["sampling"] = {{"step", options.settings.sample_step},
                     {"tolerance", options.settings.tolerance},
                     {"time_tolerance", options.settings.time_tolerance}};
  nlohmann::json coverage = nlohmann::json::array();
  for (const auto& intervals : result.coverage) {
    nlohmann::json list = nlohmann::json::array();
    for (const TimeInterval& interval : intervals) list.push_back(toJson(interval));
    coverage.push_back(list);
  }
  out["coverage"] = coverage;
  nlohmann::json gaps = nlohmann::json::array();
  for (const TimeInterval& gap : result.gaps) gaps.push_back(toJson(gap));
  out["gaps"] = gaps;
  nlohmann::json pairs = nlohmann::json::array();
  for (const PolyhedronPair& pair : result.non_overlapping) {
    pairs.push_back({{"first", pair.first},
                     {"second", pair.second},
                     {"intersection_radius_m", pair.intersection_radius}});
  }
  out["non_overlapping"] = pairs;
  out["min_clearance"] = toJson(result.clearance_minima.front());
  nlohmann::json minima = nlohmann::json::array();
  for (const ClearancePoint& point : result.clearance_minima) minima.push_back(toJson(point));
  out["clearance_minima"] = minima;
  out["clearance_minima_found"] = result.clearance_minima_found;
  out["clearance_exact"] = result.clearance_exact;
  out["tube_margin_m"] = options.settings.clearance_margin;
  nlohmann::json stretches = nlohmann::json::array();
  for (const ClearanceStretch& stretch : result.below_margin) {
    stretches.push_back(
        {{"interval", toJson(stretch.interval)}, {"minimum", toJson(stretch.minimum)}});
  }
  out["below_margin"] = stretches;
  out["min_clearance_required_m"] =
      options.has_min_clearance ? nlohmann::json(options.min_clearance_value) : nlohmann::json();
  out["covered"] = result.covered();
  out["below_min_clearance"] = belowRequired(options, result);
  return out.dump(2) + "\n";
}

// The whole report, built before anything is printed so that an error leaves stdout empty.
std::string checkReport(const CheckOptions& options, bool& passed) {
  // A scenario's reference and corridor (planned when it has a world), or the two files.
  const bool from_scenario = !options.scenario.empty();
  std::optional<scenario::Scenario> scenario;
  if (from_scenario) scenario = loadScenarioArgument(options.scenario);
  const Trajectory reference =
      from_scenario ? scenario->reference : io::loadTrajectory(options.reference);
  io::CorridorLoadReport load_report;
  const Corridor corridor =
      from_scenario ? scenario->corridor : io::loadCorridor(options.corridor, {}, &load_report);
  const CorridorValidation result = validateCorridor(corridor, reference, options.settings);
  passed = result.covered() && !belowRequired(options, result);
  if (options.json) return jsonReport(options, reference, corridor, result);

  std::ostringstream out;
  if (from_scenario) {
    out << "scenario: " << options.scenario << " (" << scenario->name;
    if (scenario->world) out << ", planned from its world and path";
    out << ")\n";
  }
  out << "reference: " << options.reference << " (" << (reference.isClosed() ? "closed" : "open")
      << ", t in [" << formatTime(reference.startTime()) << ", " << formatTime(reference.endTime())
      << "] s, " << reference.segmentCount() << " segments)\n";
  std::size_t duplicates = 0;
  std::size_t redundant = 0;
  for (const CleanupReport& cleanup : load_report.polyhedra) {
    duplicates += cleanup.duplicate_faces.size();
    redundant += cleanup.redundant_faces.size();
  }
  if (from_scenario) {
    out << "corridor: " << options.corridor << " (" << corridor.size() << " polyhedra, up to "
        << corridor.maxFaceCount() << " faces)\n";
  } else {
    out << "corridor: " << options.corridor << " ("
        << (load_report.format == io::CorridorFormat::authors_yaml ? "authors' corridor.yaml"
                                                                   : "cmpcc-corridor")
        << ", " << corridor.size() << " polyhedra, up to " << corridor.maxFaceCount()
        << " faces; removed " << duplicates << " duplicated and " << redundant
        << " redundant faces)\n";
  }
  out << "sampling: step " << options.settings.sample_step << " s, tolerance "
      << options.settings.tolerance << " m, crossings to " << options.settings.time_tolerance
      << " s\n";
  out << "coverage (reference time, s):\n";
  for (std::size_t i = 0; i < result.coverage.size(); ++i) {
    out << "  polyhedron " << i << ":";
    if (result.coverage[i].empty()) out << " never contains the reference";
    for (const TimeInterval& interval : result.coverage[i]) out << " " << formatInterval(interval);
    out << "\n";
  }
  out << "gaps (reference outside every polyhedron):";
  if (result.gaps.empty()) out << " none";
  out << "\n";
  for (const TimeInterval& gap : result.gaps) {
    out << "  " << formatInterval(gap) << " (" << formatTime(gap.length()) << " s)\n";
  }
  out << "consecutive polyhedra without overlap:";
  if (result.non_overlapping.empty()) out << " none";
  out << "\n";
  for (const PolyhedronPair& pair : result.non_overlapping) {
    out << "  " << pair.first << " and " << pair.second << " (intersection Chebyshev radius "
        << pair.intersection_radius << " m)\n";
  }
  // Clearance: distance to the boundary of the union of the polyhedra (docs/formats.md).
  const ClearancePoint& minimum = result.clearance_minima.front();
  out << "minimum clearance: " << formatDistance(minimum.clearance)
      << " m at t = " << formatTime(minimum.time) << " s (" << describe(minimum)
      << "; distance to the boundary of the union of the polyhedra, negative outside)\n";
  const std::size_t shown = std::min(kPrintedMinima, result.clearance_minima.size());
  out << "smallest local minima of the clearance (" << shown << " of "
      << result.clearance_minima_found << "):\n";
  for (std::size_t k = 0; k < shown; ++k) {
    const ClearancePoint& point = result.clearance_minima[k];
    out << "  t = " << formatTime(point.time) << " s  clearance " << formatDistance(point.clearance)
        << " m  (" << describe(point) << ")\n";
  }
  if (!result.clearance_exact) {
    out << "note: some clearances are lower bounds (search limit reached near the reference)\n";
  }
  const double margin = options.settings.clearance_margin;
  out << "tube margin: " << formatDistance(margin)
      << " m; stretches closer to the boundary: " << result.below_margin.size() << "\n";
  for (const ClearanceStretch& stretch : result.below_margin) {
    out << "warning: t in " << formatInterval(stretch.interval) << " s: clearance down to "
        << formatDistance(stretch.minimum.clearance)
        << " m at t = " << formatTime(stretch.minimum.time) << " s (" << describe(stretch.minimum)
        << "), below the tube margin " << formatDistance(margin) << " m\n";
  }
  if (options.has_min_clearance) {
    out << "required clearance (--min-clearance): " << formatDistance(options.min_clearance_value)
        << " m: " << (belowRequired(options, result) ? "NOT met" : "met") << "\n";
  }
  out << "result: "
      << (!result.covered()                ? "NOT covered"
          : belowRequired(options, result) ? "covered, but the clearance is below --min-clearance"
                                           : "covered")
      << "\n";
  return out.str();
}

}  // namespace

namespace {

CLI::Validator validationField(std::function<void(CorridorValidationSettings&, double)> assign) {
  return validatedBy<CorridorValidationSettings, double>(std::move(assign));
}

}  // namespace

void addCheckCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<CheckOptions>();
  CLI::App* command = app.add_subcommand(
      "check",
      "check that a corridor contains a reference trajectory and how close it comes to the "
      "boundary (exit 0: covered, 1: not covered or below --min-clearance, 2: invalid input)");
  command->add_option("--reference", options->reference, "reference trajectory (.yaml or .csv)");
  command->add_option("--corridor", options->corridor,
                      "corridor (cmpcc-corridor YAML or the authors' corridor.yaml)");
  command->add_option("--scenario", options->scenario,
                      "instead of --reference and --corridor: a scenario file (a world + path "
                      "scenario is planned first) or a built-in name (" +
                          builtinScenarioList() + ")");
  command->add_option("--step", options->settings.sample_step, "sampling step of the reference, s")
      ->capture_default_str()
      ->check(validationField([](CorridorValidationSettings& s, double v) { s.sample_step = v; }));
  command
      ->add_option("--tolerance", options->settings.tolerance,
                   "a point this far outside a face still counts as inside, m")
      ->capture_default_str()
      ->check(validationField([](CorridorValidationSettings& s, double v) { s.tolerance = v; }));
  // Both are clearance thresholds: the rule of CorridorValidationSettings::clearance_margin.
  const auto clearance = [](CorridorValidationSettings& s, double v) { s.clearance_margin = v; };
  command
      ->add_option("--margin", options->margin,
                   "the controller's tube safety margin, m: every stretch of the reference "
                   "closer than this to the corridor boundary gets a warning (default: the "
                   "controller's MpcSettings::tube_margin, 0.05)")
      ->check(validationField(clearance));
  CLI::Option* min_clearance =
      command
          ->add_option("--min-clearance", options->min_clearance_value,
                       "exit 1 when the reference comes closer than this to the corridor "
                       "boundary, m")
          ->check(validationField(clearance));
  command->add_flag("--json", options->json, "print the result as JSON");
  command->callback([options, min_clearance, &exit_code] {
    try {
      if (options->scenario.empty()) {
        if (options->reference.empty() || options->corridor.empty()) {
          throw std::invalid_argument(
              "--reference and --corridor are required unless --scenario is given (missing: " +
              std::string(options->reference.empty() ? "--reference" : "--corridor") + ")");
        }
      } else {
        if (!options->reference.empty() || !options->corridor.empty()) {
          throw std::invalid_argument("--scenario cannot be combined with --reference/--corridor");
        }
        options->reference = "(the reference of scenario " + options->scenario + ")";
        options->corridor = "(the corridor of scenario " + options->scenario + ")";
      }
      options->settings.clearance_margin = options->margin;
      options->has_min_clearance = min_clearance->count() > 0;
      options->settings.validate();
      bool passed = false;
      const std::string report = checkReport(*options, passed);
      std::cout << report;
      exit_code = passed ? 0 : 1;
    } catch (const std::exception& error) {
      std::cerr << "cmpcc check: error: " << error.what() << "\n";
      exit_code = 2;
    }
  });
}

}  // namespace cmpcc::cli
