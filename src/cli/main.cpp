#include <exception>
#include <iostream>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"cmpcc: corridor-based model predictive contouring control for drones"};
  app.require_subcommand(1);
  int exit_code = 0;
  cmpcc::cli::addFlyCommand(app, exit_code);
  cmpcc::cli::addBenchCommand(app, exit_code);
  cmpcc::cli::addExportQpCommand(app, exit_code);
  cmpcc::cli::addReportCommand(app, exit_code);
  cmpcc::cli::addCheckCommand(app, exit_code);
  cmpcc::cli::addPlanCommand(app, exit_code);
  cmpcc::cli::addScenarioCommand(app, exit_code);
  cmpcc::cli::addMonteCarloCommand(app, exit_code);
  cmpcc::cli::addMergeCommand(app, exit_code);
  cmpcc::cli::addSettingsCommand(app, exit_code);
  app.add_subcommand("version", "print the version")->callback([] {
    std::cout << "cmpcc " << CMPCC_VERSION << "\n";
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    return code == 0 ? 0 : 2;
  } catch (const std::exception& error) {
    std::cerr << "cmpcc: error: " << error.what() << "\n";
    return 2;
  }
  return exit_code;
}
