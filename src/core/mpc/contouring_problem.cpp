#include "cmpcc/mpc/contouring_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "cmpcc/mpc/triple_integrator.hpp"

namespace cmpcc {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr int kPositionIndex[3] = {kAxisX, kAxisY, kAxisZ};

// Rows of stage k: the tube's (if any), then at k = N the three terminal velocity rows.
int tubeRowsOf(const MpcSettings& settings, int tube_rows) {
  return settings.tube_constraints ? tube_rows : 0;
}

int terminalRows(const MpcSettings& settings, int k) {
  return k == settings.horizon && settings.terminal_velocity_constraint ? 3 : 0;
}

OcpQpDims makeDims(const MpcSettings& settings, int tube_rows) {
  OcpQpDims dims(settings.horizon, 12, 4);
  for (int k = 0; k < settings.horizon; ++k) dims.nbu[k] = 4;
  const int rows = tubeRowsOf(settings, tube_rows);
  for (int k = 1; k <= settings.horizon; ++k) {
    dims.nbx[k] = ContouringProblem::kBoundedStates;
    dims.ng[k] = rows + terminalRows(settings, k);
    dims.ns[k] = (settings.soft_tube ? rows : 0) + terminalRows(settings, k);
  }
  return dims;
}

// Largest margin (m) the slice can keep on every side: the requested one, or, where the slice is
// narrower, the distance from its vertex centroid to its nearest edge (the centroid is inside a
// convex polygon, so the shrunk polygon still holds it: the plan takes the middle).
double effectiveMargin(const PolygonTube& tube, double margin) {
  if (margin <= 0.0 || tube.vertexCount() == 0) return 0.0;
  const Eigen::Vector3d centroid = tube.vertices.colwise().mean().transpose();
  double room = margin;
  for (int row = 0; row < tube.rowCount(); ++row) {
    room = std::min(room, tube.b(row) - tube.C.row(row).dot(centroid));
  }
  return std::max(room, 0.0);
}

int validatedRows(const MpcSettings& settings, int tube_rows) {
  settings.validate();
  if (tube_rows < 0 || tube_rows > PolygonTube::kMaxFaces) {
    throw std::invalid_argument("ContouringProblem: tube_rows = " + std::to_string(tube_rows) +
                                ": must be in [0, " + std::to_string(PolygonTube::kMaxFaces) + "]");
  }
  return tube_rows;
}

}  // namespace

ContouringProblem::ContouringProblem(const MpcSettings& settings, int tube_rows)
    : settings_(settings),
      tube_rows_(validatedRows(settings, tube_rows)),
      qp_(makeDims(settings, tube_rows)) {
  const int horizon = settings_.horizon;
  qp_.dynamics = DynamicsKind::integrator_chain;  // A, B below: four triple-integrator chains
  const Eigen::Matrix3d a = TripleIntegrator::transition(settings_.dt);
  const Eigen::Vector3d b = TripleIntegrator::input(settings_.dt);
  for (int k = 0; k < horizon; ++k) {
    qp_.A[k].setZero();
    qp_.B[k].setZero();
    for (int axis = 0; axis < 4; ++axis) {
      qp_.A[k].block<3, 3>(3 * axis, 3 * axis) = a;
      qp_.B[k].block<3, 1>(3 * axis, axis) = b;
    }
    // The solver minimises 1/2 u'Ru: R = 2 w I is the cost w |u|^2.
    qp_.R[k] = 2.0 * settings_.jerk_weight * Eigen::Matrix4d::Identity();
    for (int axis = 0; axis < 4; ++axis) qp_.idxbu[k][axis] = axis;
    qp_.lbu[k] << -settings_.jerk_limit, -settings_.progress_jerk_limit;
    qp_.ubu[k] << settings_.jerk_limit, settings_.progress_jerk_limit;
  }
  for (int k = 1; k <= horizon; ++k) {
    for (int i = 0; i < kBoundedStates; ++i) qp_.idxbx[k][i] = kBoundedStateIndex[i];
    for (int axis = 0; axis < 3; ++axis) {
      const int velocity = kBoundVelocityX + 2 * axis;
      const int acceleration = kBoundAccelerationX + 2 * axis;
      qp_.lbx[k](velocity) = -settings_.velocity_limit(axis);
      qp_.ubx[k](velocity) = settings_.velocity_limit(axis);
      qp_.lbx[k](acceleration) = -settings_.acceleration_limit(axis);
      qp_.ubx[k](acceleration) = settings_.acceleration_limit(axis);
    }
    qp_.lbx[k](kBoundProgressRate) = settings_.progress_rate_min;
    qp_.ubx[k](kBoundProgressRate) = settings_.progress_rate_max;
    qp_.lbx[k](kBoundProgressAcceleration) = -settings_.progress_acceleration_limit;
    qp_.ubx[k](kBoundProgressAcceleration) = settings_.progress_acceleration_limit;
    if (qp_.dims.ng[k] > 0) {
      qp_.C[k].setZero();
      qp_.lg[k].setConstant(-kInfinity);
      qp_.ug[k].setConstant(kInfinity);
    }
    const int rows = tubeRowsOf(settings_, tube_rows_);
    const int terminal = terminalRows(settings_, k);
    const int soft_tube_rows = settings_.soft_tube ? rows : 0;
    for (int row = 0; row < soft_tube_rows; ++row) {
      qp_.idxs[k][row] = row;
      qp_.zs[k](row) = settings_.tube_slack_weight;
    }
    for (int i = 0; i < terminal; ++i) {
      // Row rows + i bounds the velocity of axis i (set in update()).
      qp_.C[k](rows + i, kPositionIndex[i] + 1) = 1.0;
      qp_.idxs[k][soft_tube_rows + i] = rows + i;
      qp_.zs[k](soft_tube_rows + i) = settings_.terminal_velocity_slack_weight;
    }
    if (qp_.dims.ns[k] > 0) qp_.Zs[k].setZero();
  }
}

