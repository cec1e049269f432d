// The corrector's safeguard (docs/solver.md, "Algorithm", step 6): after a blocked affine step, a
// corrector whose step would raise mu is replaced by the centring step. Without it the first QPs
// of the planner-made `room` track at long horizons stall in a two-cycle of mu (between 3e-4 and
// 6e-4): 67 iterations from cold at N = 80, 60 at N = 160, so the controller's cap of 25 is hit
// and it falls back on its first four steps.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cmpcc/mpc/controller.hpp"
#include "cmpcc/qp/ipm_solver.hpp"
#include "cmpcc/qp/standard_form.hpp"
#include "cmpcc/run/flight_request.hpp"
#include "qp/qp_test_utils.hpp"
#include "support/alglib_oracle.hpp"

namespace cmpcc {
namespace {

struct FirstStep {
  StepReport report;
  OcpQp qp;
  ControllerSettings settings;
};

/// The controller of a `room` flight at horizon N, one step at rest at the track's start.
FirstStep firstRoomStep(int horizon) {
  run::FlightRequest request;
  request.scenario = "room";
  run::addSetting(request.controller, {"mpc.horizon", {static_cast<double>(horizon)}});
  const run::PreparedFlight prepared = run::prepareFlight(request);
  const Trajectory& reference = prepared.scenario.reference;
  CmpccController controller(reference, prepared.scenario.corridor, prepared.settings.cmpcc);
  StateEstimate estimate;
  estimate.position = reference.position(reference.startTime());
  controller.step(reference.startTime(), estimate);
  return {controller.lastStep(), controller.lastQp(), prepared.settings.cmpcc};
}

TEST(IpmCorrectorSafeguard, TheFirstRoomStepsAtLongHorizonsAreSolved) {
  for (int horizon : {80, 160}) {
    const FirstStep first = firstRoomStep(horizon);
    const std::string label = "N = " + std::to_string(horizon);
    EXPECT_EQ(first.report.source, PlanSource::solved) << label;
    EXPECT_EQ(first.report.solver.status, IpmStatus::solved)
        << label << ": " << toString(first.report.solver.status);
    EXPECT_LE(first.report.solver.iterations, first.settings.solver.max_iterations) << label;
  }
}

/// The same QPs from cold with room to spare: measured 18 (N = 80) and 21 (N = 160) iterations
/// with the safeguard, 67 and 60 without; 25 is the controller's cap.
TEST(IpmCorrectorSafeguard, ColdSolvesOfTheFirstRoomQpsTakeAtMost25Iterations) {
  for (int horizon : {80, 160}) {
    const FirstStep first = firstRoomStep(horizon);
    const std::string label = "N = " + std::to_string(horizon);
    IpmSettings settings = first.settings.solver;
    settings.warm_start = false;
    settings.max_iterations = 100;
    IpmSolver solver(first.qp.dims, settings);
    OcpQpSolution solution(first.qp.dims);
    const IpmInfo info = solver.solve(first.qp, solution);
    ASSERT_EQ(info.status, IpmStatus::solved) << label << ": " << toString(info.status);
    EXPECT_LE(info.iterations, 25) << label;
  }
}

/// The centring steps do not cost accuracy: at the robust preset's tolerances (1e-8) the N = 80
/// QP meets the KKT conditions and ALGLIB's objective (1e-6 relative, as the controller's
/// cross-check of tests/mpc) with the safeguard taking part.
TEST(IpmCorrectorSafeguard, TheSolutionAgreesWithAlglib) {
  const FirstStep first = firstRoomStep(80);
  IpmSolver solver(first.qp.dims, IpmSettings::robust());
  OcpQpSolution solution(first.qp.dims);
  const IpmInfo info = solver.solve(first.qp, solution);
  ASSERT_EQ(info.status, IpmStatus::solved) << toString(info.status);
  // The solver's 1e-8 scaled by (1 + data norm), data norms here below 1e3 (the slack weight).
  EXPECT_LT(test::checkKkt(first.qp, solution).worst(), 1e-5);
  const StandardFormQp standard = toStandardForm(first.qp);
  const test::alglib_oracle::AlglibResult reference =
      test::alglib_oracle::solveWithAlglib(standard, 1e-10);
  ASSERT_TRUE(reference.solved);
  EXPECT_NEAR(standard.objective(stackSolution(first.qp, solution)), reference.objective,
              1e-6 * (1.0 + std::abs(reference.objective)));
}

}  // namespace
}  // namespace cmpcc
