#pragma once
/// @file
/// Where one controller step's time goes (`cmpcc bench --profile`): plain wall-clock durations
/// of the step's stages, filled only while a profile is attached to the controller
/// (CmpccController::setProfile). One clock read per stage, no allocation, and no
/// effect on the results (the stages run exactly as without it).

#include <chrono>

namespace cmpcc {

/// Wall time (us) of the stages of the latest step; a stage that ran twice (the
/// re-initialisation after repeated failures) is summed.
struct StepProfile {
  double projection_us =
      0.0;  ///< from the step's start: estimate checks, projection, linearisation
  double local_corridor_us = 0.0;  ///< local corridor modes: the seed and the cutter's update
  double tubes_us = 0.0;           ///< tube slicing of the stages 1..N
  double qp_build_us = 0.0;        ///< the QP's data (ContouringProblem::update)
  double solve_us = 0.0;           ///< the solve, with a cold retry (and the warm-start shift)
};

/// The controller's side of a StepProfile: start() at the step's start, lap(field) at the end of
/// each stage adds the time since the previous mark to `field`. Does nothing unless attached.
class StepProfiler {
 public:
  void attach(StepProfile* profile) { profile_ = profile; }
  void start() {
    if (profile_ == nullptr) return;
    *profile_ = StepProfile{};
    mark_ = Clock::now();
  }
  void lap(double StepProfile::*field) {
    if (profile_ == nullptr) return;
    const Clock::time_point now = Clock::now();
    profile_->*field += std::chrono::duration<double, std::micro>(now - mark_).count();
    mark_ = now;
  }

 private:
  using Clock = std::chrono::steady_clock;
  StepProfile* profile_ = nullptr;
  Clock::time_point mark_{};
};

}  // namespace cmpcc
