#include "cmpcc/qp/ipm_settings.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cmpcc {

IpmSettings IpmSettings::robust() { return IpmSettings(); }

IpmSettings IpmSettings::speed() {
  IpmSettings s;
  s.tol_stationarity = 1e-6;
  s.tol_equality = 1e-6;
  s.tol_inequality = 1e-6;
  s.tol_complementarity = 1e-6;
  s.max_iterations = 25;
  s.warm_start = true;
  return s;
}

void IpmSettings::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("IpmSettings: ") + name +
                                  " must be positive and finite, got " + std::to_string(v));
    }
  };
  positive(tol_stationarity, "tol_stationarity");
  positive(tol_equality, "tol_equality");
  positive(tol_inequality, "tol_inequality");
  positive(tol_complementarity, "tol_complementarity");
  positive(mu0, "mu0");
  positive(warm_start_min_slack, "warm_start_min_slack");
  if (!(warm_start_min_complementarity >= 0.0) || !std::isfinite(warm_start_min_complementarity)) {
    throw std::invalid_argument(
        "IpmSettings: warm_start_min_complementarity must be >= 0 and finite, got " +
        std::to_string(warm_start_min_complementarity));
  }
  positive(infeasibility_dual_bound, "infeasibility_dual_bound");
  positive(unboundedness_primal_bound, "unboundedness_primal_bound");
  if (!(inaccurate_tolerance_factor >= 1.0) || !std::isfinite(inaccurate_tolerance_factor)) {
    throw std::invalid_argument(
        "IpmSettings: inaccurate_tolerance_factor must be >= 1 and finite, got " +
        std::to_string(inaccurate_tolerance_factor));
  }
  if (max_iterations < 1) {
    throw std::invalid_argument("IpmSettings: max_iterations must be >= 1, got " +
                                std::to_string(max_iterations));
  }
  if (!(fraction_to_boundary > 0.0 && fraction_to_boundary < 1.0)) {
    throw std::invalid_argument("IpmSettings: fraction_to_boundary must be in (0, 1), got " +
                                std::to_string(fraction_to_boundary));
  }
}

}  // namespace cmpcc
