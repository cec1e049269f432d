#include "cmpcc/planning/reference_optimizer.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/mpc/triple_integrator.hpp"
#include "cmpcc/planning/time_allocation.hpp"
#include "cmpcc/qp/ipm_solver.hpp"

namespace cmpcc::planning {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
/// State of one lap stage: [p, v, a] per axis, axis-major (x: 0..2, y: 3..5, z: 6..8).
constexpr int kState = 9;
constexpr int kPosition[3] = {0, 3, 6};
constexpr int kRates[6] = {1, 2, 4, 5, 7, 8};  // v, a of each axis: the box-bounded components
/// Weight of the end-state penalty (open: rest at the last waypoint; closed: back at the lap's
/// first state). The solver's end state misses by about (end multiplier) / kEndWeight.
/// 1e8: misses of ~1e-8 m (the landing then moves the last jerks by ~0.1 m/s^3 at most on the
/// random tracks); 1e6 missed by ~1e-6 m and moved them by ~10 m/s^3.
constexpr double kEndWeight = 1e8;

/// The polyhedra a stage must be inside: one, or two at a handover stage.
struct StageSet {
  int first = -1;
  int second = -1;
};

Eigen::Matrix<double, kState, kState> integratorA(double dt) {
  Eigen::Matrix<double, kState, kState> a = Eigen::Matrix<double, kState, kState>::Zero();
  for (int axis = 0; axis < 3; ++axis)
    a.block<3, 3>(3 * axis, 3 * axis) = TripleIntegrator::transition(dt);
  return a;
}

Eigen::Matrix<double, kState, 3> integratorB(double dt) {
  Eigen::Matrix<double, kState, 3> b = Eigen::Matrix<double, kState, 3>::Zero();
  for (int axis = 0; axis < 3; ++axis) b.block<3, 1>(3 * axis, axis) = TripleIntegrator::input(dt);
  return b;
}

/// Polynomial piece over [0, h] from state y under constant jerk j (exact cubic).
PolynomialSegment cubicPiece(const Eigen::Matrix<double, kState, 1>& y, const Eigen::Vector3d& jerk,
                             double h) {
  PolynomialSegment piece;
  piece.duration = h;
  piece.coefficients.resize(3, 4);
  for (int axis = 0; axis < 3; ++axis) {
    piece.coefficients(axis, 0) = y(3 * axis);
    piece.coefficients(axis, 1) = y(3 * axis + 1);
    piece.coefficients(axis, 2) = 0.5 * y(3 * axis + 2);
    piece.coefficients(axis, 3) = jerk(axis) / 6.0;
  }
  return piece;
}

class ReferenceProblem {
 public:
  ReferenceProblem(const PathCorridor& corridor, const TaughtPolyline& path,
                   const ReferenceSettings& settings)
      : corridor_(corridor), path_(path), settings_(settings) {
    // Guess accelerations at half the limit: the smooth reference needs the rest to round the
    // corners the guess takes at constant speed.
    guess_ = guessTiming(path, settings.max_speed, 0.5 * settings.max_acceleration, 0.05);
    origin_ = path.closed() ? path.vertices().front() : path.vertices().back();
    const std::size_t n = corridor.corridor.size();
    margins_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Polyhedron& polyhedron = corridor.corridor.polyhedron(i);
      margins_[i].resize(polyhedron.faceCount());
      for (Eigen::Index f = 0; f < polyhedron.faceCount(); ++f) {
        margins_[i](f) = faceMargin(polyhedron.normal(f), settings.max_acceleration, settings.dt);
      }
    }
  }

  double guessDuration() const { return guess_.duration(); }

  struct Outcome {
    bool feasible = false;
    int steps = 0;
    IpmInfo info;
    std::vector<Eigen::Matrix<double, kState, 1>>
        states;                          ///< lap stages (open: 0..N, closed: 0..M-1)
    std::vector<Eigen::Vector3d> jerks;  ///< one per step
    double peak_speed = 0.0;
    double peak_acceleration = 0.0;
  };

  /// Solves for a duration of about scale * guessDuration(). The end state (rest at the last
  /// waypoint; the lap's first state for a closed lap) is a heavy penalty; the caller lands on
  /// it exactly by re-solving the last three jerks (landExactly).
  Outcome solve(double scale) const {
    const double dt = settings_.dt;
    const double wanted = std::ceil(scale * guess_.duration() / dt);
    if (!(wanted <= kMaxReferenceStages)) {
      throw std::invalid_argument(
          "the reference would need " + shortestNumberText(wanted) + " stages (about " +
          shortestNumberText(scale * guess_.duration()) + " s at dt = " + shortestNumberText(dt) +
          " s), more than " + std::to_string(kMaxReferenceStages) +
          ": raise planner.dt or planner.max_speed, or shorten the path");
    }
    const int steps = std::max(4, static_cast<int>(wanted));
    std::vector<StageSet> sets;
    if (!assign(steps, sets)) return {};
    return path_.closed() ? solveClosed(steps, sets) : solveOpen(steps, sets);
  }

