#include "cmpcc/sim/quadrotor_params.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cmpcc/core/number_text.hpp"

namespace cmpcc::sim {
namespace {

void requirePositive(const char* name, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    std::ostringstream message;
    message << "QuadrotorParams." << name << " must be finite and > 0, got "
            << shortestNumberText(value);
    throw std::invalid_argument(message.str());
  }
}

}  // namespace

void QuadrotorParams::validate() const {
  requirePositive("mass", mass);
  requirePositive("inertia.x", inertia.x());
  requirePositive("inertia.y", inertia.y());
  requirePositive("inertia.z", inertia.z());
  requirePositive("thrust_coefficient", thrust_coefficient);
  requirePositive("moment_coefficient", moment_coefficient);
  requirePositive("arm_length", arm_length);
  requirePositive("prop_radius", prop_radius);
  requirePositive("motor_time_constant", motor_time_constant);
  requirePositive("max_rpm", max_rpm);
  requirePositive("gravity", gravity);
  if (!std::isfinite(min_rpm) || min_rpm < 0.0 || min_rpm >= max_rpm) {
    std::ostringstream message;
    message << "QuadrotorParams.min_rpm must be finite, >= 0 and < max_rpm ("
            << shortestNumberText(max_rpm) << "), got " << shortestNumberText(min_rpm);
    throw std::invalid_argument(message.str());
  }
  if (!std::isfinite(drag_coefficient) || drag_coefficient < 0.0) {
    std::ostringstream message;
    message << "QuadrotorParams.drag_coefficient must be finite and >= 0, got "
            << shortestNumberText(drag_coefficient);
    throw std::invalid_argument(message.str());
  }
}

double QuadrotorParams::hoverRpm() const {
  return std::sqrt(mass * gravity / (4.0 * thrust_coefficient));
}

}  // namespace cmpcc::sim
