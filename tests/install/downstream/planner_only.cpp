// The planner (cmpcc::planner): its settings table and defaults.
#include <cmpcc/planning/global_planner.hpp>

#include <iostream>

int main() {
  cmpcc::planning::PlannerSettings settings;
  settings.validate();
  std::cout << "planner: " << cmpcc::planning::plannerSettingFields().size() << " settings\n";
  return cmpcc::planning::plannerSettingFields().size() == 0 ? 1 : 0;
}
