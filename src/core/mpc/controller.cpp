#include "cmpcc/mpc/controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace cmpcc {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Below this speed (m/s) a reference tangent gives no direction for the tube.
constexpr double kTangentFloor = 1e-9;
// A vehicle whose velocity moved it farther than this (m) since the last estimate cannot still be
// at the same position bit for bit: far above the double spacing of positions below 1e6 m
// (2.3e-10 m), far below any motion that matters.
constexpr double kFrozenMotion = 1e-9;
// Step (s) of the sub-steps that integrate the vehicle-lag model (advanceVehicleLag) between
// two steps: half the command period of the simulator (100 Hz), ten per planner step.
constexpr double kDeficitStep = 0.005;
constexpr int kMaxDeficitSamples = 200;

const Corridor& nonEmpty(const Corridor& corridor) {
  if (corridor.empty()) {
    throw std::invalid_argument("CmpccController: the corridor has no polyhedra");
  }
  return corridor;
}

// Tube rows per stage: the largest polyhedron's faces, or a bridge's where one has more.
int tubeCapacity(const Corridor& corridor, const FaceHandovers& handovers) {
  const Eigen::Index faces = std::max(corridor.maxFaceCount(), handovers.maxFaceCount());
  return static_cast<int>(std::min<Eigen::Index>(faces, PolygonTube::kMaxFaces));
}

// With tube.face_handovers off the corridor is used as one without hand-overs: no bridges, and
// the QP sized by the polyhedra alone (the controller as before face-only hand-overs).
FaceHandovers handoversOf(const Corridor& corridor, const ControllerSettings& settings) {
  return settings.tube.face_handovers ? findFaceHandovers(corridor) : FaceHandovers{};
}

const ControllerSettings& validated(const ControllerSettings& settings) {
  settings.validate();
  return settings;
}

}  // namespace

const char* toString(PlanSource source) {
  switch (source) {
    case PlanSource::solved:
      return "solved";
    case PlanSource::previous_plan:
      return "previous plan (solve failed)";
    case PlanSource::reinitialized:
      return "re-initialised after repeated failures";
    case PlanSource::stop:
      return "stop: holding position";
  }
  return "unknown";
}

const char* toString(ControllerPhase phase) {
  switch (phase) {
    case ControllerPhase::waiting_for_estimate:
      return "waiting for an estimate";
    case ControllerPhase::solved:
      return "solved";
    case ControllerPhase::following_previous_plan:
      return "following the previous plan";
    case ControllerPhase::stopped:
      return "stopped";
  }
  return "unknown";
}

const char* toString(FailureReason reason) {
  switch (reason) {
    case FailureReason::none:
      return "none";
    case FailureReason::solver_status:
      return "the QP solver failed";
    case FailureReason::non_finite:
      return "the QP solution is not finite";
    case FailureReason::invalid_estimate:
      return "the state estimate is not finite";
    case FailureReason::stale_estimate:
      return "the state estimate is not new (no measurement since the last step, or too old)";
    case FailureReason::frozen_estimate:
      return "the state estimate repeats the last position although the vehicle moves";
  }
  return "unknown";
}

CmpccController::CmpccController(const Trajectory& reference, const Corridor& corridor,
                                 const ControllerSettings& settings)
    : settings_(validated(settings)),
      corridor_(nonEmpty(corridor)),
      handovers_(handoversOf(corridor_, settings_)),
      projector_(reference, settings.projection),
      problem_(settings.mpc, tubeCapacity(corridor_, handovers_)),
      workspace_(problem_.qp().dims),
      solution_(problem_.qp().dims),
      observer_(settings.disturbance_observer),
      stages_(static_cast<std::size_t>(settings.mpc.horizon) + 1),
      tubes_(static_cast<std::size_t>(settings.mpc.horizon) + 1),
      plan_(settings.mpc.horizon, settings.mpc.dt),
      candidate_(settings.mpc.horizon, settings.mpc.dt) {
  settings_.tube.wrap_window = reference.isClosed();
  plan_.setAccelerationLag(settings_.acceleration_lag);
  candidate_.setAccelerationLag(settings_.acceleration_lag);
  plan_.setEnvelope(settings_.envelope);
  candidate_.setEnvelope(settings_.envelope);
}

void CmpccController::reset() {
  phase_ = ControllerPhase::waiting_for_estimate;
  last_estimate_ = StateEstimate{};
  clock_offset_ = std::numeric_limits<double>::quiet_NaN();
  warm_start_available_ = false;
  observer_.reset();
  vehicle_lag_error_.setZero();
  vehicle_lag_time_ = std::numeric_limits<double>::quiet_NaN();
}

