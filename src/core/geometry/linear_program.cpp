#include "cmpcc/geometry/linear_program.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cmpcc {

const char* toString(LpStatus status) {
  switch (status) {
    case LpStatus::optimal:
      return "optimal";
    case LpStatus::unbounded:
      return "unbounded";
    case LpStatus::infeasible:
      return "infeasible";
    case LpStatus::iteration_limit:
      return "iteration limit";
  }
  return "unknown";
}

namespace {

// Dense tableau of the dual problem min b.y s.t. A^T y = c, y >= 0, one row per primal variable.
// Columns 0..m-1 are the dual variables y (one per primal constraint), m..m+n-1 the artificials.
class DualTableau {
 public:
  DualTableau(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& c)
      : m_(A.rows()), n_(A.cols()), table_(A.cols(), A.rows() + A.cols()), rhs_(A.cols()) {
    table_.setZero();
    for (Eigen::Index r = 0; r < n_; ++r) {
      // Flip rows so that the right-hand side is non-negative: the artificials then start feasible.
      const double sign = c(r) < 0.0 ? -1.0 : 1.0;
      table_.row(r).head(m_) = sign * A.col(r).transpose();
      table_(r, m_ + r) = 1.0;
      rhs_(r) = sign * c(r);
      basis_.push_back(m_ + r);
    }
    live_.assign(static_cast<std::size_t>(n_), true);
    phase1_cost_ = Eigen::VectorXd::Zero(m_ + n_);
    phase1_cost_.tail(n_).setOnes();
    phase2_cost_ = Eigen::VectorXd::Zero(m_ + n_);
    phase2_cost_.head(m_) = b;
    scale_ = 1.0 + b.cwiseAbs().maxCoeff() + c.cwiseAbs().maxCoeff();
  }

  enum class Outcome { optimal, unbounded, iteration_limit };

  // Minimises cost . (y, artificials); columns >= `enter_limit` may not enter the basis.
  Outcome minimize(const Eigen::VectorXd& cost, Eigen::Index enter_limit) {
    const Eigen::Index max_iterations = 50 * (m_ + n_) + 100;
    const double reduced_tolerance = 1e-11 * scale_;
    for (Eigen::Index iteration = 0; iteration < max_iterations; ++iteration) {
      // Bland's rule: the lowest-index column with a negative reduced cost enters.
      Eigen::Index entering = -1;
      for (Eigen::Index j = 0; j < enter_limit; ++j) {
        if (isBasic(j)) continue;
        double reduced = cost(j);
        for (Eigen::Index r = 0; r < n_; ++r) {
          if (live_[r]) reduced -= cost(basis_[r]) * table_(r, j);
        }
        if (reduced < -reduced_tolerance) {
          entering = j;
          break;
        }
      }
      if (entering < 0) return Outcome::optimal;
      // Ratio test; ties go to the lowest basis index (Bland).
      Eigen::Index leaving = -1;
      double best_ratio = 0.0;
      for (Eigen::Index r = 0; r < n_; ++r) {
        if (!live_[r] || table_(r, entering) <= kPivotTolerance) continue;
        const double ratio = rhs_(r) / table_(r, entering);
        if (leaving < 0 || ratio < best_ratio - 1e-14 ||
            (ratio <= best_ratio + 1e-14 && basis_[r] < basis_[leaving])) {
          leaving = r;
          best_ratio = ratio;
        }
      }
      if (leaving < 0) return Outcome::unbounded;
      pivot(leaving, entering);
    }
    return Outcome::iteration_limit;
  }

  double artificialSum() const {
    double sum = 0.0;
    for (Eigen::Index r = 0; r < n_; ++r) {
      if (live_[r] && basis_[r] >= m_) sum += rhs_(r);
    }
    return sum;
  }

  // After phase 1: pivot zero-level artificials out; a row with no usable real entry is a linear
  // combination of the others (A is rank-deficient) and is retired.
  void driveOutArtificials() {
    for (Eigen::Index r = 0; r < n_; ++r) {
      if (!live_[r] || basis_[r] < m_) continue;
      Eigen::Index best = -1;
      for (Eigen::Index j = 0; j < m_; ++j) {
        if (isBasic(j)) continue;
        if (std::abs(table_(r, j)) > 1e-9 &&
            (best < 0 || std::abs(table_(r, j)) > std::abs(table_(r, best)))) {
          best = j;
        }
      }
      if (best < 0) {
        live_[r] = false;
      } else {
        pivot(r, best);
      }
    }
  }

  const Eigen::VectorXd& phase1Cost() const { return phase1_cost_; }
  const Eigen::VectorXd& phase2Cost() const { return phase2_cost_; }
  Eigen::Index constraintCount() const { return m_; }
  Eigen::Index columnCount() const { return m_ + n_; }

  // Basic dual variables of the live rows: the tight primal constraints.
  std::vector<Eigen::Index> activeRows() const {
    std::vector<Eigen::Index> rows;
    for (Eigen::Index r = 0; r < n_; ++r) {
      if (live_[r] && basis_[r] < m_) rows.push_back(basis_[r]);
    }
    std::sort(rows.begin(), rows.end());
    return rows;
  }

 private:
  static constexpr double kPivotTolerance = 1e-11;

