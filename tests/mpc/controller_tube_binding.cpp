// StepReport::binding_tube_stages: the stages whose tube is active at the solution, checked
// against a recount from the plan and the tubes the step used.

#include <gtest/gtest.h>

#include "cmpcc/mpc/controller.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"

namespace cmpcc {
namespace {

// The controller's rule, from the outside: stage k = 1..N binds when its planned position is
// within 1e-4 m of a tube row's bound, or beyond it (a slack in use).
int recount(const CmpccController& controller) {
  const TrajectoryPlan& plan = controller.plan();
  int stages = 0;
  for (int k = 1; k <= plan.horizon(); ++k) {
    const PolygonTube& tube = controller.tube(k);
    if (!tube.hasRows()) continue;
    const MpcState& state = plan.state(k);
    const Eigen::Vector3d position(state(kAxisX), state(kAxisY), state(kAxisZ));
    const double worst = (tube.C * position - tube.b).maxCoeff();
    if (worst >= -1e-4) ++stages;
  }
  return stages;
}

// The count is about the rows the QP has; with no tube margin those are the tube's own rows, so
// the recount above can check them against the tubes.
ControllerSettings withoutMargin() {
  ControllerSettings settings;
  settings.mpc.tube_margin = 0.0;
  return settings;
}

struct Loop {
  Loop()
      : reference(scenario::figureEightReference()),
        corridor(scenario::figureEightCorridor()),
        controller(reference, corridor, withoutMargin()),
        estimate{reference.position(0.0), Eigen::Vector3d::Zero()} {}

  const StepReport& step(const StateEstimate& at) {
    const TrajectoryPlan& plan = controller.step(time, at);
    time += controller.settings().mpc.dt;
    const PlanSample next = plan.sample(time);
    estimate = {next.position, next.velocity};
    return controller.lastStep();
  }

  Trajectory reference;
  Corridor corridor;
  CmpccController controller;
  StateEstimate estimate;
  double time = 0.0;
};

TEST(ControllerTubeBinding, FollowingTheReferenceInAWideCorridorNothingBinds) {
  Loop loop;
  for (int i = 0; i < 40; ++i) {
    const StepReport& report = loop.step(loop.estimate);
    ASSERT_EQ(report.source, PlanSource::solved) << "step " << i;
    EXPECT_EQ(report.binding_tube_stages, recount(loop.controller)) << "step " << i;
    EXPECT_EQ(report.binding_tube_stages, 0) << "step " << i;
  }
}

TEST(ControllerTubeBinding, ThrownOutOfTheCorridorTheTubeBindsAndTheCountMatches) {
  Loop loop;
  for (int i = 0; i < 10; ++i) loop.step(loop.estimate);
  const int horizon = loop.controller.settings().mpc.horizon;
  // 1 m up from boxes 0.35 m half-height: the first stages are outside (slack), later ones
  // come back to the wall; the count must be what the plan and the tubes say.
  StateEstimate thrown = loop.estimate;
  thrown.position += Eigen::Vector3d(0.0, 0.0, 1.0);
  const StepReport& report = loop.step(thrown);
  ASSERT_EQ(report.source, PlanSource::solved) << toString(report.solver.status);
  EXPECT_GT(report.max_tube_slack, 0.3);
  EXPECT_EQ(report.binding_tube_stages, recount(loop.controller));
  EXPECT_GE(report.binding_tube_stages, 1);
  EXPECT_LE(report.binding_tube_stages, horizon);

  // Let it fly back: as the plan returns inside, the count keeps matching the recount and
  // drops to 0 again.
  int last = report.binding_tube_stages;
  for (int i = 0; i < 150; ++i) {
    const StepReport& next = loop.step(loop.estimate);
    if (next.source != PlanSource::solved) continue;
    EXPECT_EQ(next.binding_tube_stages, recount(loop.controller)) << "step " << i;
    last = next.binding_tube_stages;
  }
  EXPECT_EQ(last, 0);
}

}  // namespace
}  // namespace cmpcc