double CmpccController::timeLower() const {
  const Trajectory& reference = projector_.trajectory();
  return reference.isClosed() ? -kInfinity
                              : reference.startTime() + settings_.mpc.time_lower_margin;
}

double CmpccController::timeUpper() const {
  const Trajectory& reference = projector_.trajectory();
  return reference.isClosed() ? kInfinity : reference.endTime();
}

void CmpccController::initialize(double time, const StateEstimate& estimate) {
  const Projection projection = projector_.projectGlobal(estimate.position);
  const TrajectorySample sample = projector_.trajectory().evaluate(projection.t);
  const double speed_squared = sample.velocity.squaredNorm();
  double progress_rate = 0.0;
  if (speed_squared > kTangentFloor) {
    progress_rate = estimate.velocity.dot(sample.velocity) / speed_squared;
  }
  progress_rate =
      std::clamp(progress_rate, settings_.mpc.progress_rate_min, settings_.mpc.progress_rate_max);

  plan_.setStartTime(time);
  MpcState& initial = plan_.state(0);
  initial.setZero();
  for (int axis = 0; axis < 3; ++axis) {
    initial(3 * axis) = estimate.position(axis);
    initial(3 * axis + 1) = estimate.velocity(axis);
  }
  initial(kAxisT) = projection.t;
  initial(kAxisT + 1) = progress_rate;
  if (!std::isfinite(clock_offset_)) clock_offset_ = projection.t - time;
  // Until a first solve the plan holds the estimate and assumes nominal progress, which is where
  // the first linearisation looks ahead.
  const double nominal_rate = std::max(progress_rate, 0.5 * settings_.mpc.progress_rate_max);
  for (int k = 1; k <= plan_.horizon(); ++k) {
    plan_.state(k) = initial;
    plan_.state(k)(kAxisT) = projection.t + nominal_rate * settings_.mpc.dt * k;
    plan_.state(k)(kAxisT + 1) = nominal_rate;
  }
  for (int k = 0; k < plan_.horizon(); ++k) plan_.input(k).setZero();
  warm_start_available_ = false;
}

MpcState CmpccController::currentState(const MpcState& predicted, const StateEstimate& estimate,
                                       double& contouring_distance) const {
  const double predicted_t = predicted(kAxisT);
  const Projection projection = projector_.project(estimate.position, predicted_t);
  MpcState initial = predicted;
  for (int axis = 0; axis < 3; ++axis) {
    initial(3 * axis) = estimate.position(axis);
    initial(3 * axis + 1) = estimate.velocity(axis);
  }
  // t stays unwrapped (continuous over laps).
  initial(kAxisT) = predicted_t + projector_.trajectory().lapOffset(projection.t, predicted_t);
  contouring_distance = projection.distance;
  return initial;
}

void CmpccController::linearize(double time, double predicted_t, double reference_time) {
  const Trajectory& reference = projector_.trajectory();
  // theta_k is the previous plan's t at this step's stage k (its stage k + 1 when steps come
  // every dt), moved with the projection so the linearisation follows the measured t.
  for (int k = 0; k <= settings_.mpc.horizon; ++k) {
    StageLinearization& stage = stages_[static_cast<std::size_t>(k)];
    stage.theta =
        k == 0 ? reference_time
               : plan_.stateAt(time + settings_.mpc.dt * k)(kAxisT) - predicted_t + reference_time;
    const TrajectorySample sample = reference.evaluate(reference.normalizeTime(stage.theta));
    stage.position = sample.position;
    stage.tangent = sample.velocity;
  }
  profiler_.lap(&StepProfile::projection_us);
}

CmpccController::TubeSummary CmpccController::buildTubes() {
  const int horizon = settings_.mpc.horizon;
  TubeSummary summary;
  // A stage whose tangent vanishes (the reference at rest) borrows the nearest usable direction.
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  for (int k = horizon; k >= 1; --k) {
    const Eigen::Vector3d& tangent = stages_[static_cast<std::size_t>(k)].tangent;
    if (tangent.norm() > kTangentFloor) direction = tangent;
  }
  // The previous step's stage 2 is this step's stage 1: start the corridor search there.
  int hint = tubes_[static_cast<std::size_t>(std::min(2, horizon))].polyhedron;
  for (int k = 1; k <= horizon; ++k) {
    const StageLinearization& stage = stages_[static_cast<std::size_t>(k)];
    if (stage.tangent.norm() > kTangentFloor) direction = stage.tangent;
    PolygonTube& tube = tubes_[static_cast<std::size_t>(k)];
    buildTube(corridor_, handovers_, stage.position, direction, tube, settings_.tube, hint,
              settings_.mpc.tube_margin);
    if (!tube.hasRows()) ++summary.stages_without_tube;
    if (tube.polyhedron >= 0) hint = tube.polyhedron;
  }
  summary.polyhedron = tubes_[1].polyhedron;
  profiler_.lap(&StepProfile::tubes_us);
  return summary;
}

