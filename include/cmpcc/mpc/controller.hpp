#pragma once
/// @file
/// The receding-horizon CMPCC controller: call step() at 1/dt with the current state estimate,
/// sample the returned plan at controller rate and send the flight controller the sample's
/// position, velocity and feedforward_acceleration (the planned acceleration minus the estimated
/// external acceleration, see DisturbanceObserver).
/// With disturbance_observer.odometry_rate, also call observe() with every odometry sample
/// between steps: the estimate, and the plan's feed-forward with it, follow each sample.
///
/// Every buffer is sized in the constructor (and again only when the reference or the corridor
/// is replaced); step() does not allocate. step() never returns a plan with NaN: when a solve
/// fails it keeps the previous plan (time-stamped, so sampling it later is the shift in time),
/// after `max_consecutive_failures` failures in a row it re-initialises, and when even that
/// fails it commands a stop at the current position, and holds that stop point while solves keep
/// failing. An estimate that is not finite, not new or frozen is not used: the step keeps the
/// previous plan as for a failed solve. Every fallback is counted and reported.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/geometry/polygon_tube.hpp"
#include "cmpcc/local/local_corridor_cutter.hpp"
#include "cmpcc/local/moving_obstacle.hpp"
#include "cmpcc/local/point_span.hpp"
#include "cmpcc/mpc/contouring_problem.hpp"
#include "cmpcc/mpc/controller_settings.hpp"
#include "cmpcc/mpc/disturbance_observer.hpp"
#include "cmpcc/mpc/step_profile.hpp"
#include "cmpcc/mpc/trajectory_plan.hpp"
#include "cmpcc/qp/ipm_info.hpp"
#include "cmpcc/qp/ipm_solver.hpp"
#include "cmpcc/qp/ocp_qp_solution.hpp"
#include "cmpcc/trajectory/closest_point.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc {

/// What the flight stack measures: world-frame position (m) and velocity (m/s).
struct StateEstimate {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  /// When the state was measured (s, the clock of CmpccController::step's `time`). With a stamp
  /// the controller rejects an estimate that is not new or too old (stale) or that repeats the
  /// last position under a new stamp although the vehicle moves (frozen); NaN: unknown, the
  /// estimate is used as it is (ControllerSettings::max_estimate_age).
  double stamp = std::numeric_limits<double>::quiet_NaN();
};

/// Where the plan of a step came from.
enum class PlanSource {
  solved,         ///< this step's QP solution
  previous_plan,  ///< the solve failed: the previous plan, continued in time
  reinitialized,  ///< failures in a row: state re-initialised and solved from cold
  stop,           ///< nothing usable: hold the current position (brake)
  /// Local corridor modes, the vehicle within the clearance of points (no corridor holds it):
  /// move away from them at local_escape_speed, then brake (ControllerSettings).
  escape,
};
const char* toString(PlanSource source);

/// Why a solve was not used (none when it was).
enum class FailureReason {
  none,
  solver_status,     ///< the solver reported a failure status (see StepReport::solver.status)
  non_finite,        ///< the solution contains NaN or Inf
  invalid_estimate,  ///< the state estimate contains NaN or Inf: it was not used
  /// The estimate is no newer than the last one used, or older than max_estimate_age: no new
  /// measurement arrived (an odometry dropout). It was not used.
  stale_estimate,
  /// The position is bit for bit the last one used although its velocity says the vehicle moved
  /// (a stuck estimator repeating its output). It was not used.
  frozen_estimate,
  /// Local corridor modes: no corridor to plan in (no point cloud set yet, more points than
  /// local_corridor.max_points, an invalid seed, or a point within the clearance of the
  /// vehicle: StepReport::local says which). Not solved; the controller stops at once.
  no_local_corridor,
};
const char* toString(FailureReason reason);

