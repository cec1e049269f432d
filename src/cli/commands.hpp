#pragma once
// Each subcommand of `cmpcc` lives in its own file and registers itself on the app here.
// A registered command stores its handler with CLI::App::callback; the handler returns the
// process exit code through the shared `exit_code`.

#include <CLI/CLI.hpp>
#include <string>

#include "cmpcc/run/scenario_argument.hpp"

namespace cmpcc::cli {
void addPlanCommand(CLI::App& app, int& exit_code);
void addScenarioCommand(CLI::App& app, int& exit_code);

// `--scenario NAME|FILE` and the list of built-in names, shared with the Python package.
using run::builtinScenarioList;
using run::loadScenarioArgument;
void addCheckCommand(CLI::App& app, int& exit_code);
void addReportCommand(CLI::App& app, int& exit_code);
void addFlyCommand(CLI::App& app, int& exit_code);
void addBenchCommand(CLI::App& app, int& exit_code);
void addExportQpCommand(CLI::App& app, int& exit_code);
void addMonteCarloCommand(CLI::App& app, int& exit_code);
void addMergeCommand(CLI::App& app, int& exit_code);
void addSettingsCommand(CLI::App& app, int& exit_code);
}  // namespace cmpcc::cli
