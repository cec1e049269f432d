// The description of every controller setting (cmpcc/mpc/settings_description.hpp) against the
// settings themselves: every field is listed once with its range, the defaults are inside, the
// ends of each range are accepted by setSetting and validate() and a value just outside is
// rejected naming the key, and a controller at each end of each range flies a few steps of the
// test lap within loose bounds of time and memory.

#include "cmpcc/mpc/settings_description.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "cmpcc/mpc/controller.hpp"
#include "mpc/test_track.hpp"
#include "support/measured.hpp"

namespace cmpcc {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

bool isDiscrete(const SettingDescription& setting) {
  return setting.kind == SettingKind::integer || setting.kind == SettingKind::flag;
}

std::vector<double> repeated(const SettingDescription& setting, double value) {
  return std::vector<double>(setting.kind == SettingKind::vector3 ? 3 : 1, value);
}

// The accepted ends of the range: an end itself, or the nearest representable value inside an
// open end; none where unbounded.
std::vector<double> insideEnds(const SettingDescription& setting) {
  std::vector<double> ends;
  if (std::isfinite(setting.lower)) {
    ends.push_back(!setting.lower_open   ? setting.lower
                   : isDiscrete(setting) ? setting.lower + 1.0
                                         : std::nextafter(setting.lower, kInfinity));
  }
  if (std::isfinite(setting.upper)) {
    ends.push_back(!setting.upper_open   ? setting.upper
                   : isDiscrete(setting) ? setting.upper - 1.0
                                         : std::nextafter(setting.upper, -kInfinity));
  }
  return ends;
}

// A value just outside each finite end.
std::vector<double> outsideEnds(const SettingDescription& setting) {
  std::vector<double> values;
  if (std::isfinite(setting.lower)) {
    values.push_back(setting.lower_open    ? setting.lower
                     : isDiscrete(setting) ? setting.lower - 1.0
                                           : std::nextafter(setting.lower, -kInfinity));
  }
  if (std::isfinite(setting.upper)) {
    values.push_back(setting.upper_open    ? setting.upper
                     : isDiscrete(setting) ? setting.upper + 1.0
                                           : std::nextafter(setting.upper, kInfinity));
  }
  return values;
}

// The settings with `key` at `values`, and the one rule between fields kept: progress_rate_max
// above progress_rate_min.
ControllerSettings withSetting(const SettingDescription& setting,
                               const std::vector<double>& values) {
  ControllerSettings settings;
  setSetting(settings, setting, values);
  if (settings.mpc.progress_rate_min >= settings.mpc.progress_rate_max) {
    settings.mpc.progress_rate_max = 10.0;
  }
  return settings;
}

// Writes the field through its part's own table, without any check.
template <class Settings>
bool writeIn(const SettingFields<Settings>& fields, const std::string& name, Settings& part,
             const std::vector<double>& values) {
  for (const SettingField<Settings>& field : fields) {
    if (name == field.description.key) {
      writeSettingField(field, part, values.data());
      return true;
    }
  }
  return false;
}

void writeAroundSetSetting(ControllerSettings& settings, const std::string& key,
                           const std::vector<double>& values) {
  const std::size_t dot = key.find('.');
  const std::string part = dot == std::string::npos ? "" : key.substr(0, dot);
  const std::string name = key.substr(dot == std::string::npos ? 0 : dot + 1);
  const bool written =
      part == "mpc"          ? writeIn(mpcSettingFields(), name, settings.mpc, values)
      : part == "solver"     ? writeIn(ipmSettingFields(), name, settings.solver, values)
      : part == "projection" ? writeIn(projectionSettingFields(), name, settings.projection, values)
      : part == "tube"       ? writeIn(tubeSettingFields(), name, settings.tube, values)
      : part == "disturbance_observer"
          ? writeIn(disturbanceObserverSettingFields(), name, settings.disturbance_observer, values)
      : part == "envelope"
          ? writeIn(vehicleEnvelopeSettingFields(), name, settings.envelope, values)
      : part == "local_corridor"
          ? writeIn(local::localCorridorSettingFields(), name, settings.local_corridor, values)
      : name == "acceleration_lag"
          ? (settings.acceleration_lag = Eigen::Vector3d(values[0], values[1], values[2]), true)
      : name == "max_consecutive_failures"
          ? (settings.max_consecutive_failures = static_cast<int>(values[0]), true)
      : name == "max_estimate_age" ? (settings.max_estimate_age = values[0], true)
      : name == "corridor_source"  ? (settings.corridor_source = static_cast<int>(values[0]), true)
      : name == "local_stop_distance" ? (settings.local_stop_distance = values[0], true)
      : name == "local_seed_length"   ? (settings.local_seed_length = values[0], true)
      : name == "local_lead_faces"    ? (settings.local_lead_faces = values[0] != 0.0, true)
      : name == "local_slice_at_plan" ? (settings.local_slice_at_plan = values[0] != 0.0, true)
      : name == "local_escape_speed"  ? (settings.local_escape_speed = values[0], true)
                                      : false;
  ASSERT_TRUE(written) << key;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(SettingsDescription, ListsEveryFieldOnceInTheDocumentedOrder) {
  const std::vector<SettingDescription>& all = controllerSettingsDescription();
  EXPECT_EQ(all.size(), mpcSettingFields().size() + ipmSettingFields().size() +
                            projectionSettingFields().size() + tubeSettingFields().size() +
                            disturbanceObserverSettingFields().size() +
                            vehicleEnvelopeSettingFields().size() +
                            local::localCorridorSettingFields().size() + 9);
  std::set<std::string> keys;
  for (const SettingDescription& setting : all) {
    EXPECT_TRUE(keys.insert(setting.key).second) << "twice: " << setting.key;
    EXPECT_EQ(findSetting(setting.key), &setting) << setting.key;
    EXPECT_NE(std::string(setting.help), "") << setting.key;
    EXPECT_NE(setting.unit, nullptr) << setting.key;
    EXPECT_EQ(std::string(setting.rule), settingRuleText(setting)) << setting.key;
    EXPECT_FALSE(std::isnan(setting.lower) || std::isnan(setting.upper)) << setting.key;
    EXPECT_LT(setting.lower, setting.upper) << setting.key;
    for (const char c : std::string(setting.key)) {
      EXPECT_TRUE((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.')
          << setting.key;
    }
  }
  for (const char* key : {"mpc.horizon", "mpc.jerk_limit", "solver.max_iterations", "tube.window",
                          "projection.lost_distance", "disturbance_observer.gain",
                          "acceleration_lag", "max_consecutive_failures", "max_estimate_age",
                          "corridor_source", "local_stop_distance", "local_corridor.voxel_size"}) {
    EXPECT_NE(findSetting(key), nullptr) << key;
  }
  EXPECT_EQ(std::string(all.front().key), "mpc.dt");
  EXPECT_EQ(std::string(all.back().key), "local_escape_speed");
  EXPECT_EQ(findSetting("mpc.nothing"), nullptr);
  EXPECT_EQ(findSetting(""), nullptr);
  EXPECT_EQ(std::string(findSetting("mpc.horizon")->rule), "[5, 400]");
  EXPECT_EQ(std::string(findSetting("disturbance_observer.gain")->rule), "(0, 1]");
  EXPECT_EQ(std::string(findSetting("tube.parallel_tolerance")->rule), "[0, 1)");
  EXPECT_EQ(std::string(findSetting("mpc.soft_tube")->rule), "0 or 1");
}

TEST(SettingsDescription, DefaultsAreInsideTheirRangesAndValidate) {
  const ControllerSettings defaults;
  EXPECT_NO_THROW(defaults.validate());
  for (const SettingDescription& setting : controllerSettingsDescription()) {
    const std::vector<double> values = settingValue(defaults, setting);
    ASSERT_EQ(values.size(), setting.kind == SettingKind::vector3 ? 3u : 1u) << setting.key;
    for (const double value : values) {
      EXPECT_TRUE(settingValueAllowed(setting, value)) << setting.key << " = " << value;
    }
    // Writing the default back changes nothing.
    ControllerSettings copy;
    setSetting(copy, setting, values);
    EXPECT_EQ(settingValue(copy, setting), values) << setting.key;
  }
}

TEST(SettingsDescription, EndsAreAcceptedAndValuesJustOutsideRejectedNamingTheKey) {
  for (const SettingDescription& setting : controllerSettingsDescription()) {
    for (const double end : insideEnds(setting)) {
      ControllerSettings settings;
      EXPECT_NO_THROW(settings = withSetting(setting, repeated(setting, end)))
          << setting.key << " = " << end;
      EXPECT_EQ(settingValue(settings, setting), repeated(setting, end)) << setting.key;
      EXPECT_NO_THROW(settings.validate()) << setting.key << " = " << end;
    }
    std::vector<double> rejected = outsideEnds(setting);
    rejected.push_back(std::numeric_limits<double>::quiet_NaN());
    rejected.push_back(kInfinity);
    if (setting.kind == SettingKind::integer) rejected.push_back(setting.lower + 0.5);
    if (setting.kind == SettingKind::flag) rejected.push_back(0.5);
    for (const double value : rejected) {
      ControllerSettings settings;
      try {
        setSetting(settings, setting, repeated(setting, value));
        ADD_FAILURE() << setting.key << " = " << value << " was accepted";
      } catch (const std::invalid_argument& error) {
        EXPECT_TRUE(contains(error.what(), std::string("setting ") + setting.key + ":"))
            << error.what();
      }
      EXPECT_EQ(settingValue(settings, setting), settingValue(ControllerSettings{}, setting))
          << setting.key << ": a rejected value was written";
      // The same value written around setSetting: validate() rejects it, naming the key.
      if (setting.kind == SettingKind::flag) continue;  // a bool holds only 0 or 1
      if (setting.kind == SettingKind::integer &&
          (!std::isfinite(value) || value != std::floor(value))) {
        continue;
      }
      writeAroundSetSetting(settings, setting.key, repeated(setting, value));
      try {
        settings.validate();
        ADD_FAILURE() << setting.key << " = " << value << " passed validate()";
      } catch (const std::invalid_argument& error) {
        EXPECT_TRUE(contains(error.what(), std::string("setting ") + setting.key + ":"))
            << error.what();
      }
    }
  }
}

// The values written around setSetting, straight into the fields: validate() names the key and
// prints the value in the shortest round-trip form.
TEST(SettingsDescription, ValidateNamesTheKeyAndTheShortestValue) {
  ControllerSettings settings;
  settings.mpc.horizon = 0;
  try {
    settings.validate();
    FAIL() << "horizon 0 accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "setting mpc.horizon: 0 is not in [5, 400]");
  }
  settings = ControllerSettings();
  settings.mpc.dt = 1e-9;
  try {
    settings.validate();
    FAIL() << "dt 1e-9 accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "setting mpc.dt: 1e-09 is not in [0.005, 1]");
  }
  settings = ControllerSettings();
  settings.acceleration_lag.y() = 0.6;
  try {
    settings.validate();
    FAIL() << "lag 0.6 accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "setting acceleration_lag: 0,0.6,0 is not in [0, 0.5] (y)");
  }
  settings = ControllerSettings();
  settings.solver.tol_equality = 0.0;
  EXPECT_THROW(settings.validate(), std::invalid_argument);
  try {
    settings.solver.validate();
    FAIL() << "tolerance 0 accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "IpmSettings.tol_equality: 0 is not in (0, 1]");
  }
  settings = ControllerSettings();
  settings.max_estimate_age = std::numeric_limits<double>::quiet_NaN();
  try {
    settings.validate();
    FAIL() << "NaN accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "setting max_estimate_age: nan is not a finite number");
  }
  settings = ControllerSettings();
  settings.mpc.progress_rate_min = 2.0;
  try {
    settings.validate();
    FAIL() << "progress_rate_min above progress_rate_max accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "setting mpc.progress_rate_max: 1.1 is not > progress_rate_min (2)");
  }
}

TEST(SettingsDescription, SetSettingChecksCountKindAndKey) {
  ControllerSettings settings;
  const auto message = [&](const std::string& key, const std::vector<double>& values) {
    try {
      setSetting(settings, key, values);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("mpc.horizon", {0}), "setting mpc.horizon: 0 is not in [5, 400]");
  EXPECT_EQ(message("mpc.horizon", {20.5}), "setting mpc.horizon: 20.5 is not an integer");
  EXPECT_EQ(message("mpc.horizon", {20, 30}), "setting mpc.horizon: 20,30 is 2 values, expected 1");
  EXPECT_EQ(message("mpc.jerk_limit", {8}),
            "setting mpc.jerk_limit: 8 is 1 value, expected 3 (x,y,z)");
  EXPECT_EQ(message("mpc.jerk_limit", {8, 0, 8}),
            "setting mpc.jerk_limit: 8,0,8 is not in [0.01, 1000] (y)");
  EXPECT_EQ(message("mpc.soft_tube", {2}), "setting mpc.soft_tube: 2 is not 0 or 1");
  EXPECT_EQ(message("mpc.dt", {std::nextafter(1.0, 2.0)}),
            "setting mpc.dt: 1.0000000000000002 is not in [0.005, 1]");
  EXPECT_TRUE(contains(message("mpc.bogus", {1}), "setting mpc.bogus: unknown setting"));
  EXPECT_EQ(settingValue(settings, *findSetting("mpc.horizon")), std::vector<double>{20});
  EXPECT_EQ(message("solver.max_iterations", {30}), "accepted");
  EXPECT_EQ(settings.solver.max_iterations, 30);
  EXPECT_EQ(message("mpc.jerk_limit", {1, 2, 3}), "accepted");
  EXPECT_EQ(settings.mpc.jerk_limit, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(message("disturbance_observer.enabled", {0}), "accepted");
  EXPECT_FALSE(settings.disturbance_observer.enabled);
  EXPECT_EQ(settingValue(settings, *findSetting("disturbance_observer.enabled")),
            std::vector<double>{0});
  // A description that is not an entry of the table but has its key works too.
  SettingDescription copy = *findSetting("tube.window");
  setSetting(settings, copy, {7});
  EXPECT_EQ(settings.tube.window, 7);
}

// Every end of every range: a controller is built and flies 20 steps (1 s at the default dt) of the
// test lap without throwing, each within a loose time, all within a loose memory bound.
TEST(SettingsDescription, AControllerAtEachEndOfEachRangeFlies) {
  const Trajectory reference = scenario::figureEightReference();
  const Corridor corridor = scenario::figureEightCorridor();
  double slowest = 0.0;
  std::string slowest_case;
  int flown = 0;
  for (const SettingDescription& setting : controllerSettingsDescription()) {
    for (const double end : insideEnds(setting)) {
      const ControllerSettings settings = withSetting(setting, repeated(setting, end));
      const std::string name = std::string(setting.key) + " = " + std::to_string(end);
      const auto start = std::chrono::steady_clock::now();
      try {
        CmpccController controller(reference, corridor, settings);
        StateEstimate estimate{reference.position(0.0), Eigen::Vector3d::Zero()};
        double time = 0.0;
        for (int step = 0; step < 20; ++step) {
          const TrajectoryPlan& plan = controller.step(time, estimate);
          time += settings.mpc.dt;
          const PlanSample next = plan.sample(time);
          ASSERT_TRUE(next.position.allFinite()) << name;
          estimate = {next.position, next.velocity, time};
        }
      } catch (const std::exception& error) {
        ADD_FAILURE() << name << ": " << error.what();
      }
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (seconds > slowest) {
        slowest = seconds;
        slowest_case = name;
      }
      EXPECT_LT(seconds, 20.0) << name;
      ++flown;
    }
  }
  EXPECT_GT(flown, 100);
  CMPCC_EXPECT_MEASURED_LT("slowest controller at a range end (s), " + slowest_case, slowest, 20.0);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  CMPCC_EXPECT_MEASURED_LT("peak resident memory (MB)", usage.ru_maxrss / 1024.0, 1024.0);
}

}  // namespace
}  // namespace cmpcc
