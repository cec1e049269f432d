// `cmpcc report RUN_DIR`: (re-)creates RUN_DIR/report.html from the run's summary.json and
// report_data.json (docs/report.md).

#include <exception>
#include <iostream>
#include <memory>
#include <string>

#include "cmpcc/report/report_writer.hpp"
#include "commands.hpp"

namespace cmpcc::cli {

void addReportCommand(CLI::App& app, int& exit_code) {
  auto run_dir = std::make_shared<std::string>();
  CLI::App* command = app.add_subcommand("report",
                                         "write RUN_DIR/report.html (self-contained: open it "
                                         "offline) from summary.json and report_data.json");
  command->add_option("RUN_DIR", *run_dir, "a run's output folder, e.g. the one `cmpcc fly` wrote")
      ->required();
  command->callback([run_dir, &exit_code] {
    try {
      std::cout << report::writeReport(*run_dir) << "\n";
      exit_code = 0;
    } catch (const std::exception& error) {
      std::cerr << "cmpcc report: error: " << error.what() << "\n";
      exit_code = 2;
    }
  });
}

}  // namespace cmpcc::cli
