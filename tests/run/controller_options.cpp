// run::ControllerOptions: what `cmpcc fly` and `cmpcc montecarlo` take, written into the
// controller's settings, into a replay command and into a study's summary.json, and read back.

#include "cmpcc/run/controller_options.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace cmpcc::run {
namespace {

// Every setting's own option (SettingDescription::option) with a value: the 13 options the
// commands had before they were description entries, and the later ones.
ControllerOptions everyOption() {
  ControllerOptions options;
  for (const char* argument :
       {"--rho=0.02", "--horizon=32", "--vt-max=1.05", "--jerk-limit=6.5", "--observer-gain=0.25",
        // set to zero is set: it must survive every round trip
        "--progress-rate-weight=0", "--clock-weight=0.1",
        // no short decimal: the text must still read back exactly
        "--tube-margin=0.03333333333333333", "--tube-slack-weight=250", "--no-observer",
        "--no-lag-compensation", "--hard-tube", "--no-tube", "--max-iterations=30",
        "--corridor-source=2"}) {
    const std::string text = argument;
    const std::size_t equals = text.find('=');
    const std::string name = text.substr(2, equals == std::string::npos ? equals : equals - 2);
    const SettingDescription* setting = nullptr;
    for (const SettingDescription& candidate : controllerSettingsDescription()) {
      if (candidate.option != nullptr && name == candidate.option) setting = &candidate;
    }
    if (setting == nullptr) throw std::invalid_argument("no option --" + name);
    addSetting(options,
               optionAssignment(*setting, equals == std::string::npos ? std::string()
                                                                      : text.substr(equals + 1)));
  }
  return options;
}

TEST(ControllerOptions, NoneLeavesTheSettingsAsTheyAre) {
  const ControllerOptions none;
  EXPECT_TRUE(none.empty());
  EXPECT_TRUE(controllerArguments(none).empty());
  EXPECT_EQ(controllerOptionsJson(none).dump(), "{}");
  ControllerSettings settings;
  settings.mpc.horizon = 17;
  applyControllerOptions(none, settings);
  EXPECT_EQ(settings.mpc.horizon, 17);
  EXPECT_TRUE(settings.mpc.tube_constraints);
}

TEST(ControllerOptions, EveryOptionReachesItsField) {
  ControllerSettings settings;
  settings.acceleration_lag = Eigen::Vector3d(0.1, 0.1, 0.2);  // as a simulated flight has it
  applyControllerOptions(everyOption(), settings);
  EXPECT_EQ(settings.mpc.progress_weight, 0.02);
  EXPECT_EQ(settings.mpc.horizon, 32);
  EXPECT_EQ(settings.mpc.progress_rate_max, 1.05);
  EXPECT_EQ(settings.mpc.jerk_limit, Eigen::Vector3d::Constant(6.5));
  EXPECT_EQ(settings.disturbance_observer.gain, 0.25);
  EXPECT_FALSE(settings.disturbance_observer.enabled);
  EXPECT_EQ(settings.acceleration_lag, Eigen::Vector3d::Zero());
  EXPECT_EQ(settings.mpc.progress_rate_weight, 0.0);
  EXPECT_EQ(settings.mpc.clock_weight, 0.1);
  EXPECT_EQ(settings.mpc.tube_margin, 0.1 / 3.0);
  EXPECT_EQ(settings.mpc.tube_slack_weight, 250.0);
  EXPECT_FALSE(settings.mpc.soft_tube);
  EXPECT_FALSE(settings.mpc.tube_constraints);
  EXPECT_EQ(settings.solver.max_iterations, 30);
  EXPECT_EQ(settings.corridor_source, 2);
}

TEST(ControllerOptions, ArgumentsSpellEachAssignmentByItsOptionWhereItCan) {
  ControllerOptions options;
  addSetting(options, parseSettingAssignment("mpc.tube_constraints=false"));
  addSetting(options, parseSettingAssignment("mpc.tube_margin=0.03333333333333333"));
  addSetting(options, parseSettingAssignment("mpc.horizon=40"));
  const std::vector<std::string> expected = {"--horizon", "40", "--no-tube", "--tube-margin",
                                             "0.03333333333333333"};
  // In the description's order (mpc.tube_constraints comes before mpc.tube_margin).
  EXPECT_EQ(controllerArguments(options), expected);
  EXPECT_EQ(std::stod(controllerArguments(options)[4]), 0.1 / 3.0);
  EXPECT_FALSE(options.empty());
  // A switch says only its own value; a vector3 option one number when the axes agree.
  ControllerOptions other;
  addSetting(other, parseSettingAssignment("mpc.jerk_limit=30,30,30"));
  addSetting(other, parseSettingAssignment("mpc.tube_constraints=true"));
  addSetting(other, parseSettingAssignment("acceleration_lag=0,0,0.1"));
  const std::vector<std::string> spelt = {"--jerk-limit", "30",
                                          "--set",        "mpc.tube_constraints=true",
                                          "--set",        "acceleration_lag=0,0,0.1"};
  EXPECT_EQ(controllerArguments(other), spelt);
  ControllerOptions uneven;
  addSetting(uneven, parseSettingAssignment("mpc.jerk_limit=20,20,10"));
  EXPECT_EQ(controllerArgumentsText(uneven), "--jerk-limit 20,20,10");
}

TEST(ControllerOptions, JsonAndArgumentsReadBackToTheSameOptions) {
  const ControllerOptions options = everyOption();
  const nlohmann::json json = controllerOptionsJson(options);
  ASSERT_EQ(json.size(), 1u);
  EXPECT_EQ(json.at("set").size(), 15u);
  const ControllerOptions back = controllerOptionsFromJson(nlohmann::json::parse(json.dump()));
  EXPECT_EQ(back.settings, options.settings);
  EXPECT_EQ(controllerArguments(back), controllerArguments(options));
  // The arguments are the options again: each --OPTION [VALUE] or --set KEY=VALUE.
  const std::vector<std::string> arguments = controllerArguments(options);
  ControllerOptions reparsed;
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    if (arguments[i] == "--set") {
      addSetting(reparsed, parseSettingAssignment(arguments[++i]));
      continue;
    }
    const SettingDescription* setting = nullptr;
    for (const SettingDescription& candidate : controllerSettingsDescription()) {
      if (candidate.option != nullptr && arguments[i] == std::string("--") + candidate.option) {
        setting = &candidate;
      }
    }
    ASSERT_NE(setting, nullptr) << arguments[i];
    addSetting(reparsed, optionAssignment(
                             *setting, setting->option_is_switch ? std::string() : arguments[++i]));
  }
  EXPECT_EQ(reparsed.settings, options.settings);
}

