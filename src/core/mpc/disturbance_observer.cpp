#include "cmpcc/mpc/disturbance_observer.hpp"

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
  estimate_ += settings_.gain * residual;
  const double norm = estimate_.norm();
  if (norm > settings_.max_acceleration) estimate_ *= settings_.max_acceleration / norm;
  return true;
}

}  // namespace cmpcc
