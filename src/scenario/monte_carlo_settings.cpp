#include "cmpcc/scenario/monte_carlo_settings.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cmpcc/core/number_text.hpp"

namespace cmpcc::scenario {
namespace {

[[noreturn]] void fail(const std::string& field, const std::string& rule, double value) {
  std::ostringstream message;
  message << "MonteCarloSettings." << field << " = " << shortestNumberText(value) << ": must be "
          << rule;
  throw std::invalid_argument(message.str());
}

// lowest: the smallest allowed value; strict: the bound itself is excluded.
void checkRange(const char* name, const DrawRange& range, double lowest, bool strict) {
  if (!range.enabled) return;
  const std::string field(name);
  if (!std::isfinite(range.min)) fail(field + ".min", "finite", range.min);
  if (!std::isfinite(range.max)) fail(field + ".max", "finite", range.max);
  const bool ok = strict ? range.min > lowest : range.min >= lowest;
  if (!ok) {
    std::ostringstream rule;
    rule << (strict ? "> " : ">= ") << lowest;
    fail(field + ".min", rule.str(), range.min);
  }
  if (range.max < range.min) {
    fail(field + ".max", ">= min (" + shortestNumberText(range.min) + ")", range.max);
  }
}

}  // namespace

const char* toString(DirectionDistribution distribution) {
  return distribution == DirectionDistribution::horizontal ? "horizontal" : "sphere";
}

void MonteCarloSettings::validate() const {
  checkRange("hit_impulse", hit_impulse, 0.0, false);
  if (!std::isfinite(hit_duration) || hit_duration <= 0.0) {
    fail("hit_duration", "finite and > 0", hit_duration);
  }
  if (!hit_time.enabled) fail("hit_time", "a range in [0, 1] (turn hit_impulse off instead)", 0);
  checkRange("hit_time", hit_time, 0.0, false);
  if (hit_time.max > 1.0) fail("hit_time.max", "<= 1 (a fraction of the flight)", hit_time.max);
  checkRange("wind_speed", wind_speed, 0.0, false);
  checkRange("gust_intensity", gust_intensity, 0.0, false);
  if (!std::isfinite(gust_correlation_time) || gust_correlation_time <= 0.0) {
    fail("gust_correlation_time", "finite and > 0", gust_correlation_time);
  }
  checkRange("position_noise", position_noise, 0.0, false);
  checkRange("velocity_noise", velocity_noise, 0.0, false);
  checkRange("odometry_delay", odometry_delay, 0.0, false);
  checkRange("mass_factor", mass_factor, 0.0, true);
  checkRange("drag_factor", drag_factor, 0.0, false);
  checkRange("motor_factor", motor_factor, 0.0, true);
  checkRange("start_offset", start_offset, 0.0, false);
}

}  // namespace cmpcc::scenario
