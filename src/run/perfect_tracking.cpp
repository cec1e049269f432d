#include "cmpcc/run/perfect_tracking.hpp"

namespace cmpcc::run {

ControllerStatistics perfectTrackingLoop(const Trajectory& reference, const Corridor& corridor,
                                         const ControllerSettings& settings, int steps,
                                         const StepObserver& observer) {
  CmpccController controller(reference, corridor, settings);
  const double dt = settings.mpc.dt;
  StateEstimate estimate{reference.position(reference.startTime()), Eigen::Vector3d::Zero()};
  for (int step = 0; step < steps; ++step) {
    const double time = step * dt;
    const TrajectoryPlan& plan = controller.step(time, estimate);
    if (observer) observer(step, controller);
    const PlanSample next = plan.sample(time + dt);
    estimate = {next.position, next.velocity};
  }
  return controller.statistics();
}

}  // namespace cmpcc::run
