#pragma once
/// @file
/// How far the simulated vehicle's acceleration lags its commanded acceleration, per axis: the
/// value a CMPCC controller flying this vehicle compensates (ControllerSettings::acceleration_lag).

#include <Eigen/Core>

#include "cmpcc/sim/simulator.hpp"

namespace cmpcc::sim {

/// The steady lag of a ramp in commanded acceleration (s), from the inner loops' gains.
/// Horizontal acceleration follows the tilt; the attitude loop J th'' = kR (th_d - th) - kOm th'
/// (the motors' first-order lag tau only adds a third-order term, J tau th''') follows a ramp
/// th_d with the lag kOm / kR, pitch (about y) for x and roll (about x) for y. Vertical
/// acceleration follows the thrust, which lags the motor speed command by tau.
Eigen::Vector3d accelerationLag(const SimulatorSettings& settings);

}  // namespace cmpcc::sim