CmpccController::SolveOutcome CmpccController::solve(double time, const MpcState& initial,
                                                     bool warm) {
  problem_.update(initial, stages_, tubes_, timeLower(), timeUpper(), time + clock_offset_);
  profiler_.lap(&StepProfile::qp_build_us);
  IpmSettings solver_settings = settings_.solver;
  const bool warm_start = warm && warm_start_available_ && solver_settings.warm_start;
  if (warm_start) {
    problem_.shiftWarmStart(solution_);
  } else {
    solver_settings.warm_start = false;
  }
  SolveOutcome outcome;
  outcome.solver = solveOcpQp(problem_.qp(), solver_settings, workspace_, solution_);
  statistics_.iterations += outcome.solver.iterations;
  if (outcome.solver.cold_retried) ++statistics_.cold_retries;
  profiler_.lap(&StepProfile::solve_us);
  warm_start_available_ = false;
  if (!isAcceptable(outcome.solver.status)) {
    outcome.failure = FailureReason::solver_status;
    return outcome;
  }
  problem_.extractPlan(solution_.x, solution_.u, candidate_);
  if (!candidate_.isFinite()) {
    outcome.failure = FailureReason::non_finite;
    return outcome;
  }
  candidate_.setStartTime(time);
  std::swap(plan_, candidate_);
  warm_start_available_ = true;
  return outcome;
}

StepReport CmpccController::planStep(double time, const StateEstimate& estimate,
                                     const MpcState& predicted, bool warm) {
  StepReport attempt;
  MpcState initial = currentState(predicted, estimate, attempt.contouring_distance);
  if (settings_.envelope.enabled) applyEnvelope(initial);
  attempt.reference_time = initial(kAxisT);
  linearize(time, predicted(kAxisT), initial(kAxisT));
  const TubeSummary tubes = buildTubes();
  attempt.stages_without_tube = tubes.stages_without_tube;
  attempt.polyhedron = tubes.polyhedron;
  const SolveOutcome outcome = solve(time, initial, warm);
  attempt.solver = outcome.solver;
  attempt.failure = outcome.failure;
  if (attempt.failure == FailureReason::none) {
    attempt.max_tube_slack = problem_.maxTubeSlack(solution_);
    attempt.binding_tube_stages = problem_.bindingTubeStages(solution_);
  }
  return attempt;
}

void CmpccController::applyEnvelope(MpcState& initial) {
  Eigen::Vector3d lower;
  Eigen::Vector3d upper;
  settings_.envelope.accelerationBounds(observer_.estimate(), settings_.mpc.acceleration_limit,
                                        lower, upper);
  problem_.setAccelerationBounds(lower, upper);
  // The plan starts from an acceleration the vehicle can have: one outside the new bounds (a
  // command the envelope cut, or bounds moved with the estimate) is brought to them, which also
  // keeps stage 1 reachable under the jerk bound (lower < 0 < upper).
  for (int axis = 0; axis < 3; ++axis) {
    double& acceleration = initial(3 * axis + 2);
    acceleration = std::clamp(acceleration, lower(axis), upper(axis));
  }
}

Eigen::Vector3d CmpccController::thrustSideAcceleration(double time) const {
  const PlanSample sample = plan_.sample(time);
  return sample.acceleration - plan_.disturbanceAcceleration();
}

