// `--scenario NAME|FILE`, shared by fly, plan and check: a built-in scenario by name, else a
// scenario file (planned when it has a world).

#include <string>
#include <vector>

#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/scenario/scenario_file.hpp"
#include "commands.hpp"

namespace cmpcc::cli {

scenario::Scenario loadScenarioArgument(const std::string& name_or_file) {
  for (const std::string& name : scenario::builtinScenarioNames()) {
    if (name == name_or_file) return scenario::builtinScenario(name);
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

}  // namespace cmpcc::cli
