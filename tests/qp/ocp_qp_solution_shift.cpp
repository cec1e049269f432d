// OcpQpSolution::shift: stage k takes stage k+1 where the two have the same size, every other
// stage keeps its own value (so the last stage of a run of equal sizes repeats). The shift swaps
// storage down each run; these cases pin the values it must leave, entry by entry, for runs
// broken by a size change in the middle and at both ends.

#include <gtest/gtest.h>

#include <vector>

#include "cmpcc/qp/ocp_qp_dims.hpp"
#include "cmpcc/qp/ocp_qp_solution.hpp"

namespace {

using cmpcc::OcpQpDims;
using cmpcc::OcpQpSolution;

// Entry i of stage k of field f: distinct for every (field, stage, entry).
double tag(int field, int k, int i) { return 1000.0 * field + 10.0 * k + 0.01 * (i + 1); }

std::vector<std::vector<Eigen::VectorXd>*> fields(OcpQpSolution& s) {
  return {&s.x,      &s.u,      &s.pi, &s.lam_lbx, &s.lam_ubx, &s.lam_lbu, &s.lam_ubu,
          &s.lam_lg, &s.lam_ug, &s.sl, &s.su,      &s.nu_sl,   &s.nu_su};
}

// The rule, applied to a copy: stage k takes stage k+1 when the sizes agree.
std::vector<Eigen::VectorXd> expectedShift(const std::vector<Eigen::VectorXd>& before,
                                           std::size_t count) {
  std::vector<Eigen::VectorXd> after = before;
  for (std::size_t k = 0; k + 1 < count; ++k) {
    if (before[k].size() == before[k + 1].size()) after[k] = before[k + 1];
  }
  return after;
}

TEST(OcpQpSolutionShift, EachStageTakesItsSuccessorOnlyWhereTheSizesAgree) {
  // N = 7: no state box at stage 0, rows only from stage 2 on (sizes 0, 0, 3, 3, 5, 3, 3, 6),
  // soft slacks at stages 4 and 7 alone, inputs absent at N.
  OcpQpDims dims(7, 3, 2);
  const int rows[8] = {0, 0, 3, 3, 5, 3, 3, 6};
  const int soft[8] = {0, 0, 0, 0, 2, 0, 0, 2};
  for (int k = 0; k <= 7; ++k) {
    dims.nbx[k] = k == 0 ? 0 : 2;
    dims.nbu[k] = k < 7 ? 1 : 0;
    dims.ng[k] = rows[k];
    dims.ns[k] = soft[k];
  }
  OcpQpSolution solution(dims);
  const auto all = fields(solution);
  for (std::size_t f = 0; f < all.size(); ++f) {
    auto& field = *all[f];
    for (std::size_t k = 0; k < field.size(); ++k) {
      for (Eigen::Index i = 0; i < field[k].size(); ++i) {
        field[k](i) = tag(static_cast<int>(f), static_cast<int>(k), static_cast<int>(i));
      }
    }
  }
  std::vector<std::vector<Eigen::VectorXd>> expected;
  for (std::size_t f = 0; f < all.size(); ++f) {
    const auto& field = *all[f];
    // u[N] is empty and stays out of the shift: the last real input repeats.
    const std::size_t count = all[f] == &solution.u ? field.size() - 1 : field.size();
    expected.push_back(expectedShift(field, count));
  }

  solution.shift();

  for (std::size_t f = 0; f < all.size(); ++f) {
    const auto& field = *all[f];
    for (std::size_t k = 0; k < field.size(); ++k) {
      ASSERT_EQ(field[k].size(), expected[f][k].size()) << "field " << f << " stage " << k;
      for (Eigen::Index i = 0; i < field[k].size(); ++i) {
        EXPECT_EQ(field[k](i), expected[f][k](i))
            << "field " << f << " stage " << k << " entry " << i;
      }
    }
  }
  // Spot checks of the rule itself, independent of expectedShift: rows 3, 3 | 5 | 3, 3 | 6.
  EXPECT_EQ(solution.lam_ug[2](0), tag(8, 3, 0));  // takes stage 3
  EXPECT_EQ(solution.lam_ug[3](0), tag(8, 3, 0));  // stage 4 differs: keeps its own
  EXPECT_EQ(solution.lam_ug[4](0), tag(8, 4, 0));  // alone in its run
  EXPECT_EQ(solution.lam_ug[5](2), tag(8, 6, 2));
  EXPECT_EQ(solution.lam_ug[6](2), tag(8, 6, 2));
  EXPECT_EQ(solution.lam_ug[7](5), tag(8, 7, 5));
  EXPECT_EQ(solution.x[6](1), tag(0, 7, 1));  // the last state repeats
  EXPECT_EQ(solution.x[7](1), tag(0, 7, 1));
  EXPECT_EQ(solution.u[6](0), tag(1, 6, 0));  // the last real input repeats
  EXPECT_EQ(solution.lam_lbx[0].size(), 0);
  EXPECT_EQ(solution.lam_lbx[1](0), tag(3, 2, 0));
}

}  // namespace
