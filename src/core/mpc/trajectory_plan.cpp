#include "cmpcc/mpc/trajectory_plan.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/mpc/triple_integrator.hpp"

namespace cmpcc {

TrajectoryPlan::TrajectoryPlan(int horizon, double dt)
    : dt_(dt),
      states_(static_cast<std::size_t>(horizon + 1), MpcState::Zero()),
      inputs_(static_cast<std::size_t>(horizon), MpcInput::Zero()) {
  if (horizon < 1 || !(dt > 0.0)) {
    throw std::invalid_argument("TrajectoryPlan: horizon " + std::to_string(horizon) + " and dt " +
                                shortestNumberText(dt) + " must be >= 1 and > 0");
  }
}

MpcState TrajectoryPlan::stateAt(double time) const {
  const double elapsed = time - start_time_;
  if (states_.empty() || !(elapsed > 0.0)) {
    return states_.empty() ? MpcState::Zero() : states_.front();
  }
  const int last = horizon();
  int stage = static_cast<int>(std::floor(elapsed / dt_));
  stage = std::min(stage, last);
  const double offset = elapsed - stage * dt_;
  const MpcInput jerk = stage < last ? inputs_[stage] : MpcInput::Zero();
  MpcState result;
  for (int axis = 0; axis < 4; ++axis) {
    const int first = 3 * axis;
    result.segment<3>(first) =
        TripleIntegrator::propagate(states_[stage].segment<3>(first), jerk(axis), offset);
  }
  return result;
}

PlanSample TrajectoryPlan::sample(double time) const {
  const MpcState state = stateAt(time);
  const double elapsed = time - start_time_;
  int stage = elapsed > 0.0 ? static_cast<int>(std::floor(elapsed / dt_)) : 0;
  PlanSample sample;
  for (int axis = 0; axis < 3; ++axis) {
    sample.position(axis) = state(3 * axis);
    sample.velocity(axis) = state(3 * axis + 1);
    sample.acceleration(axis) = state(3 * axis + 2);
    sample.jerk(axis) = (elapsed >= 0.0 && stage < horizon()) ? inputs_[stage](axis) : 0.0;
  }
  sample.feedforward_acceleration =
      sample.acceleration + acceleration_lag_.cwiseProduct(sample.jerk) - disturbance_;
  if (envelope_.enabled) {
    sample.feedforward_acceleration =
        envelope_.limit(sample.feedforward_acceleration, &sample.feedforward_limited);
  }
  sample.reference_time = state(kAxisT);
  sample.progress_rate = state(kAxisT + 1);
  sample.progress_acceleration = state(kAxisT + 2);
  return sample;
}

bool TrajectoryPlan::isFinite() const {
  for (const MpcState& state : states_) {
    if (!state.allFinite()) return false;
  }
  for (const MpcInput& input : inputs_) {
    if (!input.allFinite()) return false;
  }
  return true;
}

}  // namespace cmpcc