  bool isBasic(Eigen::Index column) const {
    for (Eigen::Index r = 0; r < n_; ++r) {
      if (live_[r] && basis_[r] == column) return true;
    }
    return false;
  }

  void pivot(Eigen::Index row, Eigen::Index column) {
    const double element = table_(row, column);
    table_.row(row) /= element;
    rhs_(row) /= element;
    for (Eigen::Index r = 0; r < n_; ++r) {
      if (r == row) continue;
      const double factor = table_(r, column);
      if (factor == 0.0) continue;
      table_.row(r) -= factor * table_.row(row);
      rhs_(r) -= factor * rhs_(row);
      // Keep tiny negative round-off from making the basis look infeasible.
      if (rhs_(r) < 0.0 && rhs_(r) > -1e-13 * scale_) rhs_(r) = 0.0;
    }
    basis_[row] = column;
  }

  Eigen::Index m_;
  Eigen::Index n_;
  Eigen::MatrixXd table_;
  Eigen::VectorXd rhs_;
  std::vector<Eigen::Index> basis_;
  std::vector<bool> live_;
  Eigen::VectorXd phase1_cost_;
  Eigen::VectorXd phase2_cost_;
  double scale_;
};

// Feasibility of A x <= b: max s s.t. A x + s <= b, s <= 1 always has an optimum.
bool isFeasible(const Eigen::MatrixXd& A, const Eigen::VectorXd& b);

LpResult solve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& c,
               bool check_feasibility) {
  LpResult result;
  result.x = Eigen::VectorXd::Zero(A.cols());
  if (A.rows() == 0) {
    result.status = c.isZero(0.0) ? LpStatus::optimal : LpStatus::unbounded;
    return result;
  }
  DualTableau tableau(A, b, c);
  const auto phase1 = tableau.minimize(tableau.phase1Cost(), tableau.columnCount());
  if (phase1 == DualTableau::Outcome::iteration_limit) {
    result.status = LpStatus::iteration_limit;
    return result;
  }
  const double scale = 1.0 + c.cwiseAbs().maxCoeff();
  if (tableau.artificialSum() > 1e-9 * scale) {
    // The dual is infeasible: the primal is unbounded or infeasible.
    result.status =
        (!check_feasibility || isFeasible(A, b)) ? LpStatus::unbounded : LpStatus::infeasible;
    return result;
  }
  tableau.driveOutArtificials();
  const auto phase2 = tableau.minimize(tableau.phase2Cost(), tableau.constraintCount());
  if (phase2 == DualTableau::Outcome::iteration_limit) {
    result.status = LpStatus::iteration_limit;
    return result;
  }
  if (phase2 == DualTableau::Outcome::unbounded) {
    result.status = LpStatus::infeasible;  // dual unbounded
    return result;
  }
  result.active = tableau.activeRows();
  Eigen::MatrixXd tight(static_cast<Eigen::Index>(result.active.size()), A.cols());
  Eigen::VectorXd tight_rhs(tight.rows());
  for (Eigen::Index k = 0; k < tight.rows(); ++k) {
    tight.row(k) = A.row(result.active[static_cast<std::size_t>(k)]);
    tight_rhs(k) = b(result.active[static_cast<std::size_t>(k)]);
  }
  // The simplex multipliers of the dual are the primal solution: they make the basic rows tight.
  // A rank-deficient A leaves directions that change no constraint; QR picks one solution.
  result.x = tight.rows() > 0 ? Eigen::VectorXd(tight.colPivHouseholderQr().solve(tight_rhs))
                              : Eigen::VectorXd(Eigen::VectorXd::Zero(A.cols()));
  result.value = c.dot(result.x);
  result.status = LpStatus::optimal;
  return result;
}

bool isFeasible(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  Eigen::MatrixXd lifted = Eigen::MatrixXd::Zero(A.rows() + 1, A.cols() + 1);
  lifted.topLeftCorner(A.rows(), A.cols()) = A;
  lifted.col(A.cols()).head(A.rows()).setOnes();
  lifted(A.rows(), A.cols()) = 1.0;
  Eigen::VectorXd lifted_b(A.rows() + 1);
  lifted_b << b, 1.0;
  Eigen::VectorXd objective = Eigen::VectorXd::Zero(A.cols() + 1);
  objective(A.cols()) = 1.0;
  const LpResult slack = solve(lifted, lifted_b, objective, false);
  return slack.status == LpStatus::optimal &&
         slack.value >= -1e-9 * (1.0 + b.cwiseAbs().maxCoeff());
}

}  // namespace

LpResult maximizeLinear(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                        const Eigen::VectorXd& c) {
  if (A.rows() != b.size() || A.cols() != c.size()) {
    throw std::invalid_argument("maximizeLinear: A is " + std::to_string(A.rows()) + "x" +
                                std::to_string(A.cols()) + " but b has " +
                                std::to_string(b.size()) + " and c " + std::to_string(c.size()) +
                                " entries");
  }
  if (!A.allFinite() || !b.allFinite() || !c.allFinite()) {
    throw std::invalid_argument("maximizeLinear: non-finite data");
  }
  if (A.cols() == 0) {
    throw std::invalid_argument("maximizeLinear: no variables");
  }
  return solve(A, b, c, true);
}

}  // namespace cmpcc
