#pragma once
/// @file
/// The CMPCC quadratic program of one receding-horizon step, built into a reusable OcpQp.
///
/// Stages k = 0..N with x_k = [x, vx, ax, y, vy, ay, z, vz, az, tau, vt, at] and
/// u_k = [jx, jy, jz, jt]. Inside the QP the re-timing variable is tau = t - t0, relative to the
/// reference time t0 of the initial state: with absolute t the problem is badly conditioned (see
/// docs/decisions.md). Stage k = 1..N carries
///   - the linearised contouring cost |pos_k - g_k tau_k - c_k|^2 - rho vt_k, with
///     g_k = p'(theta_k) and c_k = p(theta_k) - g_k (theta_k - t0), in the solver's 1/2 z'Hz form;
///   - the progress-rate term w (vt_k - 1)^2;
///   - box bounds on v, a (x, y, z) and vt, at (tau only with MpcSettings::bound_time);
///   - the polygon tube C_k pos_k <= b_k - margin, softened by L1 slacks unless the tube is hard;
///   - at k = N, three rows |v_mu,N| <= |p'_mu(theta_N)| (the terminal velocity constraint) with
///     L1 slacks, after the tube rows.
/// Stage k = 0..N-1 carries the jerk regularisation and jerk bounds.

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "cmpcc/geometry/polygon_tube.hpp"
#include "cmpcc/mpc/mpc_settings.hpp"
#include "cmpcc/mpc/trajectory_plan.hpp"
#include "cmpcc/qp/ocp_qp.hpp"
#include "cmpcc/qp/ocp_qp_solution.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc {

/// Where the reference is linearised for one stage.
struct StageLinearization {
  double theta = 0.0;                                  ///< absolute reference time (s)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< p(theta) (m)
  Eigen::Vector3d tangent = Eigen::Vector3d::Zero();   ///< p'(theta) (m/s)
};

class ContouringProblem {
 public:
  /// Allocates the QP for `settings.horizon` stages with room for `tube_rows` tube rows per
  /// stage (rows a tube does not use are switched off with infinite bounds).
  /// Throws std::invalid_argument when the settings are invalid or tube_rows is out of
  /// [0, PolygonTube::kMaxFaces].
  ContouringProblem(const MpcSettings& settings, int tube_rows);

  const MpcSettings& settings() const { return settings_; }
  int tubeRowCapacity() const { return tube_rows_; }
  const OcpQp& qp() const { return qp_; }

  /// Fills the stage data of the QP. `initial` is the current state with absolute t (its tau is
  /// set to 0 inside the QP); `stages[k]` for k = 1..N the linearisation; `tubes[k]` for
  /// k = 1..N the tube of stage k (a tube without rows leaves the stage unconstrained);
  /// `time_lower` / `time_upper` bound absolute t (infinite for none). No allocation.
  /// `clock_time`: the reference clock at stage 0 (absolute reference time; stage k's is
  /// clock_time + k dt) for MpcSettings::clock_weight, or NaN (default) for no clock term.
  void update(const MpcState& initial, const std::vector<StageLinearization>& stages,
              const std::vector<PolygonTube>& tubes, double time_lower, double time_upper,
              double clock_time = std::numeric_limits<double>::quiet_NaN());

  /// Sets the acceleration bounds of x, y, z (m/s^2) of every stage k = 1..N, kept by later
  /// updates; lower < 0 < upper per axis. The constructor sets the symmetric
  /// MpcSettings::acceleration_limit. No allocation.
  void setAccelerationBounds(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper);

  /// Copies a QP solution into `plan`, adding t0 back to the re-timing states.
  void extractPlan(const std::vector<Eigen::VectorXd>& states,
                   const std::vector<Eigen::VectorXd>& inputs, TrajectoryPlan& plan) const;

  /// t0 of the latest update(): the reference time the QP's tau is relative to.
  double initialReferenceTime() const { return t0_; }

  /// Turns `solution`, the solution of the update() before the latest one, into a warm start of
  /// the latest: one stage on (OcpQpSolution::shift) and its tau moved from that update's t0 to
  /// the latest one's. No allocation.
  void shiftWarmStart(OcpQpSolution& solution) const;

  /// Largest slack of the tube rows in `solution` (m): how far outside its tube the plan goes.
  /// The terminal velocity rows' slacks are not counted.
  double maxTubeSlack(const OcpQpSolution& solution) const;
  /// Stages k = 1..N whose tube is active in `solution`: a tube row within `tolerance` (m) of its
  /// bound (the margin included), or a tube slack above it. The terminal velocity rows do not
  /// count. 1e-4 m: well above the solver's tolerances, well below any tracking error that
  /// matters.
  int bindingTubeStages(const OcpQpSolution& solution, double tolerance = 1e-4) const;

  /// Position of each box-bounded state in a stage's lbx / ubx (k = 1..N): v, a of x, y, z, then
  /// tau, vt, at. kBoundedStateIndex maps them to state indices.
  enum BoundedState : int {
    kBoundVelocityX,
    kBoundAccelerationX,
    kBoundVelocityY,
    kBoundAccelerationY,
    kBoundVelocityZ,
    kBoundAccelerationZ,
    kBoundTau,
    kBoundProgressRate,
    kBoundProgressAcceleration,
    kBoundedStates,
  };
  static constexpr int kBoundedStateIndex[kBoundedStates] = {kAxisX + 1, kAxisX + 2, kAxisY + 1,
                                                             kAxisY + 2, kAxisZ + 1, kAxisZ + 2,
                                                             kAxisT,     kAxisT + 1, kAxisT + 2};

 private:
  MpcSettings settings_;
  int tube_rows_;
  double t0_ = 0.0;
  double previous_t0_ = 0.0;  ///< t0 of the update() before the latest (for shiftWarmStart)
  OcpQp qp_;
};

}  // namespace cmpcc
