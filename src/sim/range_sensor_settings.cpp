#include "cmpcc/sim/range_sensor_settings.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "cmpcc/core/number_text.hpp"

namespace cmpcc::sim {
namespace {

using S = RangeSensorSettings;

constexpr double kDegree = 3.14159265358979323846 / 180.0;

// The rate's upper end is a depth camera's or a fast LiDAR's 100 Hz with room to spare; the
// range covers the long-range LiDARs (a few hundred metres); the resolutions' lower ends keep a
// full field of view within kMaxRangeSensorRays.
constexpr SettingField<S> kFields[] = {
    realSetting<S>("rate", &S::rate, "Hz", closedRange(0.1, 1000.0),
                   "Scans per second: a spinning or Livox LiDAR 10-20 Hz, a depth camera 30-100 "
                   "Hz."),
    realSetting<S>("latency", &S::latency, "s", closedRange(0.0, 10.0),
                   "Time from the instant a scan shows to its delivery (frame accumulation, "
                   "driver, transport)."),
    realSetting<S>("max_range", &S::max_range, "m", openBelowRange(0.0, 1000.0),
                   "Surfaces farther than this give no return."),
    realSetting<S>("min_range", &S::min_range, "m", closedRange(0.0, 1000.0),
                   "Surfaces nearer than this give no return (the blind zone; the vehicle's own "
                   "frame)."),
    realSetting<S>("horizontal_fov", &S::horizontal_fov, "deg", openBelowRange(0.0, 360.0),
                   "Horizontal field of view, centred on the body x axis (360: all around)."),
    realSetting<S>("vertical_min", &S::vertical_min, "deg", closedRange(-90.0, 90.0),
                   "Lowest ray's elevation above the body xy plane."),
    realSetting<S>("vertical_max", &S::vertical_max, "deg", closedRange(-90.0, 90.0),
                   "Highest ray's elevation above the body xy plane."),
    realSetting<S>("horizontal_resolution", &S::horizontal_resolution, "deg",
                   closedRange(0.01, 90.0), "Angle between neighbouring rays of a ring."),
    realSetting<S>("vertical_resolution", &S::vertical_resolution, "deg", closedRange(0.01, 90.0),
                   "Angle between neighbouring rings."),
    realSetting<S>("range_noise_std", &S::range_noise_std, "m", closedRange(0.0, 1.0),
                   "Standard deviation of the Gaussian noise added to each range (0: exact)."),
    vector3Setting<S>("mount_offset", &S::mount_offset, "m", closedRange(-10.0, 10.0),
                      "Sensor origin in the body frame."),
};

}  // namespace

SettingFields<RangeSensorSettings> rangeSensorSettingFields() {
  return {kFields, sizeof(kFields) / sizeof(kFields[0])};
}

int rangeSensorColumns(const RangeSensorSettings& settings) {
  const double steps = settings.horizontal_fov / settings.horizontal_resolution;
  const long whole = static_cast<long>(std::floor(steps + 1e-9));
  // A full circle's last ray would be its first again.
  const bool full = settings.horizontal_fov >= 360.0 - 1e-9;
  return static_cast<int>(full ? std::max(whole, 1L) : whole + 1);
}

int rangeSensorRings(const RangeSensorSettings& settings) {
  const double steps =
      (settings.vertical_max - settings.vertical_min) / settings.vertical_resolution;
  return static_cast<int>(std::floor(steps + 1e-9)) + 1;
}

void RangeSensorSettings::validate() const {
  checkSettingFields(rangeSensorSettingFields(), *this, "RangeSensorSettings.");
  if (!(min_range < max_range)) {
    throw std::invalid_argument("RangeSensorSettings.min_range = " + shortestNumberText(min_range) +
                                ": must be below max_range (" + shortestNumberText(max_range) +
                                ")");
  }
  if (!(vertical_min <= vertical_max)) {
    throw std::invalid_argument(
        "RangeSensorSettings.vertical_min = " + shortestNumberText(vertical_min) +
        ": must not be above vertical_max (" + shortestNumberText(vertical_max) + ")");
  }
  const long rays =
      static_cast<long>(rangeSensorColumns(*this)) * static_cast<long>(rangeSensorRings(*this));
  if (rays > kMaxRangeSensorRays) {
    throw std::invalid_argument("RangeSensorSettings: " + std::to_string(rays) +
                                " rays per scan (from the fields of view and resolutions) exceed " +
                                std::to_string(kMaxRangeSensorRays));
  }
}

}  // namespace cmpcc::sim