/// Where the controller stands between two steps; it decides how the next step starts and what
/// a failure falls back to. Transitions, all in step() unless said otherwise:
/// - waiting_for_estimate -> solved | following_previous_plan: the first usable estimate
///   initialises the plan and solves (a failed first solve flies the initialised plan);
/// - any initialised phase -> solved: a solve is used (the re-initialised one included);
/// - solved | following_previous_plan -> following_previous_plan: a solve fails or the estimate
///   is rejected, and the previous plan still covers the step;
/// - any initialised phase -> stopped: after max_consecutive_failures failures in a row the
///   re-initialised solve fails too, or the previous plan has run out;
/// - stopped -> stopped: a failure while stopped keeps the stop point;
/// - any -> waiting_for_estimate: reset().
/// A rejected estimate while waiting_for_estimate holds a stop at the plan's start and stays
/// waiting: nothing has been measured yet.
enum class ControllerPhase {
  waiting_for_estimate,     ///< no estimate used yet: the plan is not made from a measurement
  solved,                   ///< the plan is the latest step's own solve from a measured state
  following_previous_plan,  ///< the latest step could not solve: an older plan, continued
  stopped,                  ///< nothing usable: the plan holds a stop point
};
const char* toString(ControllerPhase phase);

/// The local corridor of one step (corridor_source local or intersected).
struct LocalCorridorStep {
  /// False in global mode, and when the step did not reach the cut (a rejected estimate).
  bool used = false;
  /// The cutter's status; with blocked, `cause` says why and the plan stops at `stop_time`.
  local::LocalCorridorStatus status = local::LocalCorridorStatus::ok;
  local::BlockCause cause = local::BlockCause::none;
  /// No point cloud had been set: nothing was cut (status and cause are not the cutter's).
  bool no_cloud = false;
  int polyhedra = 0;
  /// blocked: arc length (m) along the seed to where it first comes too close to a point.
  double blocked_arc = std::numeric_limits<double>::infinity();
  /// blocked: the reference time (s) of the stop point, local_stop_distance short of
  /// blocked_arc; the stages at or past it are held behind it by the stop row. Infinite
  /// otherwise.
  double stop_time = std::numeric_limits<double>::infinity();
  /// The stamp given with the cloud the step used (NaN: none).
  double cloud_stamp = std::numeric_limits<double>::quiet_NaN();
  /// The seed was the re-timed reference (no solved plan, or the previous step was blocked),
  /// not the previous plan.
  bool reference_seed = false;
  /// The vehicle was within robot_radius + min_overlap of a point, and the corridor was cut
  /// keeping local_corridor.fallback_robot_radius instead (status and cause are that cut's).
  bool fallback_radius = false;
  /// Rows of the moving obstacles (setMovingObstacles) in this step's tubes, all stages.
  int moving_obstacle_rows = 0;
};

/// Report of the latest step: output only (the controller keeps its memory elsewhere).
struct StepReport {
  PlanSource source = PlanSource::stop;
  FailureReason failure = FailureReason::none;
  /// The solve of this step; after a cold retry its status and residuals are the retry's, its
  /// iterations and time those of both solves.
  IpmInfo solver;
  /// Reference time the step started from (projection of the position), s.
  double reference_time = 0.0;
  /// Distance from the position to the reference at reference_time (m).
  double contouring_distance = 0.0;
  /// Largest tube slack the plan uses (m): 0 when the hard tube is feasible.
  double max_tube_slack = 0.0;
  /// Stages whose tube had no rows (the reference point outside every polyhedron).
  int stages_without_tube = 0;
  /// Stages k = 1..N whose tube is active at the solution: a row within 1e-4 m of its bound,
  /// or a slack above 1e-4 m. 0 when this step's solve failed (the plan is not from it).
  int binding_tube_stages = 0;
  /// Polyhedron of the stage-1 tube (-1 when none).
  int polyhedron = -1;
  /// Failures in a row up to and including this step (0 when this step's solve was used).
  int consecutive_failures = 0;
  /// External acceleration estimated at this step (m/s^2); the plan's feed-forward subtracts it.
  Eigen::Vector3d disturbance_estimate = Eigen::Vector3d::Zero();
  /// True when this step updated the estimate (the previous step's plan was a fresh solve);
  /// with disturbance_observer.odometry_rate: when an odometry sample (observe(), or this
  /// step's own estimate) updated it since the previous step.
  bool disturbance_updated = false;
  /// Wall time of the whole step (projection, tubes, QP build, solve), microseconds.
  double step_time_us = 0.0;
  /// Local corridor modes: this step's cut.
  LocalCorridorStep local;
};