void ContouringProblem::update(const MpcState& initial,
                               const std::vector<StageLinearization>& stages,
                               const std::vector<PolygonTube>& tubes, double time_lower,
                               double time_upper, double clock_time) {
  const int horizon = settings_.horizon;
  previous_t0_ = t0_;
  t0_ = initial(kAxisT);
  qp_.x0 = initial;
  qp_.x0(kAxisT) = 0.0;
  const bool bounded = settings_.bound_time;
  const double relative_lower =
      bounded && std::isfinite(time_lower) ? time_lower - t0_ : -kInfinity;
  const double relative_upper = bounded && std::isfinite(time_upper) ? time_upper - t0_ : kInfinity;

  for (int k = 1; k <= horizon; ++k) {
    const StageLinearization& stage = stages[k];
    const Eigen::Vector3d& g = stage.tangent;
    const Eigen::Vector3d c = stage.position - g * (stage.theta - t0_);
    // Cost |pos - g tau - c|^2 = 1/2 z' H z + h' z + const on z = (pos, tau).
    Eigen::MatrixXd& hessian = qp_.Q[k];
    Eigen::VectorXd& gradient = qp_.q[k];
    hessian.setZero();
    gradient.setZero();
    for (int i = 0; i < 3; ++i) {
      const int row = kPositionIndex[i];
      hessian(row, row) = 2.0;
      hessian(row, kAxisT) = -2.0 * g(i);
      hessian(kAxisT, row) = -2.0 * g(i);
      gradient(row) = -2.0 * c(i);
    }
    hessian(kAxisT, kAxisT) = 2.0 * g.squaredNorm();
    gradient(kAxisT) = 2.0 * g.dot(c);
    // -rho vt + w (vt - 1)^2 = 1/2 (2 w) vt^2 - (rho + 2 w) vt + const.
    const double rate_weight = settings_.progress_rate_weight;
    hessian(kAxisT + 1, kAxisT + 1) = 2.0 * rate_weight;
    gradient(kAxisT + 1) = -settings_.progress_weight - 2.0 * rate_weight;
    if (settings_.clock_weight > 0.0 && std::isfinite(clock_time)) {
      // w (tau + t0 - clock_k)^2 = 1/2 (2 w) tau^2 + 2 w (t0 - clock_k) tau + const.
      const double clock = clock_time + settings_.dt * k;
      hessian(kAxisT, kAxisT) += 2.0 * settings_.clock_weight;
      gradient(kAxisT) += 2.0 * settings_.clock_weight * (t0_ - clock);
    }

    qp_.lbx[k](kBoundTau) = relative_lower;
    qp_.ubx[k](kBoundTau) = relative_upper;
    const int tube_rows = tubeRowsOf(settings_, tube_rows_);
    for (int i = 0; i < terminalRows(settings_, k); ++i) {
      const double limit = std::min(settings_.velocity_limit(i),
                                    std::abs(g(i)) + settings_.terminal_velocity_margin);
      qp_.lg[k](tube_rows + i) = -limit;
      qp_.ug[k](tube_rows + i) = limit;
    }

    if (tube_rows == 0) continue;
    const PolygonTube& tube = tubes[k];
    const int rows = tube.hasRows() ? std::min(tube.rowCount(), tube_rows_) : 0;
    const double margin = rows > 0 ? effectiveMargin(tube, settings_.tube_margin) : 0.0;
    for (int row = 0; row < tube_rows_; ++row) {
      if (row < rows) {
        for (int i = 0; i < 3; ++i) qp_.C[k](row, kPositionIndex[i]) = tube.C(row, i);
        qp_.ug[k](row) = tube.b(row) - margin;
      } else {
        for (int i = 0; i < 3; ++i) qp_.C[k](row, kPositionIndex[i]) = 0.0;
        qp_.ug[k](row) = kInfinity;
      }
    }
  }
}

