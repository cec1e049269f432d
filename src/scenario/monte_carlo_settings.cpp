#include "cmpcc/scenario/monte_carlo_settings.hpp"

#include <limits>
#include <stdexcept>
#include <string>

#include "cmpcc/core/number_text.hpp"

namespace cmpcc::scenario {
namespace {

using S = MonteCarloSettings;

constexpr double kUnbounded = std::numeric_limits<double>::infinity();

constexpr DrawRangeField range(const char* name, DrawRange S::*field, const char* unit,
                               SettingRange bounds, const char* help) {
  return {realSetting<S>(name, nullptr, unit, bounds, help).description, field};
}

// The bounds are what the draw can apply (magnitudes >= 0, factors > 0, the hit's start a
// fraction of the flight); their sizes are the scenario's business (docs/formats.md).
constexpr DrawRangeField kRanges[] = {
    range("hit_impulse", &S::hit_impulse, "N s", closedRange(0.0, kUnbounded),
          "Impulse of one hit, delivered as a constant force over hit_duration in a drawn "
          "direction (hit_direction)."),
    range("hit_time", &S::hit_time, "", closedRange(0.0, 1.0),
          "Start of the hit as a fraction of the flight's nominal length (the reference's "
          "duration times the laps, or the duration); cannot be off (turn hit_impulse off)."),
    range("wind_speed", &S::wind_speed, "m/s", closedRange(0.0, kUnbounded),
          "Constant wind speed in a drawn direction (wind_direction), added to the scenario's."),
    range("gust_intensity", &S::gust_intensity, "m/s", closedRange(0.0, kUnbounded),
          "Gust intensity: the stationary standard deviation per axis of a gust process."),
    range("position_noise", &S::position_noise, "m", closedRange(0.0, kUnbounded),
          "Standard deviation per axis of the odometry's position noise."),
    range("velocity_noise", &S::velocity_noise, "m/s", closedRange(0.0, kUnbounded),
          "Standard deviation per axis of the odometry's velocity noise."),
    range("odometry_delay", &S::odometry_delay, "s", closedRange(0.0, kUnbounded),
          "Delay of the odometry's samples."),
    range("mass_factor", &S::mass_factor, "", openRange(0.0, kUnbounded),
          "True mass / nominal, multiplying the scenario's own mismatch."),
    range("drag_factor", &S::drag_factor, "", closedRange(0.0, kUnbounded),
          "True drag coefficient / nominal, multiplying the scenario's own mismatch."),
    range("motor_factor", &S::motor_factor, "", openRange(0.0, kUnbounded),
          "True thrust coefficient / nominal, multiplying the scenario's own mismatch."),
    range("start_offset", &S::start_offset, "m", closedRange(0.0, kUnbounded),
          "Distance of the initial position from the reference's start, in a direction uniform "
          "on the sphere."),
    range("obstacle_speed", &S::obstacle_speed, "m/s", closedRange(0.0, kUnbounded),
          "Speed of a ball not in the global map crossing the reference horizontally at right "
          "angles, on it when a vehicle on time is there (0: standing on it); off adds none."),
    range("obstacle_crossing", &S::obstacle_crossing, "", closedRange(0.0, 1.0),
          "Where and when the ball crosses, as a fraction of the reference's duration; cannot "
          "be off (turn obstacle_speed off)."),
    range("obstacle_radius", &S::obstacle_radius, "m", openRange(0.0, kUnbounded),
          "Radius of the crossing ball; cannot be off (turn obstacle_speed off)."),
};

constexpr SettingField<S> kFields[] = {
    realSetting<S>("hit_duration", &S::hit_duration, "s", openRange(0.0, kUnbounded),
                   "Duration of a hit's constant force."),
    realSetting<S>("gust_correlation_time", &S::gust_correlation_time, "s",
                   openRange(0.0, kUnbounded), "Correlation time of the drawn gust process."),
    flagSetting<S>("keep_scenario_disturbances", &S::keep_scenario_disturbances,
                   "Keep the scenario's own disturbances (fans, hits, wind, gusts, mismatch) "
                   "under the drawn ones; off flies the drawn ones alone (the scenario file's "
                   "`scenario_disturbances`)."),
};

[[noreturn]] void failBound(const DrawRangeField& field, const char* bound, double value) {
  const std::string name = std::string("MonteCarloSettings.") + field.description.key + bound;
  throw std::invalid_argument(settingValueProblem(name, field.description, &value, 1));
}

}  // namespace

const char* toString(DirectionDistribution distribution) {
  return distribution == DirectionDistribution::horizontal ? "horizontal" : "sphere";
}

DrawRangeFields monteCarloRangeFields() { return {kRanges, sizeof(kRanges) / sizeof(kRanges[0])}; }

SettingFields<MonteCarloSettings> monteCarloSettingFields() {
  return {kFields, sizeof(kFields) / sizeof(kFields[0])};
}

void MonteCarloSettings::validate() const {
  if (!hit_time.enabled) {
    throw std::invalid_argument(
        "MonteCarloSettings.hit_time: off is not allowed: a range in [0, 1] (turn hit_impulse "
        "off instead)");
  }
  if (!obstacle_crossing.enabled || !obstacle_radius.enabled) {
    throw std::invalid_argument(
        std::string("MonteCarloSettings.") +
        (obstacle_crossing.enabled ? "obstacle_radius" : "obstacle_crossing") +
        ": off is not allowed (turn obstacle_speed off instead)");
  }
  for (const DrawRangeField& field : monteCarloRangeFields()) {
    const DrawRange& range = this->*field.range;
    if (!range.enabled) continue;
    if (!settingValueAllowed(field.description, range.min)) failBound(field, ".min", range.min);
    if (!settingValueAllowed(field.description, range.max)) failBound(field, ".max", range.max);
    if (range.max < range.min) {
      throw std::invalid_argument(std::string("MonteCarloSettings.") + field.description.key +
                                  ".max: " + shortestNumberText(range.max) + " is not >= min (" +
                                  shortestNumberText(range.min) + ")");
    }
  }
  checkSettingFields(monteCarloSettingFields(), *this, "MonteCarloSettings.");
}

}  // namespace cmpcc::scenario