 private:
  /// Stage k's polyhedra from the guess at the matching time, advancing by at most one
  /// polyhedron per stage (a handover stage is in both). False when the chain cannot be
  /// followed in `steps` (too few stages for the polyhedra).
  bool assign(int steps, std::vector<StageSet>& sets) const {
    const double stretch = guess_.duration() / (steps * settings_.dt);
    const int n = static_cast<int>(corridor_.corridor.size());
    const double length = path_.length();
    const auto target = [&](int k) {
      return static_cast<int>(activePolyhedron(corridor_, guess_.arcAt(k * settings_.dt * stretch),
                                               length, path_.closed()));
    };
    const int lap_stages = path_.closed() ? steps : steps + 1;
    sets.assign(static_cast<std::size_t>(lap_stages), {});
    int current = target(0);
    sets[0] = {current, -1};
    // How many polyhedra the chain must still pass from `current` to reach `goal` going forward.
    const auto ahead = [&](int goal) {
      return path_.closed() ? ((goal - current) % n + n) % n : goal - current;
    };
    for (int k = 1; k < lap_stages; ++k) {
      const int goal = target(k);
      if (ahead(goal) > 0 && ahead(goal) < n) {
        const int next = (current + 1) % n;
        sets[static_cast<std::size_t>(k)] = {current, next};
        current = next;
      } else {
        sets[static_cast<std::size_t>(k)] = {current, -1};
      }
    }
    if (!path_.closed()) return current == n - 1;
    // The seam: stage 0 follows stage steps - 1.
    const int first = sets[0].first;
    if (current == first) return true;
    if ((current + 1) % n == first) {
      sets[0] = {current, first};
      return true;
    }
    return false;
  }

  int rowCount(const StageSet& set) const {
    int rows = static_cast<int>(
        corridor_.corridor.polyhedron(static_cast<std::size_t>(set.first)).faceCount());
    if (set.second >= 0)
      rows += static_cast<int>(
          corridor_.corridor.polyhedron(static_cast<std::size_t>(set.second)).faceCount());
    return rows;
  }

  /// Rows n . p <= d - margin of the stage's polyhedra, on the position columns at `offset`.
  void fillRows(const StageSet& set, Eigen::MatrixXd& c, Eigen::VectorXd& lower,
                Eigen::VectorXd& upper) const {
    c.setZero();
    lower.setConstant(-kInfinity);
    int row = 0;
    for (int which : {set.first, set.second}) {
      if (which < 0) continue;
      const Polyhedron& polyhedron = corridor_.corridor.polyhedron(static_cast<std::size_t>(which));
      for (Eigen::Index f = 0; f < polyhedron.faceCount(); ++f, ++row) {
        for (int axis = 0; axis < 3; ++axis)
          c(row, kPosition[axis]) = polyhedron.normals()(f, axis);
        // In the problem's frame (origin_ moved to zero).
        upper(row) = polyhedron.offset(f) - polyhedron.normal(f).dot(origin_) -
                     margins_[static_cast<std::size_t>(which)](f);
      }
    }
  }

  void setStageCost(OcpQp& qp, int stage, int state_offset) const {
    const double dt = settings_.dt;
    // 1/2 u'Ru = dt |j|^2 and 1/2 x'Qx = w dt |a|^2: the integrals, stage by stage.
    qp.R[stage] = 2.0 * dt * Eigen::MatrixXd::Identity(3, 3);
    for (int axis = 0; axis < 3; ++axis) {
      const int index = state_offset + 3 * axis + 2;
      qp.Q[stage](index, index) = 2.0 * settings_.acceleration_weight * dt;
    }
  }

  void setRateBounds(OcpQp& qp, int stage) const {
    // |v| between stages exceeds its stage values by at most max_acceleration dt / 4 (v is
    // quadratic on a step with |v''| = |j| <= 2 max_acceleration / dt): tighten by that.
    const double speed = settings_.max_speed - 0.25 * settings_.max_acceleration * settings_.dt;
    for (int i = 0; i < 6; ++i) {
      qp.idxbx[stage][static_cast<std::size_t>(i)] = kRates[i];
      const double bound = i % 2 == 0 ? speed : settings_.max_acceleration;
      qp.lbx[stage](i) = -bound;
      qp.ubx[stage](i) = bound;
    }
  }

