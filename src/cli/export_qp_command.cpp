// `cmpcc export-qp`: runs the perfect-tracking loop on a reference and a corridor and writes
// every K-th step's QP in the standard form with our solution (docs/qp-format.md), one file per
// step, so that any other solver can be run on identical instances.

#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "cmpcc/io/corridor_file.hpp"
#include "cmpcc/io/output_directory.hpp"
#include "cmpcc/io/qp_export.hpp"
#include "cmpcc/io/trajectory_file.hpp"
#include "cmpcc/qp/standard_form.hpp"
#include "cmpcc/run/perfect_tracking.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "commands.hpp"
#include "option_checks.hpp"

namespace cmpcc::cli {
namespace {

struct ExportOptions {
  std::string reference;
  std::string corridor;
  std::string out;
  int every = 10;
  int steps = 400;
  int horizon = 20;
};

int exportQps(const ExportOptions& options) {
  if (options.reference.empty() != options.corridor.empty()) {
    throw std::invalid_argument("--reference and --corridor go together");
  }
  // Without files: the built-in lap, the same QPs `cmpcc bench` times.
  const bool builtin = options.reference.empty();
  const Trajectory reference =
      builtin ? scenario::figureEightReference() : io::loadTrajectory(options.reference);
  const Corridor corridor =
      builtin ? scenario::figureEightCorridor() : io::loadCorridor(options.corridor);
  ControllerSettings settings;
  settings.mpc.horizon = options.horizon;
  int written = 0;
  // Nothing is left behind on an error: a new folder appears only once every QP is written.
  io::writeDirectory(options.out, [&](const std::filesystem::path& directory) {
    run::perfectTrackingLoop(reference, corridor, settings, options.steps,
                             [&](int step, const CmpccController& controller, double) {
                               if (step % options.every != 0) return;
                               io::ExportedQp exported;
                               exported.qp = toStandardForm(controller.lastQp());
                               exported.solution =
                                   stackSolution(controller.lastQp(), controller.lastSolution());
                               exported.objective = exported.qp.objective(exported.solution);
                               char name[32];
                               std::snprintf(name, sizeof name, "step_%05d.qp", step);
                               const std::filesystem::path path = directory / name;
                               const std::filesystem::path partial = path.string() + ".partial";
                               io::writeQp(partial.string(), exported);
                               std::filesystem::rename(partial, path);
                               ++written;
                             });
  });
  const std::filesystem::path directory(options.out);
  std::cout << "wrote " << written << " QPs to " << directory.string() << "\n";
  return 0;
}

}  // namespace

void addExportQpCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<ExportOptions>();
  CLI::App* command = app.add_subcommand(
      "export-qp", "write the controller's QPs of a perfect-tracking run (docs/qp-format.md)");
  command->add_option("--reference", options->reference,
                      "reference trajectory file (default: the built-in lap)");
  command->add_option("--corridor", options->corridor, "corridor file (with --reference)");
  command->add_option("--out", options->out, "output folder")->required();
  command->add_option("--every", options->every, "write every K-th step")
      ->check(numberIn(1, 1000000));
  command->add_option("--steps", options->steps, "planner steps to run")
      ->check(numberIn(1, 1000000));
  command->add_option("--horizon", options->horizon, "MPC stages N")
      ->check(validatedBy<MpcSettings, int>([](MpcSettings& s, int v) { s.horizon = v; }));
  command->callback([options, &exit_code] {
    try {
      exit_code = exportQps(*options);
    } catch (const std::exception& error) {
      std::cerr << "cmpcc export-qp: error: " << error.what() << "\n";
      exit_code = 2;
    }
  });
}

}  // namespace cmpcc::cli
