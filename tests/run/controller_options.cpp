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

ControllerOptions everyOption() {
  ControllerOptions options;
  options.rho = 0.02;
  options.horizon = 32;
  options.progress_rate_max = 1.05;
  options.jerk_limit = 6.5;
  options.observer_gain = 0.25;
  options.progress_rate_weight = 0.0;  // set to zero is set: it must survive every round trip
  options.clock_weight = 0.1;
  options.tube_margin = 0.1 / 3.0;  // no short decimal: the text must still read back exactly
  options.tube_slack_weight = 250.0;
  options.no_observer = true;
  options.no_lag_compensation = true;
  options.hard_tube = true;
  options.no_tube = true;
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
  applyControllerOptions(everyOption(), settings);
  EXPECT_EQ(settings.mpc.progress_weight, 0.02);
  EXPECT_EQ(settings.mpc.horizon, 32);
  EXPECT_EQ(settings.mpc.progress_rate_max, 1.05);
  EXPECT_EQ(settings.mpc.jerk_limit(0), 6.5);
  EXPECT_EQ(settings.mpc.jerk_limit(2), 6.5);
  EXPECT_EQ(settings.disturbance_observer.gain, 0.25);
  EXPECT_FALSE(settings.disturbance_observer.enabled);
  EXPECT_EQ(settings.acceleration_lag.norm(), 0.0);
  EXPECT_EQ(settings.mpc.progress_rate_weight, 0.0);
  EXPECT_EQ(settings.mpc.clock_weight, 0.1);
  EXPECT_EQ(settings.mpc.tube_margin, 0.1 / 3.0);
  EXPECT_EQ(settings.mpc.tube_slack_weight, 250.0);
  EXPECT_FALSE(settings.mpc.soft_tube);
  EXPECT_FALSE(settings.mpc.tube_constraints);
}

TEST(ControllerOptions, ArgumentsAreTheFlyOptionsInAFixedOrder) {
  ControllerOptions options;
  options.no_tube = true;
  options.tube_margin = 0.1 / 3.0;
  options.horizon = 40;
  const std::vector<std::string> expected = {"--horizon", "40", "--tube-margin",
                                             "0.03333333333333333", "--no-tube"};
  EXPECT_EQ(controllerArguments(options), expected);
  EXPECT_EQ(std::stod(controllerArguments(options)[3]), 0.1 / 3.0);
  EXPECT_FALSE(options.empty());
}

TEST(ControllerOptions, JsonReadsBackToTheSameOptions) {
  const ControllerOptions options = everyOption();
  const nlohmann::json json = controllerOptionsJson(options);
  EXPECT_EQ(json.size(), 13u);
  const ControllerOptions back = controllerOptionsFromJson(nlohmann::json::parse(json.dump()));
  EXPECT_EQ(controllerOptionsJson(back), json);
  EXPECT_EQ(controllerArguments(back), controllerArguments(options));
  EXPECT_EQ(*back.tube_margin, 0.1 / 3.0);
  EXPECT_EQ(*back.progress_rate_weight, 0.0);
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
  ControllerOptions options;
  options.horizon = 2;
  try {
    validateControllerOptions(options);
    FAIL() << "a horizon of 2 was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("setting mpc.horizon"), std::string::npos)
        << error.what();
    EXPECT_NE(std::string(error.what()).find(R"({"horizon":2})"), std::string::npos)
        << error.what();
  }
  options.horizon.reset();
  options.observer_gain = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(validateControllerOptions(options), std::invalid_argument);
}

}  // namespace
}  // namespace cmpcc::run

namespace cmpcc::run {
namespace {

TEST(ControllerOptions, SetAssignmentsParseApplyLastAndRoundTrip) {
  ControllerOptions options;
  options.horizon = 30;
  // Given out of the description's order, one key twice: kept once, in the table's order.
  addSetting(options, parseSettingAssignment("solver.max_iterations=30"));
  addSetting(options, parseSettingAssignment("mpc.jerk_limit=1,2,0.1"));
  addSetting(options, parseSettingAssignment("mpc.soft_tube=false"));
  addSetting(options, parseSettingAssignment("mpc.horizon=40"));
  addSetting(options, parseSettingAssignment("solver.max_iterations=12"));
  addSetting(options, parseSettingAssignment("mpc.tube_margin=0.1"));
  ASSERT_EQ(options.settings.size(), 5u);
  const std::vector<std::string> expected = {"--horizon", "30",
                                             "--set",     "mpc.horizon=40",
                                             "--set",     "mpc.jerk_limit=1,2,0.1",
                                             "--set",     "mpc.soft_tube=false",
                                             "--set",     "mpc.tube_margin=0.1",
                                             "--set",     "solver.max_iterations=12"};
  EXPECT_EQ(controllerArguments(options), expected);
  // Applied after the other options: --set mpc.horizon wins over --horizon.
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
  // The arguments parse back to the same assignments.
  ControllerOptions reparsed;
  const std::vector<std::string> arguments = controllerArguments(options);
  for (std::size_t i = 0; i + 1 < arguments.size(); ++i) {
    if (arguments[i] == "--set") addSetting(reparsed, parseSettingAssignment(arguments[i + 1]));
  }
  EXPECT_EQ(reparsed.settings, options.settings);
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
