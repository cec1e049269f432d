#include "cmpcc/mpc/mpc_settings.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cmpcc {
namespace {

void require(bool condition, const char* field, double value, const char* rule) {
  if (!condition) {
    throw std::invalid_argument(std::string("MpcSettings.") + field + " = " +
                                std::to_string(value) + ": must be " + rule);
  }
}

void requirePositive(const Eigen::Vector3d& limits, const char* field) {
  for (int axis = 0; axis < 3; ++axis) {
    require(std::isfinite(limits(axis)) && limits(axis) > 0.0, field, limits(axis),
            "finite and > 0 on every axis");
  }
}

}  // namespace

void MpcSettings::validate() const {
  require(std::isfinite(dt) && dt > 0.0 && dt <= 1.0, "dt", dt, "in (0, 1] s");
  require(horizon >= 5 && horizon <= 400, "horizon", horizon, "in [5, 400]");
  require(std::isfinite(progress_weight) && progress_weight >= 0.0, "progress_weight",
          progress_weight, "finite and >= 0");
  require(std::isfinite(progress_rate_weight) && progress_rate_weight >= 0.0,
          "progress_rate_weight", progress_rate_weight, "finite and >= 0");
  require(std::isfinite(clock_weight) && clock_weight >= 0.0, "clock_weight", clock_weight,
          "finite and >= 0");
  require(std::isfinite(tube_margin) && tube_margin >= 0.0 && tube_margin <= 1.0, "tube_margin",
          tube_margin, "in [0, 1] m");
  require(std::isfinite(terminal_velocity_slack_weight) && terminal_velocity_slack_weight > 0.0,
          "terminal_velocity_slack_weight", terminal_velocity_slack_weight, "finite and > 0");
  require(std::isfinite(jerk_weight) && jerk_weight > 0.0, "jerk_weight", jerk_weight,
          "finite and > 0");
  requirePositive(velocity_limit, "velocity_limit");
  requirePositive(acceleration_limit, "acceleration_limit");
  requirePositive(jerk_limit, "jerk_limit");
  require(std::isfinite(progress_rate_min), "progress_rate_min", progress_rate_min, "finite");
  require(std::isfinite(progress_rate_max) && progress_rate_max > progress_rate_min,
          "progress_rate_max", progress_rate_max, "finite and > progress_rate_min");
  require(progress_rate_max > 0.0, "progress_rate_max", progress_rate_max, "> 0");
  require(std::isfinite(progress_acceleration_limit) && progress_acceleration_limit > 0.0,
          "progress_acceleration_limit", progress_acceleration_limit, "finite and > 0");
  require(std::isfinite(progress_jerk_limit) && progress_jerk_limit > 0.0, "progress_jerk_limit",
          progress_jerk_limit, "finite and > 0");
  require(std::isfinite(time_lower_margin) && time_lower_margin <= 0.0, "time_lower_margin",
          time_lower_margin, "finite and <= 0");
  require(std::isfinite(tube_slack_weight) && tube_slack_weight > 0.0, "tube_slack_weight",
          tube_slack_weight, "finite and > 0");
  require(std::isfinite(terminal_velocity_margin) && terminal_velocity_margin >= 0.0,
          "terminal_velocity_margin", terminal_velocity_margin, "finite and >= 0");
}

}  // namespace cmpcc