// summary.json of a study recorded before the options were assignments: its keys still load, as
// the same settings, and a later "set" of the same setting wins.
TEST(ControllerOptions, OldSummaryKeysLoadAsTheirSettings) {
  const nlohmann::json old = nlohmann::json::parse(
      R"({"clock_weight": 0.1, "hard_tube": true, "horizon": 32, "jerk_limit": 6.5,
          "no_lag_compensation": true, "no_observer": true, "no_tube": true,
          "observer_gain": 0.25, "progress_rate_max": 1.05, "progress_rate_weight": 0.0,
          "rho": 0.02, "tube_margin": 0.03333333333333333, "tube_slack_weight": 250.0,
          "set": {"solver.max_iterations": 30, "corridor_source": 2}})");
  const ControllerOptions loaded = controllerOptionsFromJson(old);
  EXPECT_EQ(loaded.settings, everyOption().settings);
  // A switch recorded as false was not given.
  EXPECT_TRUE(controllerOptionsFromJson(nlohmann::json::parse(R"({"no_tube": false})")).empty());
  const ControllerOptions both = controllerOptionsFromJson(
      nlohmann::json::parse(R"({"rho": 0.02, "set": {"mpc.progress_weight": 0.5}})"));
  ASSERT_EQ(both.settings.size(), 1u);
  EXPECT_EQ(both.settings[0].values, std::vector<double>{0.5});
}

