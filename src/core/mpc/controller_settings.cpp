#include "cmpcc/mpc/controller_settings.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cmpcc {

IpmSettings controllerSolverSettings() {
  IpmSettings settings = IpmSettings::speed();
  settings.cold_retry = true;
  settings.inaccurate_tolerance_factor = 100.0;
  return settings;
}

void ControllerSettings::validate() const {
  mpc.validate();
  solver.validate();
  projection.validate();
  tube.validate();
  disturbance_observer.validate();
  envelope.validate();
  for (int axis = 0; axis < 3; ++axis) {
    if (!(acceleration_lag(axis) >= 0.0 && acceleration_lag(axis) <= 0.5)) {
      throw std::invalid_argument("ControllerSettings.acceleration_lag[" + std::to_string(axis) +
                                  "] = " + std::to_string(acceleration_lag(axis)) +
                                  ": must be in [0, 0.5] s");
    }
  }
  if (max_consecutive_failures < 1) {
    throw std::invalid_argument("ControllerSettings.max_consecutive_failures = " +
                                std::to_string(max_consecutive_failures) + ": must be >= 1");
  }
  if (!(max_estimate_age > 0.0) || !std::isfinite(max_estimate_age)) {
    throw std::invalid_argument("ControllerSettings.max_estimate_age = " +
                                std::to_string(max_estimate_age) + ": must be finite and > 0 s");
  }
}

}  // namespace cmpcc