/// Counts over the controller's life.
struct ControllerStatistics {
  std::int64_t steps = 0;
  /// Solves whose result was not used (a rejected estimate is not solved and not counted here).
  std::int64_t failed_solves = 0;
  /// Estimates not used: NaN or Inf, stale, frozen (StepReport::failure says which).
  std::int64_t rejected_estimates = 0;
  std::int64_t fallbacks = 0;  ///< steps that did not use their own solve
  std::int64_t resets = 0;
  std::int64_t stops = 0;
  /// Warm-started solves that failed and were repeated from cold in the same step.
  std::int64_t cold_retries = 0;
  std::int64_t iterations = 0;
  /// Local corridor modes: steps whose corridor detoured around points on the seed, steps that
  /// stopped short of a blocked reference, and steps without a corridor (no_local_corridor).
  std::int64_t local_detoured_steps = 0;
  std::int64_t local_blocked_steps = 0;
  std::int64_t local_corridor_failures = 0;
  /// Local corridor modes: steps cut with the fallback radius (LocalCorridorStep).
  std::int64_t local_fallback_radius_steps = 0;
  /// Local corridor modes: steps that moved away from points within the clearance
  /// (PlanSource::escape) instead of stopping.
  std::int64_t local_escape_steps = 0;
};

class CmpccController {
 public:
  /// Copies the reference and the corridor; sizes every buffer. Throws std::invalid_argument on
  /// invalid settings or an empty corridor.
  CmpccController(const Trajectory& reference, const Corridor& corridor,
                  const ControllerSettings& settings = ControllerSettings());

  /// One receding-horizon step at `time` (s, the flight clock) from `estimate`. Returns the plan
  /// to sample until the next step. Never allocates, never throws, never returns NaN.
  const TrajectoryPlan& step(double time, const StateEstimate& estimate);

  /// The disturbance observer at odometry rate (disturbance_observer.odometry_rate; otherwise
  /// this does nothing and returns false): call it with every odometry sample between steps
  /// (the sample given to step() may be observed too: it is used once). The sample is measured
  /// at its stamp, or at `time` (s, the flight clock) when it has none. The velocity the vehicle
  /// gained since the previous sample beyond the current plan, the lag of its response to the
  /// bounded command and to the estimate's own changes taken out, updates the estimate
  /// (DisturbanceObserver::updateSample). Only a plan solved from a measured state predicts the
  /// motion: under another plan the sample only becomes the next one's base. A sample that is not
  /// finite, not newer than the previous one or frozen is ignored. Returns true when the
  /// estimate changed: the plan's disturbance (plan().disturbanceAcceleration()) is then the new
  /// estimate, and a flight stack that flies a copy of the plan sets it there. Never allocates,
  /// never throws.
  bool observe(double time, const StateEstimate& sample);
  /// Forgets the plan and the disturbance estimate: the next step initialises from the state
  /// estimate alone.
  void reset();
  /// Replaces the reference between steps (a replan of the global planner): t is re-projected
  /// onto the new reference and the linearisation keeps its offsets, so t does not jump.
  /// Allocates (new projection table).
  void replaceReference(const Trajectory& reference);
  /// Replaces the corridor between steps; re-sizes the QP if it has more faces. Allocates.
  void replaceCorridor(const Corridor& corridor);
  /// Local corridor modes: the obstacle points (world frame, m) the following steps cut their
  /// corridor from, measured at `stamp` (s, reported in StepReport::local). A view, not a copy: the
  /// caller keeps the buffer alive and unchanged until the next call or the controller's end (the
  /// sensor's double buffer); the cutter indexes it anew in each step. Non-finite points are
  /// ignored. Until the first call a local step has no corridor (FailureReason::no_local_corridor).
  /// No allocation; ignored in global mode.
  void setPointCloud(local::PointSpan cloud, double stamp);
  /// Local corridor modes: the obstacles that move (replacing the previous ones; at most
  /// local::kMaxMovingObstacles, the rest ignored). Each obstacle is kept on one side over the
  /// horizon: the previous plan's (seed's) side where the two come closest. Each stage whose
  /// position in the previous plan comes within local::kMovingObstacleRange of the obstacle's
  /// ball, grown by local_corridor.robot_radius, where the ball will be at the stage's time
  /// gets a row: the plane across that side touching the grown ball. Copied; no allocation. The
  /// cloud may hold their latest returns: the cut keeps the clearance from where they are, the
  /// rows from where they will be.
  void setMovingObstacles(const std::vector<local::MovingObstacle>& obstacles);

