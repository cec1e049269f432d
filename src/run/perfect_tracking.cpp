#include "cmpcc/run/perfect_tracking.hpp"

#include "cmpcc/sim/thread_cpu_clock.hpp"

namespace cmpcc::run {

ControllerStatistics perfectTrackingLoop(const Trajectory& reference, const Corridor& corridor,
                                         const ControllerSettings& settings, int steps,
                                         const StepObserver& observer, StepProfile* profile) {
  CmpccController controller(reference, corridor, settings);
  controller.setProfile(profile);
  const double dt = settings.mpc.dt;
  StateEstimate estimate{reference.position(reference.startTime()), Eigen::Vector3d::Zero()};
  for (int step = 0; step < steps; ++step) {
    const double time = step * dt;
    const double cpu_start = sim::threadCpuTimeUs();
    const TrajectoryPlan& plan = controller.step(time, estimate);
    const double step_cpu_us = sim::threadCpuTimeUs() - cpu_start;
    if (observer) observer(step, controller, step_cpu_us);
    const PlanSample next = plan.sample(time + dt);
    estimate = {next.position, next.velocity};
  }
  return controller.statistics();
}

}  // namespace cmpcc::run