  /// Rest to rest: x_0 at rest at the first waypoint, the state after the last step drawn to
  /// rest at the last waypoint by kEndWeight / 2 |x_N - end|^2, stage k inside sets[k] for
  /// 0 < k < steps. Positions are relative to the last waypoint (origin_), so the end penalty
  /// has no linear term: the solver scales its stationarity test by the largest linear cost
  /// term, and -kEndWeight * end would loosen it a millionfold. (Pinning x_N with lower = upper
  /// bounds instead made the Riccati factor lose definiteness on some tracks.)
  Outcome solveOpen(int steps, const std::vector<StageSet>& sets) const {
    const int horizon = steps;
    OcpQpDims dims(horizon, kState, 3);
    for (int k = 1; k < horizon; ++k) {
      dims.nbx[k] = 6;
      dims.ng[k] = rowCount(sets[static_cast<std::size_t>(k)]);
    }
    OcpQp qp(dims);
    qp.x0 = Eigen::VectorXd::Zero(kState);
    for (int axis = 0; axis < 3; ++axis)
      qp.x0(3 * axis) = path_.vertices().front()(axis) - origin_(axis);
    const Eigen::MatrixXd a = integratorA(settings_.dt);
    const Eigen::MatrixXd b = integratorB(settings_.dt);
    for (int k = 0; k < horizon; ++k) {
      qp.A[k] = a;
      qp.B[k] = b;
      setStageCost(qp, k, 0);
    }
    for (int k = 1; k < horizon; ++k) {
      setRateBounds(qp, k);
      fillRows(sets[static_cast<std::size_t>(k)], qp.C[k], qp.lg[k], qp.ug[k]);
    }
    qp.Q[horizon] = kEndWeight * Eigen::MatrixXd::Identity(kState, kState);
    return run(qp, steps, 0, steps + 1, 0);
  }

  /// A periodic lap of `steps` stages y_0..y_{steps-1}, y_steps = y_0 drawn by a heavy
  /// penalty (kEndWeight, as the open end). The solver takes x_0 as data, so the lap's first state
  /// is chosen by the stage-0 input (x_1 = [u_0; u_0]) and carried as a constant copy in the state;
  /// the last transition outputs y_steps - y_0, which costs kSeamWeight / 2 |.|^2. (Pinning that
  /// difference to zero with lower = upper bounds, as the open ends are, made the Riccati factor
  /// lose definiteness: a huge rank-deficient terminal weight on the 18-state.)
  Outcome solveClosed(int steps, const std::vector<StageSet>& sets) const {
    const int horizon = steps + 1;
    OcpQpDims dims(horizon, 2 * kState, 3);
    dims.nx[0] = kState;
    dims.nu[0] = kState;
    dims.nx[horizon] = kState;
    for (int k = 1; k <= steps; ++k) {
      dims.nbx[k] = 6;
      dims.ng[k] = rowCount(sets[static_cast<std::size_t>(k - 1)]);
    }
    OcpQp qp(dims);
    qp.x0 = Eigen::VectorXd::Zero(kState);
    const Eigen::MatrixXd a = integratorA(settings_.dt);
    const Eigen::MatrixXd b = integratorB(settings_.dt);
    qp.A[0].setZero();
    qp.B[0].setZero();
    qp.B[0].topRows(kState).setIdentity();
    qp.B[0].bottomRows(kState).setIdentity();
    // A tiny pull of the lap's first state towards the first waypoint (the origin here):
    // nothing else in the cost acts on u_0 directly; this keeps R_0 definite.
    constexpr double kStartRegularisation = 1e-8;
    qp.R[0] = kStartRegularisation * Eigen::MatrixXd::Identity(kState, kState);
    for (int k = 1; k <= steps; ++k) {
      if (k < steps) {
        qp.A[k].setZero();
        qp.A[k].topLeftCorner(kState, kState) = a;
        qp.A[k].bottomRightCorner(kState, kState).setIdentity();
        qp.B[k].setZero();
        qp.B[k].topRows(kState) = b;
      } else {
        qp.A[k].leftCols(kState) = a;
        qp.A[k].rightCols(kState) = -Eigen::MatrixXd::Identity(kState, kState);
        qp.B[k] = b;
      }
      setStageCost(qp, k, 0);
      setRateBounds(qp, k);
      Eigen::MatrixXd c = Eigen::MatrixXd::Zero(dims.ng[k], kState);
      fillRows(sets[static_cast<std::size_t>(k - 1)], c, qp.lg[k], qp.ug[k]);
      qp.C[k].setZero();
      qp.C[k].leftCols(kState) = c;
    }
    qp.Q[horizon] = kEndWeight * Eigen::MatrixXd::Identity(kState, kState);
    return run(qp, steps, 1, steps, 1);
  }