  const TrajectoryPlan& plan() const { return plan_; }
  /// Tube of stage k = 1..N used by the latest solve attempt. Local modes: `polyhedron` is the
  /// cutter's; intersected, a row from the global corridor's face f has faces() = -2 - f; a
  /// blocked reference's stop row (across the tangent) and the moving obstacles' rows (last)
  /// have faces() = -1.
  const PolygonTube& tube(int stage) const { return tubes_[static_cast<std::size_t>(stage)]; }
  const StepReport& lastStep() const { return report_; }
  /// The QP of the latest solve attempt and its solution (relative re-timing, see
  /// ContouringProblem): for export and for cross-checks against other solvers.
  const OcpQp& lastQp() const { return problem_.qp(); }
  const OcpQpSolution& lastSolution() const { return solution_; }
  const ControllerStatistics& statistics() const { return statistics_; }
  const DisturbanceObserver& disturbanceObserver() const { return observer_; }
  /// The settings as given at construction; what the controller derives from them (such as
  /// tube.wrap_window from whether the reference is closed) is its private state.
  const ControllerSettings& settings() const { return settings_; }
  const Trajectory& reference() const { return projector_.trajectory(); }
  const Corridor& corridor() const { return corridor_; }
  const FaceHandovers& faceHandovers() const { return handovers_; }
  /// The local corridor cutter (local modes, else nullptr): the latest step's polyhedra.
  const local::LocalCorridorCutter* localCutter() const { return cutter_ ? &*cutter_ : nullptr; }
  /// False until a step has used an estimate (and after reset()): until then the returned plan
  /// is not made from any measurement and must not be flown.
  bool initialized() const { return phase_ != ControllerPhase::waiting_for_estimate; }
  ControllerPhase phase() const { return phase_; }
  /// Fill `profile` with every step's stage times from now on (nullptr: stop). Not owned.
  void setProfile(StepProfile* profile) { profiler_.attach(profile); }

 private:
  struct TubeSummary {
    int stages_without_tube = 0;
    int polyhedron = -1;
    int moving_obstacle_rows = 0;
  };
  struct SolveOutcome {
    IpmInfo solver;
    FailureReason failure = FailureReason::none;
  };

