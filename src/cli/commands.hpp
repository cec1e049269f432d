#pragma once
// Each subcommand of `cmpcc` lives in its own file and registers itself on the app here.
// A registered command stores its handler with CLI::App::callback; the handler returns the
// process exit code through the shared `exit_code`.

#include <CLI/CLI.hpp>

namespace cmpcc::cli {
void addCheckCommand(CLI::App& app, int& exit_code);
void addReportCommand(CLI::App& app, int& exit_code);
void addFlyCommand(CLI::App& app, int& exit_code);
void addBenchCommand(CLI::App& app, int& exit_code);
void addExportQpCommand(CLI::App& app, int& exit_code);
}  // namespace cmpcc::cli
