// The controller (cmpcc::controller, with the solver and the geometry it links): its settings
// description and defaults, without the planner.
#include <cmpcc/mpc/controller_settings.hpp>
#include <cmpcc/mpc/settings_description.hpp>

#include <iostream>

int main() {
  cmpcc::ControllerSettings settings;
  settings.validate();
  const cmpcc::SettingDescription* horizon = cmpcc::findSetting("mpc.horizon");
  if (horizon == nullptr) return 1;
  const double value = cmpcc::settingValue(settings, *horizon).at(0);
  std::cout << "controller: " << cmpcc::controllerSettingsDescription().size()
            << " settings, mpc.horizon " << value << "\n";
  return value == settings.mpc.horizon ? 0 : 1;
}
