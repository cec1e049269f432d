#include "cmpcc/mpc/controller_settings.hpp"

#include <stdexcept>
#include <string>

namespace cmpcc {

void ControllerSettings::validate() const {
  mpc.validate();
  solver.validate();
  projection.validate();
  tube.validate();
  disturbance_observer.validate();
  if (max_consecutive_failures < 1) {
    throw std::invalid_argument("ControllerSettings.max_consecutive_failures = " +
                                std::to_string(max_consecutive_failures) + ": must be >= 1");
  }
  if (!(inexact_acceptance_factor >= 1.0)) {
    throw std::invalid_argument("ControllerSettings.inexact_acceptance_factor = " +
                                std::to_string(inexact_acceptance_factor) + ": must be >= 1");
  }
}

}  // namespace cmpcc
