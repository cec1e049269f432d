#include "cmpcc/run/scenario_argument.hpp"

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/scenario/scenario_file.hpp"

namespace cmpcc::run {

scenario::Scenario loadScenarioArgument(const std::string& name_or_file) {
  for (const std::string& name : scenario::builtinScenarioNames()) {
    if (name == name_or_file) return scenario::builtinScenario(name);
  }
  // Anything else must be a file; a name that is neither gets the list of names, which is
  // likelier what was meant than "no such file".
  std::error_code error;
  if (!std::filesystem::exists(name_or_file, error)) {
    throw std::invalid_argument("--scenario '" + name_or_file + "': neither a built-in scenario (" +
                                builtinScenarioList() + ") nor a scenario file");
  }
  return scenario::loadScenario(name_or_file);
}

std::string builtinScenarioList() {
  std::string list;
  for (const std::string& name : scenario::builtinScenarioNames()) {
    list += (list.empty() ? "" : ", ") + name;
  }
  return list;
}

}  // namespace cmpcc::run