TEST(ControllerOptions, BadJsonAndBadValuesAreNamed) {
  try {
    controllerOptionsFromJson(nlohmann::json::parse(R"({"horizon": 20, "tube": false})"));
    FAIL() << "an unknown key was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("unknown option 'tube'"), std::string::npos)
        << error.what();
  }
  EXPECT_THROW(controllerOptionsFromJson(nlohmann::json::parse(R"({"horizon": "many"})")),
               nlohmann::json::exception);
  EXPECT_THROW(controllerOptionsFromJson(nlohmann::json::parse(R"({"horizon": 2})")),
               std::invalid_argument);
  // A value out of range through an option names the setting and the value (the command line
  // adds the option).
  try {
    optionAssignment(*findSetting("mpc.jerk_limit"), "0");
    FAIL() << "a jerk bound of 0 was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_EQ(std::string(error.what()),
              "setting mpc.jerk_limit: 0,0,0 is not in [0.01, 1000] (x)");
  }
  EXPECT_THROW(optionAssignment(*findSetting("disturbance_observer.gain"), "nan"),
               std::invalid_argument);
  // A rule between fields: validateControllerOptions names it with the options' JSON.
  ControllerOptions options;
  addSetting(options, parseSettingAssignment("mpc.progress_rate_max=0.5"));
  addSetting(options, parseSettingAssignment("mpc.progress_rate_min=0.6"));
  try {
    validateControllerOptions(options);
    FAIL() << "progress_rate_min above progress_rate_max accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("mpc.progress_rate_min"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace cmpcc::run

namespace cmpcc::run {
namespace {

TEST(ControllerOptions, SetAssignmentsParseApplyLastAndRoundTrip) {
  ControllerOptions options;
  addSetting(options, optionAssignment(*findSetting("mpc.horizon"), "30"));
  // Given out of the description's order, one key twice: kept once, in the table's order.
  addSetting(options, parseSettingAssignment("solver.max_iterations=30"));
  addSetting(options, parseSettingAssignment("mpc.jerk_limit=1,2,0.1"));
  addSetting(options, parseSettingAssignment("mpc.soft_tube=false"));
  addSetting(options, parseSettingAssignment("mpc.horizon=40"));
  addSetting(options, parseSettingAssignment("solver.max_iterations=12"));
  addSetting(options, parseSettingAssignment("mpc.tube_margin=0.1"));
  ASSERT_EQ(options.settings.size(), 5u);
  // --set mpc.horizon=40 after --horizon 30: one assignment of the key, the later.
  const std::vector<std::string> expected = {
      "--horizon",     "40",  "--jerk-limit",     "1,2,0.1", "--hard-tube",
      "--tube-margin", "0.1", "--max-iterations", "12"};
  EXPECT_EQ(controllerArguments(options), expected);
  ControllerSettings settings;
  applyControllerOptions(options, settings);
  EXPECT_EQ(settings.mpc.horizon, 40);
  EXPECT_EQ(settings.solver.max_iterations, 12);
  EXPECT_EQ(settings.mpc.jerk_limit, Eigen::Vector3d(1, 2, 0.1));
  EXPECT_FALSE(settings.mpc.soft_tube);
  EXPECT_EQ(settings.mpc.tube_margin, 0.1);
  // JSON: numbers, an array for a vector, a boolean for a flag; it reads back to the same.
  const nlohmann::json json = controllerOptionsJson(options);
  EXPECT_EQ(json.at("set").dump(),
            R"({"mpc.horizon":40,"mpc.jerk_limit":[1.0,2.0,0.1],"mpc.soft_tube":false,)"
            R"("mpc.tube_margin":0.1,"solver.max_iterations":12})");
  const ControllerOptions back = controllerOptionsFromJson(nlohmann::json::parse(json.dump()));
  EXPECT_EQ(back.settings, options.settings);
  EXPECT_EQ(controllerArguments(back), controllerArguments(options));
  EXPECT_NO_THROW(validateControllerOptions(options));
}

TEST(ControllerOptions, BadSetAssignmentsNameTheKeyAndTheValue) {
  const auto message = [](const std::string& text) {
    try {
      parseSettingAssignment(text);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("solver.max_iterations=0"),
            "setting solver.max_iterations: 0 is not in [1, 1000]");
  EXPECT_EQ(message("solver.max_iterations=2.5"),
            "setting solver.max_iterations: 2.5 is not an integer");
  EXPECT_EQ(message("solver.max_iterations=many"),
            "setting solver.max_iterations: 'many' is not an integer");
  EXPECT_EQ(message("mpc.dt=nan"), "setting mpc.dt: 'nan' is not a finite number");
  EXPECT_EQ(message("mpc.jerk_limit=1,2"),
            "setting mpc.jerk_limit: '1,2' is not x,y,z (three finite numbers)");
  EXPECT_EQ(message("mpc.soft_tube=maybe"), "setting mpc.soft_tube: 'maybe' is not true or false");
  EXPECT_EQ(message("mpc.bogus=1"),
            "setting mpc.bogus: unknown setting (`cmpcc settings` lists them)");
  EXPECT_EQ(message("mpc.horizon"), "'mpc.horizon' is not KEY=VALUE");
  EXPECT_EQ(message("=1"), "'=1' is not KEY=VALUE");
  // From JSON: the same checks.
  EXPECT_THROW(controllerOptionsFromJson(nlohmann::json::parse(R"({"set": {"mpc.horizon": 2}})")),
               std::invalid_argument);
  EXPECT_THROW(controllerOptionsFromJson(nlohmann::json::parse(R"({"set": {"mpc.bogus": 2}})")),
               std::invalid_argument);
  EXPECT_THROW(controllerOptionsFromJson(nlohmann::json::parse(R"({"set": [1]})")),
               std::invalid_argument);
  // A rule between fields: validateControllerOptions names it.
  ControllerOptions options;
  addSetting(options, parseSettingAssignment("mpc.progress_rate_min=2"));
  try {
    validateControllerOptions(options);
    FAIL() << "progress_rate_min above progress_rate_max accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("setting mpc.progress_rate_max"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace cmpcc::run