Eigen::Vector3d CmpccController::advanceVehicleLag(double time) {
  Eigen::Vector3d deficit = Eigen::Vector3d::Zero();
  const double span = time - vehicle_lag_time_;
  if (!(span > 0.0)) return deficit;
  const int samples =
      std::clamp(static_cast<int>(std::ceil(span / kDeficitStep)), 1, kMaxDeficitSamples);
  const double step = span / samples;
  const Eigen::Vector3d& lag = settings_.acceleration_lag;
  for (int i = 0; i < samples; ++i) {
    // What the envelope took off the command over this sub-step (held at its midpoint).
    const PlanSample sample = plan_.sample(vehicle_lag_time_ + (i + 0.5) * step);
    Eigen::Vector3d cut = Eigen::Vector3d::Zero();
    if (sample.feedforward_limited) {
      cut = sample.feedforward_acceleration -
            (sample.acceleration + lag.cwiseProduct(sample.jerk) - plan_.disturbanceAcceleration());
    }
    // e' = (cut - e) / T, exactly over the sub-step; its integral is the velocity lost.
    for (int axis = 0; axis < 3; ++axis) {
      double& error = vehicle_lag_error_(axis);
      if (lag(axis) > 0.0) {
        const double decay = std::exp(-step / lag(axis));
        deficit(axis) += cut(axis) * step + (error - cut(axis)) * lag(axis) * (1.0 - decay);
        error = cut(axis) + (error - cut(axis)) * decay;
      } else {
        deficit(axis) += cut(axis) * step;
        error = cut(axis);
      }
    }
  }
  vehicle_lag_time_ = time;
  return deficit;
}

void CmpccController::holdPosition(double time, const Eigen::Vector3d& position) {
  const double reference_time = plan_.stateAt(time)(kAxisT);
  plan_.setStartTime(time);
  for (int k = 0; k <= plan_.horizon(); ++k) {
    MpcState& state = plan_.state(k);
    state.setZero();
    for (int axis = 0; axis < 3; ++axis) state(3 * axis) = position(axis);
    state(kAxisT) = reference_time;
  }
  for (int k = 0; k < plan_.horizon(); ++k) plan_.input(k).setZero();
}

FailureReason CmpccController::checkEstimate(double time, const StateEstimate& estimate) const {
  if (!estimate.position.allFinite() || !estimate.velocity.allFinite() || !std::isfinite(time) ||
      std::isinf(estimate.stamp)) {
    return FailureReason::invalid_estimate;
  }
  // Without a stamp nothing says whether the estimate is new: it is used as it is.
  if (std::isnan(estimate.stamp)) return FailureReason::none;
  if (time - estimate.stamp > settings_.max_estimate_age) return FailureReason::stale_estimate;
  if (std::isnan(last_estimate_.stamp)) return FailureReason::none;
  if (estimate.stamp <= last_estimate_.stamp) return FailureReason::stale_estimate;
  // A new stamp on the same position: the vehicle moved by its velocity meanwhile, the
  // estimator's output did not.
  if (estimate.position == last_estimate_.position &&
      last_estimate_.velocity.norm() * (estimate.stamp - last_estimate_.stamp) > kFrozenMotion) {
    return FailureReason::frozen_estimate;
  }
  return FailureReason::none;
}