  /// The step's pipeline from a usable estimate and `predicted`, the current plan's state at
  /// `time`: current state (projection), linearisation, tubes, QP build, solve (warm-started
  /// when `warm` and a solution is held), and on success the new plan. Used by the normal step
  /// and by the re-initialisation alike. Returns the report of the attempt (its source,
  /// failures in a row, disturbance and time are the step's to fill); failure none: plan_ now
  /// holds the new plan.
  StepReport planStep(double time, const StateEstimate& estimate, const MpcState& predicted,
                      bool warm);
  /// Fills plan_ from the estimate alone: zero accelerations, t projected globally, nominal
  /// progress ahead.
  void initialize(double time, const StateEstimate& estimate);
  /// The initial state of this step: the estimate, the `predicted` plan's accelerations and
  /// re-timing rates, and t projected near the plan's t; also the distance to the reference.
  MpcState currentState(const MpcState& predicted, const StateEstimate& estimate,
                        double& contouring_distance) const;
  /// `predicted_t`: the current plan's t at the step's time; `reference_time`: this step's t0.
  void linearize(double time, double predicted_t, double reference_time);
  TubeSummary buildTubes();
  /// Local modes: cuts the corridor around this step's seed (stage 0 at `position`) and, when
  /// blocked, sets the stop point and marks the stages past it. False: no corridor (the report
  /// says why).
  bool cutLocalCorridor(double time, const Eigen::Vector3d& position, LocalCorridorStep& report);
  /// Local modes: the tubes of stages 1..N from the cutter's polyhedra (intersected: with the
  /// global corridor's rows), the stop row on the capped stages.
  TubeSummary buildLocalTubes(double time);
  /// The side each moving obstacle is kept on over this step's horizon (a unit vector, the
  /// previous plan's side where it comes closest to the obstacle).
  void chooseMovingObstacleSides(double time);
  /// Appends to the tube, up to `capacity` rows, one row per moving obstacle whose grown ball
  /// at `stage_time` comes within local::kMovingObstacleRange of `linearization`: the plane
  /// across its side, touching the ball. Returns how many.
  int appendMovingObstacleRows(double stage_time, const Eigen::Vector3d& linearization,
                               int capacity, PolygonTube& tube) const;
  /// The cutter's polyhedron whose piece of spine crosses the plane through `point` normal to
  /// the unit `normal` nearest to `anchor`, and that crossing (without one: the spine's end on
  /// the plane's side).
  int spineCrossing(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                    const Eigen::Vector3d& anchor, Eigen::Vector3d* crossing) const;
  /// The tube of the cutter's polyhedron best for stage k's point (preferred first).
  void localTube(int preferred, const Eigen::Vector3d& point, const Eigen::Vector3d& direction,
                 PolygonTube& tube);
  /// Builds and solves the QP from `initial`; on success plan_ holds the new plan.
  SolveOutcome solve(double time, const MpcState& initial, bool warm);
  /// The stop plan: velocityPlan from rest to rest, i.e. `position` held.
  void holdPosition(double time, const Eigen::Vector3d& position);
  /// The horizontal direction away from the cloud's points within the local corridor's clearance
  /// of `position`, each weighted by how deep inside the clearance it is; false when there is
  /// none (no such point, or they surround the position evenly).
  bool escapeDirection(const Eigen::Vector3d& position, Eigen::Vector3d* away) const;
  /// A plan without a solve (the escape, the stop): from `position` at `velocity`, constant
  /// accelerations (within mpc.acceleration_limit on every axis) to `target` velocity, then to
  /// rest on a stage of the horizon, and rest there; exact under zero jerk.
  void velocityPlan(double time, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                    const Eigen::Vector3d& target);
  /// With the envelope enabled: sets the QP's acceleration bounds from the envelope and the
  /// current disturbance estimate, and brings `initial`'s accelerations within them.
  void applyEnvelope(MpcState& initial);
  /// The current plan's planned acceleration minus its disturbance at `time`: what the thrust
  /// gives the vehicle when it flies the plan.
  Eigen::Vector3d thrustSideAcceleration(double time) const;
  /// Advances the vehicle-lag model from vehicle_lag_time_ to `time` under the current plan and
  /// returns the velocity (m/s) the vehicle did not gain meanwhile against the plan: the lagged
  /// part of what the envelope cut off the command (or, with model_vehicle_cut, what the
  /// vehicle's position loop cuts) and of the steps between plans.
  Eigen::Vector3d advanceVehicleLag(double time);
  /// The envelope does not bound the command but the lag model takes the command as the
  /// vehicle's position loop cuts it (VehicleEnvelope::model_vehicle_cut).
  bool modelsPositionLoopCut() const;
  /// The vehicle-lag model runs: with the envelope (bounding or modelled only), or with the
  /// observer at odometry rate (whose residual must not read the lagged response to the
  /// estimate's own steps as a push).
  bool modelsVehicleLag() const;
  bool odometryRateObserver() const;
  /// odometry_rate: after a step, the plan's start becomes the base of the next sample.
  void rebaseObservedSample(double time, const StateEstimate& estimate, bool plan_from_estimate);
  /// FailureReason::none when `estimate` may be used at `time`, else why not.
  FailureReason checkEstimate(double time, const StateEstimate& estimate) const;
  double timeLower() const;
  double timeUpper() const;

  /// As given (settings() returns them unchanged).
  ControllerSettings settings_;
  /// settings_.tube with what the controller derives from its reference: the corridor search's
  /// window wraps around the ends for a closed one (set again by replaceReference).
  TubeSettings tube_settings_;
  Corridor corridor_;
  /// The corridor's face-only hand-overs and their bridges (found at set-up).
  FaceHandovers handovers_;
  ClosestPointProjector projector_;
  ContouringProblem problem_;
  IpmWorkspace workspace_;
  OcpQpSolution solution_;
  DisturbanceObserver observer_;

