// `cmpcc check --reference FILE --corridor FILE`: does the corridor contain the reference?
// Exit 0 when covered everywhere, 1 when not, 2 on unreadable or invalid input.

#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "cmpcc/geometry/corridor_validation.hpp"
#include "cmpcc/io/corridor_file.hpp"
#include "cmpcc/io/trajectory_file.hpp"
#include "commands.hpp"

namespace cmpcc::cli {

namespace {

struct CheckOptions {
  std::string reference;
  std::string corridor;
  CorridorValidationSettings settings;
};

std::string formatTime(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6f", t);
  return text;
}

std::string formatInterval(const TimeInterval& interval) {
  return "[" + formatTime(interval.begin) + ", " + formatTime(interval.end) + "]";
}

// The whole report, built before anything is printed so that an error leaves stdout empty.
std::string checkReport(const CheckOptions& options, bool& covered) {
  const Trajectory reference = io::loadTrajectory(options.reference);
  io::CorridorLoadReport load_report;
  const Corridor corridor = io::loadCorridor(options.corridor, {}, &load_report);
  const CorridorValidation result = validateCorridor(corridor, reference, options.settings);

  std::ostringstream out;
  out << "reference: " << options.reference << " (" << (reference.isClosed() ? "closed" : "open")
      << ", t in [" << formatTime(reference.startTime()) << ", " << formatTime(reference.endTime())
      << "] s, " << reference.segmentCount() << " segments)\n";
  std::size_t duplicates = 0;
  std::size_t redundant = 0;
  for (const CleanupReport& cleanup : load_report.polyhedra) {
    duplicates += cleanup.duplicate_faces.size();
    redundant += cleanup.redundant_faces.size();
  }
  out << "corridor: " << options.corridor << " ("
      << (load_report.format == io::CorridorFormat::authors_yaml ? "authors' corridor.yaml"
                                                                 : "cmpcc-corridor")
      << ", " << corridor.size() << " polyhedra, up to " << corridor.maxFaceCount()
      << " faces; removed " << duplicates << " duplicated and " << redundant
      << " redundant faces)\n";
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
  out << "minimum clearance: " << result.min_clearance
      << " m at t = " << formatTime(result.min_clearance_time) << " s (polyhedron "
      << result.min_clearance_polyhedron << ")\n";
  out << "result: " << (result.covered() ? "covered" : "NOT covered") << "\n";
  covered = result.covered();
  return out.str();
}

}  // namespace

void addCheckCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<CheckOptions>();
  CLI::App* command = app.add_subcommand(
      "check",
      "check that a corridor contains a reference trajectory (exit 0: covered, 1: not "
      "covered, 2: invalid input)");
  command->add_option("--reference", options->reference, "reference trajectory (.yaml or .csv)")
      ->required();
  command
      ->add_option("--corridor", options->corridor,
                   "corridor (cmpcc-corridor YAML or the authors' corridor.yaml)")
      ->required();
  command->add_option("--step", options->settings.sample_step, "sampling step of the reference, s")
      ->capture_default_str();
  command
      ->add_option("--tolerance", options->settings.tolerance,
                   "a point this far outside a face still counts as inside, m")
      ->capture_default_str();
  command->callback([options, &exit_code] {
    try {
      options->settings.validate();
      bool covered = false;
      const std::string report = checkReport(*options, covered);
      std::cout << report;
      exit_code = covered ? 0 : 1;
    } catch (const std::exception& error) {
      std::cerr << "cmpcc check: error: " << error.what() << "\n";
      exit_code = 2;
    }
  });
}

}  // namespace cmpcc::cli