const TrajectoryPlan& CmpccController::step(double time, const StateEstimate& estimate) {
  const auto started = std::chrono::steady_clock::now();
  profiler_.start();
  ++statistics_.steps;
  StepReport report;

  // With the envelope the vehicle is modelled as following the bounded command through its
  // inner loop's lag (advanceVehicleLag): the velocity it could not gain under the plan flown
  // since the last step is taken out of the observer's residual.
  Eigen::Vector3d deficit = Eigen::Vector3d::Zero();
  Eigen::Vector3d previous_thrust_side = Eigen::Vector3d::Zero();
  const bool track_vehicle_lag =
      settings_.envelope.enabled && initialized() && std::isfinite(vehicle_lag_time_);
  if (track_vehicle_lag) {
    deficit = advanceVehicleLag(time);
    previous_thrust_side = thrustSideAcceleration(time);
  }
  const FailureReason estimate_failure = checkEstimate(time, estimate);
  const bool estimate_valid = estimate_failure == FailureReason::none;
  if (!estimate_valid) {
    report.failure = estimate_failure;
    ++statistics_.rejected_estimates;
  } else {
    last_estimate_ = estimate;
    if (phase_ == ControllerPhase::waiting_for_estimate) {
      initialize(time, estimate);
      phase_ = ControllerPhase::following_previous_plan;
    }
    const MpcState predicted = plan_.stateAt(time);
    bool disturbance_updated = false;
    if (phase_ == ControllerPhase::solved) {
      // The plan was solved from the previous measured state: where the vehicle's velocity
      // departs from its prediction measures the disturbance.
      Eigen::Vector3d predicted_velocity(predicted(kAxisX + 1), predicted(kAxisY + 1),
                                         predicted(kAxisZ + 1));
      // With the envelope: against what the vehicle could gain from the bounded command (zero
      // otherwise), so neither what the envelope cut nor the lag is read as a push.
      predicted_velocity += deficit;
      disturbance_updated =
          observer_.update(estimate.velocity, predicted_velocity, time - plan_.startTime());
    }
    report = planStep(time, estimate, predicted, true);
    report.disturbance_updated = disturbance_updated;
  }

  if (report.failure == FailureReason::none) {
    report.source = PlanSource::solved;
    phase_ = ControllerPhase::solved;
    consecutive_failures_ = 0;
  } else {
    if (estimate_valid) ++statistics_.failed_solves;
    ++statistics_.fallbacks;
    ++consecutive_failures_;
    // Once stopped, keep the stop point: holding wherever the vehicle is at each failing step
    // would let it drift on at the speed it had.
    const bool stopped = phase_ == ControllerPhase::stopped;
    const Eigen::Vector3d stop_point =
        stopped || !estimate_valid ? plan_.sample(time).position : estimate.position;
    report.source = PlanSource::previous_plan;
    if (estimate_valid && consecutive_failures_ > settings_.max_consecutive_failures) {
      // Re-initialise from the estimate alone: zero accelerations, t re-projected, cold start.
      ++statistics_.resets;
      const FailureReason first_failure = report.failure;
      const bool disturbance_updated = report.disturbance_updated;
      initialize(time, estimate);
      report = planStep(time, estimate, plan_.stateAt(time), false);
      report.disturbance_updated = disturbance_updated;
      if (report.failure == FailureReason::none) {
        report.source = PlanSource::reinitialized;
        phase_ = ControllerPhase::solved;
        consecutive_failures_ = 0;
      } else {
        ++statistics_.stops;
        holdPosition(time, stop_point);
        report.source = PlanSource::stop;
        phase_ = ControllerPhase::stopped;
      }
      if (report.failure == FailureReason::none) report.failure = first_failure;
    } else if (stopped || phase_ == ControllerPhase::waiting_for_estimate ||
               time > plan_.endTime()) {
      // Nothing left of the previous plan to follow.
      ++statistics_.stops;
      holdPosition(time, stop_point);
      report.source = PlanSource::stop;
      if (phase_ != ControllerPhase::waiting_for_estimate) phase_ = ControllerPhase::stopped;
    } else {
      phase_ = ControllerPhase::following_previous_plan;
    }
  }
  report.consecutive_failures = consecutive_failures_;
  plan_.setDisturbanceAcceleration(observer_.estimate());
  if (settings_.envelope.enabled && initialized()) {
    // The vehicle's acceleration is continuous across plans: what the new plan starts from
    // differs from what it had by the change of plan and of estimate.
    if (track_vehicle_lag) {
      vehicle_lag_error_ += previous_thrust_side - thrustSideAcceleration(time);
    } else {
      vehicle_lag_error_.setZero();
    }
    vehicle_lag_time_ = time;
  }
  report.disturbance_estimate = observer_.estimate();
  report.step_time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - started).count();
  report_ = report;
  return plan_;
}

void CmpccController::replaceReference(const Trajectory& reference) {
  projector_ = ClosestPointProjector(reference, settings_.projection);
  settings_.tube.wrap_window = reference.isClosed();
  for (PolygonTube& tube : tubes_) tube.polyhedron = -1;
  warm_start_available_ = false;
  if (phase_ == ControllerPhase::waiting_for_estimate) return;
  // Re-project the plan's start onto the new reference (near its old t, which a replan of the
  // same track keeps close) and move the plan's re-timing by the difference: progress and its
  // rate carry over, so t does not jump.
  const MpcState& start = plan_.state(0);
  const double old_t = start(kAxisT);
  const Projection projection =
      projector_.project(Eigen::Vector3d(start(kAxisX), start(kAxisY), start(kAxisZ)), old_t);
  const double offset = reference.lapOffset(projection.t, old_t);
  for (int k = 0; k <= plan_.horizon(); ++k) plan_.state(k)(kAxisT) += offset;
  clock_offset_ += offset;
}

void CmpccController::replaceCorridor(const Corridor& corridor) {
  FaceHandovers handovers = handoversOf(nonEmpty(corridor), settings_);
  const int capacity = tubeCapacity(corridor, handovers);
  corridor_ = corridor;
  handovers_ = std::move(handovers);
  if (capacity > problem_.tubeRowCapacity()) {
    problem_ = ContouringProblem(settings_.mpc, capacity);
    workspace_ = IpmWorkspace(problem_.qp().dims);
    solution_ = OcpQpSolution(problem_.qp().dims);
    warm_start_available_ = false;
  }
  for (PolygonTube& tube : tubes_) tube.polyhedron = -1;
}

}  // namespace cmpcc