  std::vector<StageLinearization> stages_;
  std::vector<PolygonTube> tubes_;
  TrajectoryPlan plan_;
  TrajectoryPlan candidate_;

  ControllerPhase phase_ = ControllerPhase::waiting_for_estimate;
  /// solution_ is the used solution of problem_'s latest update() and may warm-start the next
  /// one. Independent of the phase: a rejected estimate does not touch it, a new reference or a
  /// re-sized QP invalidates it while the plan stays.
  bool warm_start_available_ = false;
  int consecutive_failures_ = 0;
  // Reference time minus controller time at the first step (the reference's clock); NaN until
  // then and after reset(). Kept through the re-initialisation after repeated failures.
  double clock_offset_ = std::numeric_limits<double>::quiet_NaN();
  /// With the envelope: the vehicle's thrust-side acceleration minus the plan's (m/s^2, per
  /// axis), a first-order lag of acceleration_lag behind the bounded command, at
  /// vehicle_lag_time_ (NaN: not started).
  Eigen::Vector3d vehicle_lag_error_ = Eigen::Vector3d::Zero();
  double vehicle_lag_time_ = std::numeric_limits<double>::quiet_NaN();
  /// odometry_rate: the previous odometry sample, measured at `time` (its stamp or the clock),
  /// and its velocity error against the current plan (`error`, valid with error_valid: the plan
  /// predicts from a measured state and the sample was compared with it).
  struct ObservedSample {
    bool valid = false;
    bool error_valid = false;
    double time = 0.0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    Eigen::Vector3d error = Eigen::Vector3d::Zero();
  };
  ObservedSample observed_;
  /// odometry_rate: the vehicle-lag model's velocity deficit since the current plan's start.
  Eigen::Vector3d observed_deficit_ = Eigen::Vector3d::Zero();
  /// odometry_rate: the plan's clock minus the measurement time of the estimate it started from
  /// (the odometry's delay; 0 without a stamp): a sample measured at m is compared with the plan
  /// at m + offset.
  double observed_clock_offset_ = 0.0;
  bool observed_since_step_ = false;
  /// The last estimate a step used (for the stale and frozen checks).
  StateEstimate last_estimate_;
  StepReport report_;
  ControllerStatistics statistics_;

  /// Local corridor modes (empty in global mode: the cutter's storage is sized at set-up).
  std::optional<local::LocalCorridorCutter> cutter_;
  local::PointSpan cloud_;
  bool cloud_set_ = false;
  double cloud_stamp_ = std::numeric_limits<double>::quiet_NaN();
  std::array<local::MovingObstacle, local::kMaxMovingObstacles> moving_obstacles_{};
  int moving_obstacle_count_ = 0;
  std::array<Eigen::Vector3d, local::kMaxMovingObstacles> moving_obstacle_sides_{};
  /// plan_ is a solve's (its stage positions can seed the cutter), not initialize()'s or a stop.
  bool plan_solved_ = false;
  /// The latest step's corridor was blocked: the next seed is the reference, not the stopping
  /// plan (a plan at rest in front of the points would look free).
  bool last_blocked_ = false;
  /// The clock term is off while a blocked reference holds the plan (the clock would pull the
  /// re-timing past the stop); the next free step restarts the clock from the plan's t.
  bool clock_suspended_ = false;
  /// This step's seed: stage positions, the reference time each stands for, arc length.
  std::vector<Eigen::Vector3d> seed_;
  bool seed_from_plan_ = false;
  std::vector<double> seed_theta_;
  std::vector<double> seed_arc_;
  /// Per stage: its theta is at or past the stop (sliced at the stop point, a stop row).
  std::vector<char> capped_;
  Eigen::Vector3d stop_point_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d stop_normal_ = Eigen::Vector3d::Zero();
  PolygonTube scratch_tube_;
  PolygonTube global_tube_;
  /// Intersected mode: the global corridor's polyhedron of each stage's tube (search hints).
  std::vector<int> global_hints_;
  StepProfiler profiler_;
};

}  // namespace cmpcc