  Outcome run(const OcpQp& qp, int steps, int first_state, int state_count, int first_input) const {
    IpmSettings ipm = IpmSettings::robust();
    ipm.max_iterations = 100;
    IpmSolver solver(qp.dims, ipm);
    OcpQpSolution solution(qp.dims);
    Outcome outcome;
    outcome.steps = steps;
    outcome.info = solver.solve(qp, solution);
    outcome.feasible = outcome.info.status == IpmStatus::solved;
    if (!outcome.feasible) return outcome;
    for (int k = 0; k < state_count; ++k) {
      Eigen::Matrix<double, kState, 1> y =
          solution.x[static_cast<std::size_t>(first_state + k)].head<kState>();
      for (int axis = 0; axis < 3; ++axis) y(3 * axis) += origin_(axis);
      outcome.states.push_back(y);
      const Eigen::Vector3d velocity(y(1), y(4), y(7));
      outcome.peak_speed = std::max(outcome.peak_speed, velocity.norm());
      outcome.peak_acceleration =
          std::max({outcome.peak_acceleration, std::abs(y(2)), std::abs(y(5)), std::abs(y(8))});
    }
    for (int k = 0; k < steps; ++k) {
      const Eigen::VectorXd& u = solution.u[static_cast<std::size_t>(first_input + k)];
      outcome.jerks.emplace_back(u(0), u(1), u(2));
    }
    return outcome;
  }

  const PathCorridor& corridor_;
  const TaughtPolyline& path_;
  ReferenceSettings settings_;
  GuessTiming guess_;
  std::vector<Eigen::VectorXd> margins_;
  /// The problem's positions are relative to this: the last waypoint (open) or the first.
  Eigen::Vector3d origin_;
};

}  // namespace

void ReferenceSettings::validate() const {
  const auto positive = [](const char* field, double value) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      std::ostringstream message;
      message << "ReferenceSettings." << field << " = " << value << ": must be positive and finite";
      throw std::invalid_argument(message.str());
    }
  };
  positive("max_speed", max_speed);
  positive("max_acceleration", max_acceleration);
  positive("dt", dt);
  if (!(acceleration_weight >= 0.0) || !std::isfinite(acceleration_weight)) {
    std::ostringstream message;
    message << "ReferenceSettings.acceleration_weight = " << acceleration_weight
            << ": must be finite and >= 0";
    throw std::invalid_argument(message.str());
  }
  if (!(target_ratio_low > 0.0 && target_ratio_low < 1.0)) {
    std::ostringstream message;
    message << "ReferenceSettings.target_ratio_low = " << target_ratio_low << ": must be in (0, 1)";
    throw std::invalid_argument(message.str());
  }
  if (max_rounds < 1) {
    throw std::invalid_argument("ReferenceSettings.max_rounds = " + std::to_string(max_rounds) +
                                ": must be >= 1");
  }
  if (0.25 * max_acceleration * dt >= max_speed) {
    std::ostringstream message;
    message << "ReferenceSettings.dt = " << dt << ": too long for max_speed = " << max_speed
            << " and max_acceleration = " << max_acceleration
            << " (max_acceleration dt / 4 must stay below max_speed)";
    throw std::invalid_argument(message.str());
  }
}

double faceMargin(const Eigen::Vector3d& normal, double max_acceleration, double dt) {
  return normal.lpNorm<1>() * max_acceleration * dt * dt / 8.0 + 1e-6;
}

