#include "cmpcc/mpc/disturbance_observer.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cmpcc {

void DisturbanceObserverSettings::validate() const {
  const auto fail = [](const char* field, double value, const char* rule) {
    throw std::invalid_argument(std::string("DisturbanceObserverSettings.") + field + " = " +
                                std::to_string(value) + ": must be " + rule);
  };
  if (!(gain > 0.0 && gain <= 1.0)) fail("gain", gain, "in (0, 1]");
  if (!(std::isfinite(max_acceleration) && max_acceleration >= 0.0)) {
    fail("max_acceleration", max_acceleration, "finite and >= 0");
  }
  if (!(std::isfinite(max_interval) && max_interval > 0.0)) {
    fail("max_interval", max_interval, "finite and > 0");
  }
}

DisturbanceObserver::DisturbanceObserver(const DisturbanceObserverSettings& settings)
    : settings_(settings) {
  settings_.validate();
}

bool DisturbanceObserver::update(const Eigen::Vector3d& measured_velocity,
                                 const Eigen::Vector3d& predicted_velocity, double interval) {
  if (!settings_.enabled) return false;
  if (!(interval > 0.0 && interval <= settings_.max_interval)) return false;
  if (!measured_velocity.allFinite() || !predicted_velocity.allFinite()) return false;
  const Eigen::Vector3d residual = (measured_velocity - predicted_velocity) / interval;
  estimate_ += settings_.gain * residual;
  const double norm = estimate_.norm();
  if (norm > settings_.max_acceleration) estimate_ *= settings_.max_acceleration / norm;
  return true;
}

}  // namespace cmpcc
