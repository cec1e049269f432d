#include "cmpcc/mpc/disturbance_observer.hpp"

#include <cmath>

namespace cmpcc {

namespace {

using S = DisturbanceObserverSettings;

constexpr SettingField<S> kFields[] = {
    withSwitch(
        "no-observer", 0.0,
        flagSetting<S>("enabled", &S::enabled,
                       "Estimate the external acceleration and subtract it from the feed-forward; "
                       "off is the paper's controller.")),
    withOption(
        "observer-gain",
        realSetting<S>("gain", &S::gain, "", openBelowRange(0.0, 1.0),
                       "Fraction of the residual acceleration added per update: larger converges "
                       "faster and follows noise more.")),
    realSetting<S>("max_acceleration", &S::max_acceleration, "m/s^2", closedRange(0.0, 100.0),
                   "Bound on the norm of the estimate: a wrong estimate can push at most this "
                   "hard."),
    realSetting<S>("max_interval", &S::max_interval, "s", closedRange(1e-3, 10.0),
                   "An update needs a plan no older than this; older predictions are skipped."),
    flagSetting<S>("odometry_rate", &S::odometry_rate,
                   "Update at every odometry sample (the flight stack calls observe()), at the "
                   "gain per sample with the per-step gain's time constant; off: once per step."),
};

}  // namespace

SettingFields<DisturbanceObserverSettings> disturbanceObserverSettingFields() {
  return {kFields, sizeof(kFields) / sizeof(kFields[0])};
}

void DisturbanceObserverSettings::validate() const {
  checkSettingFields(disturbanceObserverSettingFields(), *this, "DisturbanceObserverSettings.");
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
  add(settings_.gain * residual);
  return true;
}

bool DisturbanceObserver::updateSample(const Eigen::Vector3d& gained, double interval,
                                       double period) {
  if (!settings_.enabled) return false;
  if (!(interval > 0.0 && interval <= settings_.max_interval)) return false;
  if (!(period > 0.0 && std::isfinite(period)) || !gained.allFinite()) return false;
  // (1 - g)^(interval / period) per sample compounds to (1 - g) per period for any spacing.
  const double sample_gain = 1.0 - std::pow(1.0 - settings_.gain, interval / period);
  add(sample_gain * (gained / interval));
  return true;
}

double DisturbanceObserver::timeConstant(double period) const {
  if (settings_.gain >= 1.0) return 0.0;
  return -period / std::log(1.0 - settings_.gain);
}

void DisturbanceObserver::add(const Eigen::Vector3d& increment) {
  estimate_ += increment;
  const double norm = estimate_.norm();
  if (norm > settings_.max_acceleration) estimate_ *= settings_.max_acceleration / norm;
}

}  // namespace cmpcc
