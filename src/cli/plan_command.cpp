// `cmpcc plan --scenario FILE|NAME --out DIR`: plans a world + path scenario (or takes a
// scenario's reference and corridor as they are) and writes the corridor, the reference, the
// plan's numbers and a report showing the world, the corridor and the reference (docs/formats.md,
// "cmpcc plan"). Exit 0 when written, 2 on bad input (nothing written).

#include <chrono>
#include <exception>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "cmpcc/run/run_output.hpp"
#include "commands.hpp"

namespace cmpcc::cli {
namespace {

struct PlanOptions {
  std::string scenario;
  std::string out;
};

std::string fixed(double value, int digits) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(digits) << value;
  return text.str();
}

int plan(const PlanOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  const scenario::Scenario scenario = loadScenarioArgument(options.scenario);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const nlohmann::json summary = run::planSummary(scenario, seconds);
  const std::string report = run::writePlanDirectory(options.out, scenario, summary);

  std::cout << "scenario: " << scenario.name;
  if (!scenario.description.empty()) std::cout << " (" << scenario.description << ")";
  std::cout << "\n";
  if (scenario.world) {
    std::cout << "world: " << scenario.world->boxes.size() << " boxes, "
              << scenario.world->cylinders.size() << " cylinders, " << scenario.world->points.size()
              << " points; path: " << scenario.path->waypoints.size() << " waypoints, "
              << (scenario.path->closed ? "closed" : "open") << "\n";
  } else {
    std::cout << "no world: the scenario's reference and corridor are written as they are\n";
  }
  std::cout << "corridor: " << scenario.corridor.size() << " polyhedra\n";
  std::cout << "reference: " << fixed(summary["reference_duration_s"].get<double>(), 2) << " s, "
            << fixed(summary["reference_length_m"].get<double>(), 2) << " m, peak speed "
            << fixed(summary["max_speed_mps"].get<double>(), 2) << " m/s, peak acceleration "
            << fixed(summary["max_acceleration_mps2"].get<double>(), 2) << " m/s^2\n";
  std::cout << "planned in " << fixed(seconds, 2) << " s\n";
  std::cout << "output: " << options.out << " (corridor.yaml, reference.yaml, plan.json)\n"
            << "report: " << report << "\n";
  return 0;
}

}  // namespace

void addPlanCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<PlanOptions>();
  CLI::App* command = app.add_subcommand(
      "plan",
      "plan a world + path scenario: write its corridor, reference and a report (exit 0: "
      "written, 2: invalid input or planning failed, nothing written)");
  command
      ->add_option("--scenario", options->scenario,
                   "a scenario file (world + path, or reference + corridor) or a built-in name (" +
                       builtinScenarioList() + ")")
      ->required();
  command
      ->add_option("--out", options->out,
                   "output folder (created): corridor.yaml, reference.yaml, plan.json, "
                   "summary.json, report_data.json, report.html")
      ->required();
  command->callback([options, &exit_code] {
    try {
      exit_code = plan(*options);
    } catch (const std::exception& error) {
      std::cerr << "cmpcc plan: error: " << error.what() << "\n";
      exit_code = 2;
    }
  });
}

}  // namespace cmpcc::cli