void ContouringProblem::setAccelerationBounds(const Eigen::Vector3d& lower,
                                              const Eigen::Vector3d& upper) {
  for (int k = 1; k <= settings_.horizon; ++k) {
    for (int axis = 0; axis < 3; ++axis) {
      const int acceleration = kBoundAccelerationX + 2 * axis;
      qp_.lbx[k](acceleration) = lower(axis);
      qp_.ubx[k](acceleration) = upper(axis);
    }
  }
}

void ContouringProblem::extractPlan(const std::vector<Eigen::VectorXd>& states,
                                    const std::vector<Eigen::VectorXd>& inputs,
                                    TrajectoryPlan& plan) const {
  const int horizon = settings_.horizon;
  for (int k = 0; k <= horizon; ++k) {
    plan.state(k) = states[k];
    plan.state(k)(kAxisT) += t0_;
  }
  for (int k = 0; k < horizon; ++k) plan.input(k) = inputs[k];
}

void ContouringProblem::shiftWarmStart(OcpQpSolution& solution) const {
  solution.shift();
  // The last stage has no successor to take: roll the repeated last input through the
  // dynamics instead of repeating the last state, so the guess satisfies every dynamics row
  // (a repeated state misses the last one by a step's velocity, 0.2 m at 4 m/s).
  const int last = settings_.horizon;
  // Fixed-size views (the sizes are this problem's): a dynamic-size product goes through the
  // general matrix-vector kernel, several times the cost of these 12 x 12 and 12 x 4 ones.
  Eigen::Map<Eigen::Matrix<double, 12, 1>> terminal(solution.x[last].data());
  const Eigen::Map<const Eigen::Matrix<double, 12, 12>> A(qp_.A[last - 1].data());
  const Eigen::Map<const Eigen::Matrix<double, 12, 4>> B(qp_.B[last - 1].data());
  terminal = Eigen::Map<const Eigen::Matrix<double, 12, 1>>(qp_.b[last - 1].data());
  terminal.noalias() +=
      A * Eigen::Map<const Eigen::Matrix<double, 12, 1>>(solution.x[last - 1].data());
  terminal.noalias() +=
      B * Eigen::Map<const Eigen::Matrix<double, 4, 1>>(solution.u[last - 1].data());
  const double offset = t0_ - previous_t0_;
  for (Eigen::VectorXd& x : solution.x) x(kAxisT) -= offset;
}

double ContouringProblem::maxTubeSlack(const OcpQpSolution& solution) const {
  if (!settings_.tube_constraints || !settings_.soft_tube) return 0.0;
  double worst = 0.0;
  for (int k = 1; k <= settings_.horizon; ++k) {
    for (int row = 0; row < tube_rows_; ++row) {
      worst = std::max({worst, solution.sl[k](row), solution.su[k](row)});
    }
  }
  return worst;
}

int ContouringProblem::bindingTubeStages(const OcpQpSolution& solution, double tolerance) const {
  const int rows = tubeRowsOf(settings_, tube_rows_);
  const int soft_rows = settings_.soft_tube ? rows : 0;
  int stages = 0;
  for (int k = 1; k <= settings_.horizon; ++k) {
    bool binding = false;
    // Tube rows act on the positions only and come first in the stage; unused rows (upper
    // bound +inf) never bind.
    for (int row = 0; row < rows && !binding; ++row) {
      if (qp_.ug[k](row) == kInfinity) continue;
      double value = 0.0;
      for (int i = 0; i < 3; ++i)
        value += qp_.C[k](row, kPositionIndex[i]) * solution.x[k](kPositionIndex[i]);
      binding = value >= qp_.ug[k](row) - tolerance;
    }
    for (int row = 0; row < soft_rows && !binding; ++row) {
      binding = solution.su[k](row) > tolerance || solution.sl[k](row) > tolerance;
    }
    stages += binding ? 1 : 0;
  }
  return stages;
}

}  // namespace cmpcc