Trajectory optimizeReference(const PathCorridor& corridor, const TaughtPolyline& path,
                             const ReferenceSettings& settings, ReferenceReport* report) {
  settings.validate();
  if (corridor.corridor.empty()) throw std::invalid_argument("optimizeReference: empty corridor");
  ReferenceProblem problem(corridor, path, settings);
  // Time refinement on the scale of the guess's duration: v ~ 1/scale and a ~ 1/scale^2, so
  // ratio = max(peak speed / max_speed, sqrt(peak acceleration / max_acceleration)) ~ 1/scale.
  // The guess is stretched until the problem is feasible, then scaled until the ratio is in
  // [target_ratio_low, 1]. Bracket: `fast` is the largest scale known too fast (infeasible, or
  // over the limits), `good` the smallest known within them.
  const double target = 0.5 * (1.0 + settings.target_ratio_low);
  double fast = 0.0;
  double good = kInfinity;  // infinity: none known yet
  std::optional<ReferenceProblem::Outcome> best;
  double best_duration = kInfinity;
  double scale = 1.0;
  int rounds = 0;
  for (; rounds < settings.max_rounds; ++rounds) {
    ReferenceProblem::Outcome outcome = problem.solve(scale);
    double next = scale;
    if (!outcome.feasible) {
      fast = std::max(fast, scale);
      next = good < kInfinity ? 0.5 * (scale + good) : scale * 1.3;
    } else {
      const double ratio =
          std::max(outcome.peak_speed / settings.max_speed,
                   std::sqrt(outcome.peak_acceleration / settings.max_acceleration));
      const double duration = static_cast<double>(outcome.jerks.size()) * settings.dt;
      const bool within = ratio <= 1.0;
      const bool done = within && ratio >= settings.target_ratio_low;
      if (within && duration < best_duration) {
        best_duration = duration;
        best = outcome;
      }
      if (done) {
        ++rounds;
        break;
      }
      if (within) {
        good = std::min(good, scale);
      } else {
        fast = std::max(fast, scale);
      }
      next = scale * ratio / target;  // aim at the middle of the target band
    }
    // Stay inside the bracket (bisect when the prediction leaves it).
    if (next <= fast) next = good < kInfinity ? 0.5 * (fast + good) : fast * 1.3;
    if (next >= good) next = 0.5 * (std::max(fast, 0.5 * good) + good);
    scale = next;
  }
  if (!best) {
    std::ostringstream message;
    message << "the reference is infeasible: no duration up to " << scale * problem.guessDuration()
            << " s gives a solvable minimum-jerk problem in the corridor (" << rounds << " tries)";
    throw std::invalid_argument(message.str());
  }
  const ReferenceProblem::Outcome& outcome = *best;
  const double dt = settings.dt;
  const std::size_t steps = outcome.jerks.size();
  Eigen::Matrix<double, kState, 1> end = outcome.states.front();
  if (!path.closed()) {
    end.setZero();
    for (int axis = 0; axis < 3; ++axis) end(3 * axis) = path.vertices().back()(axis);
  }
  // Roll the jerks out exactly (not the solver's states, equal to them within its equality
  // tolerance): consecutive pieces then join in p, v, a to rounding. The last three jerks are
  // re-solved so that the roll-out lands exactly on the end state (a triple integrator reaches
  // any state in three held-jerk steps): they change by about the penalty's miss / dt^3.
  std::vector<Eigen::Vector3d> jerks = outcome.jerks;
  const Eigen::Matrix<double, kState, kState> a = integratorA(dt);
  const Eigen::Matrix<double, kState, 3> b = integratorB(dt);
  Eigen::Matrix<double, kState, 1> y = outcome.states.front();
  double deviation = 0.0;
  for (std::size_t k = 0; k + 3 < steps; ++k) {
    y = a * y + b * jerks[k];
    deviation = std::max(deviation, (y - outcome.states[k + 1]).cwiseAbs().maxCoeff());
  }
  const Eigen::Matrix3d a1 = TripleIntegrator::transition(dt);
  const Eigen::Vector3d b1 = TripleIntegrator::input(dt);
  Eigen::Matrix3d reach;
  reach << a1 * a1 * b1, a1 * b1, b1;
  const Eigen::PartialPivLU<Eigen::Matrix3d> reach_lu(reach);
  double landing_change = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d from = y.segment<3>(3 * axis);
    const Eigen::Vector3d landing = reach_lu.solve(end.segment<3>(3 * axis) - a1 * a1 * a1 * from);
    for (int i = 0; i < 3; ++i) {
      landing_change = std::max(landing_change, std::abs(landing(i) - jerks[steps - 3 + i](axis)));
      jerks[steps - 3 + i](axis) = landing(i);
    }
  }
  std::vector<PolynomialSegment> pieces;
  pieces.reserve(steps);
  y = outcome.states.front();
  for (std::size_t k = 0; k < steps; ++k) {
    pieces.push_back(cubicPiece(y, jerks[k], dt));
    y = a * y + b * jerks[k];
  }
  if (report) {
    report->rounds = rounds;
    report->duration = best_duration;
    report->peak_speed = outcome.peak_speed;
    report->peak_axis_acceleration = outcome.peak_acceleration;
    report->solver = outcome.info;
    report->rollout_deviation = deviation;
    report->landing_jerk_change = landing_change;
  }
  return Trajectory(0.0, std::move(pieces),
                    path.closed() ? TrajectoryTopology::closed : TrajectoryTopology::open);
}

}  // namespace cmpcc::planning
