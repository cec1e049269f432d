// The pieces of the closed-loop flight (sim::runFlight): the fault injector, the recorder, the two
// controllers behind FlightController, the end rule, and the loop's per-tick path without heap
// allocation.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/sim/cmpcc_flight_controller.hpp"
#include "cmpcc/sim/fault_injector.hpp"
#include "cmpcc/sim/flight_end.hpp"
#include "cmpcc/sim/flight_recorder.hpp"
#include "cmpcc/sim/flight_run.hpp"
#include "cmpcc/sim/tracking_flight_controller.hpp"
#include "support/allocation_counter.hpp"
#include "support/planner_tracks.hpp"

namespace cmpcc::sim {
namespace {

constexpr double kSimDt = 1e-3;
constexpr long kPlannerSteps = 50;  // simulator steps per planner step (mpc.dt 50 ms)
constexpr double kPlannerPeriod = kPlannerSteps * kSimDt;

OdometrySample sampleAt(long step) {
  OdometrySample sample;
  sample.stamp = step * kSimDt;
  sample.position = Eigen::Vector3d(1.0, 2.0, 3.0) * static_cast<double>(step);
  sample.velocity = Eigen::Vector3d(-1.0, 0.5, 0.25) * static_cast<double>(step);
  sample.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(1e-3 * step, Eigen::Vector3d::UnitZ()));
  sample.angular_velocity = Eigen::Vector3d(0.0, 0.0, 1e-2 * step);
  return sample;
}

bool sameValues(const OdometrySample& a, const OdometrySample& b) {
  return a.position == b.position && a.velocity == b.velocity &&
         a.attitude.coeffs() == b.attitude.coeffs() && a.angular_velocity == b.angular_velocity;
}

bool allValues(const OdometrySample& sample, double value) {
  auto all = [value](const auto& vector) {
    for (int i = 0; i < vector.size(); ++i) {
      const double x = vector[i];
      if (std::isnan(value) ? !std::isnan(x) : x != value) return false;
    }
    return true;
  };
  return all(sample.position) && all(sample.velocity) && all(sample.attitude.coeffs()) &&
         all(sample.angular_velocity);
}

// Random windows, one of each kind after another, with starts and ends between planner steps
// (a tenth to nine tenths of a period after one), so that which steps they hit is known in whole
// steps without the flight clock's rounding: step k is hit when first <= k <= last. A duration of
// 0 hits exactly one step.
struct Window {
  OdometryFault fault;
  long first = 0;
  long last = 0;
};

std::vector<Window> randomWindows(std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_int_distribution<int> gap(1, 4);
  std::uniform_int_distribution<int> length(0, 5);
  std::uniform_real_distribution<double> fraction(0.1, 0.9);
  std::vector<Window> windows;
  long step = 1;
  for (const OdometryFaultKind kind : {OdometryFaultKind::nan, OdometryFaultKind::inf,
                                       OdometryFaultKind::dropout, OdometryFaultKind::frozen}) {
    Window window;
    window.fault.kind = kind;
    step += gap(random);
    window.fault.start_time = (step - 1 + fraction(random)) * kPlannerPeriod;
    window.first = step;
    const int steps = length(random);
    window.last = step + std::max(steps - 1, 0);
    window.fault.duration =
        steps == 0 ? 0.0
                   : (window.last + fraction(random)) * kPlannerPeriod - window.fault.start_time;
    step = window.last + 1;
    windows.push_back(window);
  }
  return windows;
}

TEST(FaultInjector, EachKindActsInItsWindowOnly) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const std::vector<Window> windows = randomWindows(seed);
    FlightFaults faults;
    for (const Window& window : windows) faults.odometry.push_back(window.fault);
    FaultInjector injector(faults, kPlannerPeriod, sampleAt(0));
    OdometrySample received = sampleAt(0);
    long faulted = 0;
    for (long k = 0; k <= windows.back().last + 3; ++k) {
      const long step = k * kPlannerSteps;
      const OdometrySample newest = sampleAt(step);
      const OdometrySample sample = injector.plannerOdometry(step * kSimDt, newest);
      const Window* hit = nullptr;
      for (const Window& window : windows) {
        if (k >= window.first && k <= window.last) hit = &window;
      }
      if (hit == nullptr) {
        EXPECT_TRUE(sameValues(sample, newest)) << "step " << k;
        EXPECT_EQ(sample.stamp, newest.stamp);
      } else {
        ++faulted;
        switch (hit->fault.kind) {
          case OdometryFaultKind::nan:
            EXPECT_TRUE(allValues(sample, std::numeric_limits<double>::quiet_NaN())) << k;
            EXPECT_EQ(sample.stamp, newest.stamp);
            break;
          case OdometryFaultKind::inf:
            EXPECT_TRUE(allValues(sample, std::numeric_limits<double>::infinity())) << k;
            EXPECT_EQ(sample.stamp, newest.stamp);
            break;
          case OdometryFaultKind::dropout:
            // Nothing arrives: the planner's newest stays what it received before, stamp and all.
            EXPECT_TRUE(sameValues(sample, received)) << k;
            EXPECT_EQ(sample.stamp, received.stamp);
            break;
          case OdometryFaultKind::frozen:
            // A stuck estimator: the old values under the new stamp.
            EXPECT_TRUE(sameValues(sample, received)) << k;
            EXPECT_EQ(sample.stamp, newest.stamp);
            break;
        }
      }
      received = sample;
    }
    EXPECT_EQ(injector.faultedOdometrySteps(), faulted);
  }
}

TEST(FaultInjector, EachSwapOnceInTheOrderGiven) {
  FlightFaults faults;
  faults.corridor_swaps.resize(3);
  faults.corridor_swaps[0].time = 0.5;
  faults.corridor_swaps[1].time = 0.3;
  faults.corridor_swaps[2].time = 0.3;
  faults.reference_swaps.push_back({0.0, scenario::builtinScenario("figure-eight-calm").reference});
  FaultInjector injector(faults, kPlannerPeriod, OdometrySample());
  EXPECT_EQ(injector.corridorSwapDue(0.299), nullptr);
  EXPECT_EQ(injector.corridorSwapDue(0.3), &faults.corridor_swaps[1]);
  EXPECT_EQ(injector.corridorSwapDue(0.3), &faults.corridor_swaps[2]);
  EXPECT_EQ(injector.corridorSwapDue(0.4), nullptr);
  EXPECT_EQ(injector.corridorSwapDue(7.0), &faults.corridor_swaps[0]);
  EXPECT_EQ(injector.corridorSwapDue(7.0), nullptr);
  EXPECT_EQ(injector.referenceSwapDue(0.0), &faults.reference_swaps[0]);
  EXPECT_EQ(injector.referenceSwapDue(1.0), nullptr);
  // Several due at once come in the order of the list, not of their times.
  FaultInjector late(faults, kPlannerPeriod, OdometrySample());
  EXPECT_EQ(late.corridorSwapDue(1.0), &faults.corridor_swaps[0]);
  EXPECT_EQ(late.corridorSwapDue(1.0), &faults.corridor_swaps[1]);
  EXPECT_EQ(late.corridorSwapDue(1.0), &faults.corridor_swaps[2]);
  EXPECT_EQ(late.corridorSwapDue(1.0), nullptr);
}

// A controller whose plans are numbered: snapshot i holds one position (i, 0, 0).
class NumberedPlans final : public FlightController {
 public:
  bool hasPlanner() const override { return true; }
  bool plannerBusy() const override { return false; }
  PlannerTiming plan(double time, const OdometrySample&, double) override {
    ++plans_;
    PlannerTiming timing;
    timing.time = time;
    timing.iterations = plans_;
    return timing;
  }
  void releasePlan(double) override {}
  bool takesOdometrySamples() const override { return false; }
  void observe(double, const OdometrySample&) override {}
  FlightCommand command(double, const PositionCommand& held) const override { return {held}; }
  void annotateTick(FlightTick& tick) const override {
    tick.polyhedron = 7;
    tick.solve_status = 3;
  }
  void snapshotPlan(PlanSnapshot& snapshot) const override {
    snapshot.positions.emplace_back(plans_, 0.0, 0.0);
  }
  double progressOrigin() const override { return 0.0; }
  void replaceCorridor(const Corridor&) override {}
  void replaceReference(const Trajectory&) override {}
  bool needsScans() const override { return false; }
  void receiveScan(RangeScan&) override {}
  ControllerStatistics statistics() const override { return {}; }

 private:
  int plans_ = 0;
};

TEST(FlightRecorder, KeepsEveryNthPlanCountingOnlyStepsThatRan) {
  const scenario::Scenario calm = scenario::builtinScenario("figure-eight-calm");
  for (const int every : {0, 1, 3, 4}) {
    SCOPED_TRACE("plan_snapshot_every " + std::to_string(every));
    FlightSettings settings;
    settings.plan_snapshot_every = every;
    FlightRecorder recorder(calm.reference, calm.corridor, settings, calm.reference.duration(), 0,
                            0);
    NumberedPlans controller;
    constexpr int kSteps = 13;
    for (int i = 0; i < kSteps; ++i) {
      // Every third planner step falls due while the planner is busy: it is skipped, not counted.
      if (i % 3 == 2) recorder.skippedPlannerStep();
      recorder.plannerStep(controller.plan(0.05 * i, OdometrySample(), 0.0), controller);
    }
    const FlightLog log = recorder.finish(controller, 0);
    EXPECT_EQ(log.timings.size(), static_cast<std::size_t>(kSteps));
    EXPECT_EQ(log.skipped_planner_steps, 4);
    const std::size_t expected = every == 0 ? 0 : (kSteps - 1) / every + 1;
    ASSERT_EQ(log.plans.size(), expected);
    for (std::size_t j = 0; j < log.plans.size(); ++j) {
      const int ran = static_cast<int>(j) * every;  // the plan of the (ran + 1)-th step that ran
      EXPECT_DOUBLE_EQ(log.plans[j].time, 0.05 * ran);
      ASSERT_EQ(log.plans[j].positions.size(), 1u);
      EXPECT_EQ(log.plans[j].positions[0].x(), ran + 1);
    }
  }
}

TEST(FlightRecorder, TicksMeasureTheFlownReferenceAndCorridorAndTheControllerHasTheLastWord) {
  for (std::size_t index = 0; index < 4; ++index) {
    const test::PlannerTrack& track = test::plannerTrack(index);
    SCOPED_TRACE(track.name());
    FlightSettings settings;
    const double t = track.reference.startTime() + 0.4 * track.reference.duration();
    QuadrotorState state;
    state.position = track.reference.position(t);
    const Simulator simulator(settings.simulator, state);
    FlightRecorder recorder(track.reference, track.corridor, settings, 1.0, 4, 0);
    FlightCommand command;
    command.setpoint.position = Eigen::Vector3d(1.0, 2.0, 3.0);
    command.reference_time = 4.5;
    command.progress_rate = 0.75;
    const TrackingFlightController baseline(track.reference);
    const FlightTick& tick = recorder.recordTick(0.01, simulator, command, baseline);
    EXPECT_EQ(tick.time, 0.01);
    EXPECT_EQ(tick.position, state.position);
    EXPECT_EQ(tick.command_position, command.setpoint.position);
    EXPECT_EQ(tick.reference_time, 4.5);
    EXPECT_EQ(tick.progress_rate, 0.75);
    // On the path: no contouring error (the projection's tolerance is far below a micrometre).
    EXPECT_LT(tick.tracking_error, 1e-6);
    int polyhedron = -1;
    const double clearance = corridorClearance(track.corridor, state.position, polyhedron);
    EXPECT_EQ(tick.clearance, clearance);
    EXPECT_GT(tick.clearance, 0.0);
    EXPECT_EQ(tick.polyhedron, polyhedron);
    EXPECT_EQ(tick.solve_status, -1);
    EXPECT_EQ(tick.obstacle_distance, std::numeric_limits<double>::infinity());
    // A planning controller's polyhedron replaces the clearance's.
    const NumberedPlans planner;
    EXPECT_EQ(recorder.recordTick(0.02, simulator, command, planner).polyhedron, 7);
    // After a corridor swap the clearance is measured to the new corridor: a box far away.
    Polyhedron::Normals normals(6, 3);
    normals << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
    Eigen::VectorXd offsets(6);
    offsets << 1001.0, -999.0, 1.0, 1.0, 1.0, 1.0;  // x in [999, 1001], |y|, |z| <= 1
    const Corridor far({Polyhedron(normals, offsets)});
    recorder.replaceCorridor(far);
    EXPECT_LT(recorder.recordTick(0.03, simulator, command, baseline).clearance, -900.0);
    recorder.markEnd(0.03);
    const FlightLog log = recorder.finish(baseline, 5);
    EXPECT_EQ(log.ticks.size(), 3u);
    EXPECT_TRUE(log.reached_end);
    EXPECT_FALSE(log.completed);  // reached, but outside the corridor at the last tick
    EXPECT_EQ(log.faulted_odometry_steps, 5);
  }
}

TEST(TrackingFlightController, CommandsTheReferenceOnItsClockAndRestsPastAnOpenEnd) {
  for (std::size_t index = 0; index < 4; ++index) {
    const test::PlannerTrack& track = test::plannerTrack(index);
    SCOPED_TRACE(track.name());
    const Trajectory& reference = track.reference;
    TrackingFlightController baseline(reference);
    EXPECT_FALSE(baseline.hasPlanner());
    EXPECT_FALSE(baseline.needsScans());
    EXPECT_EQ(baseline.progressOrigin(), reference.startTime());
    PositionCommand held;
    held.position = Eigen::Vector3d(9.0, 9.0, 9.0);
    held.yaw = 0.3;
    const double span = reference.duration();
    for (const double time : {0.0, 0.37 * span, span, 1.25 * span}) {
      const FlightCommand command = baseline.command(time, held);
      const double t = reference.startTime() + time;
      EXPECT_EQ(command.reference_time, t);
      EXPECT_EQ(command.progress_rate, 1.0);
      EXPECT_EQ(command.setpoint.yaw, 0.3);
      const TrajectorySample expected = reference.evaluate(reference.normalizeTime(t));
      EXPECT_EQ(command.setpoint.position, expected.position);
      if (!reference.isClosed() && t > reference.endTime()) {
        EXPECT_EQ(command.setpoint.position, reference.position(reference.endTime()));
        EXPECT_EQ(command.setpoint.velocity, Eigen::Vector3d::Zero());
        EXPECT_EQ(command.setpoint.acceleration, Eigen::Vector3d::Zero());
      } else {
        EXPECT_EQ(command.setpoint.velocity, expected.velocity);
        EXPECT_EQ(command.setpoint.acceleration, expected.acceleration);
      }
    }
    FlightTick tick;
    baseline.annotateTick(tick);
    EXPECT_EQ(tick.solve_status, -1);
    EXPECT_EQ(tick.failure, -1);
    EXPECT_EQ(tick.polyhedron, -1);
    // A swapped reference is flown from the swap on; progress still counts from the first start.
    const test::PlannerTrack& other = test::plannerTrack(index + 4);
    baseline.replaceReference(other.reference);
    const FlightCommand swapped = baseline.command(0.5, held);
    EXPECT_EQ(
        swapped.setpoint.position,
        other.reference.position(other.reference.normalizeTime(other.reference.startTime() + 0.5)));
    EXPECT_EQ(baseline.progressOrigin(), reference.startTime());
  }
}

TEST(TrackingFlightController, AFlightThroughTheInterfaceRunsNoPlanner) {
  const test::PlannerTrack& track = test::plannerTrack(3);
  FlightSettings settings;
  settings.controller = ControllerKind::tracking;
  settings.duration = 2.0;
  settings.faults.odometry.push_back({OdometryFaultKind::nan, 0.51, 0.5});
  const FlightLog log = runFlight(track.reference, track.corridor, settings);
  EXPECT_EQ(log.controller, ControllerKind::tracking);
  EXPECT_EQ(log.ticks.size(), 201u);
  EXPECT_TRUE(log.timings.empty());
  EXPECT_TRUE(log.plans.empty());
  EXPECT_EQ(log.faulted_odometry_steps, 0);  // the baseline reads no odometry
  EXPECT_EQ(log.statistics.steps, 0);
  const TrackingFlightController baseline(track.reference);
  for (const FlightTick& tick : log.ticks) {
    const FlightCommand command = baseline.command(tick.time, PositionCommand());
    EXPECT_EQ(tick.command_position, command.setpoint.position);
    EXPECT_EQ(tick.reference_time, command.reference_time);
    EXPECT_EQ(tick.solve_status, -1);
  }
}

TEST(CmpccFlightController, APlanIsFlownAfterItsLatencyExceptTheFirst) {
  const test::PlannerTrack& track = test::plannerTrack(3);
  FlightSettings settings;
  CmpccFlightController cmpcc(track.reference, track.corridor, settings);
  EXPECT_TRUE(cmpcc.hasPlanner());
  const QuadrotorState start = initialFlightState(track.reference, settings);
  OdometrySample odometry;
  odometry.position = start.position;
  odometry.velocity = start.velocity;
  PositionCommand held;
  held.position = Eigen::Vector3d(9.0, 9.0, 9.0);
  // Before any plan the vehicle holds what it holds.
  EXPECT_EQ(cmpcc.command(0.0, held).setpoint.position, held.position);
  const double latency = 0.03;
  cmpcc.plan(0.0, odometry, latency);
  const double origin = cmpcc.controller().lastStep().reference_time;
  EXPECT_TRUE(cmpcc.plannerBusy());
  cmpcc.releasePlan(0.0);  // the first plan at once: there is nothing else to fly
  EXPECT_FALSE(cmpcc.plannerBusy());
  EXPECT_NE(cmpcc.command(0.0, held).setpoint.position, held.position);
  const FlightCommand first = cmpcc.command(0.051, held);
  odometry.stamp = 0.05;
  odometry.position = first.setpoint.position;
  odometry.velocity = first.setpoint.velocity;
  cmpcc.plan(0.05, odometry, latency);
  for (const double time : {0.05, 0.06, 0.079}) {
    cmpcc.releasePlan(time);
    EXPECT_TRUE(cmpcc.plannerBusy()) << time;
    // Still the first plan: the command does not change when the second plan arrives.
    EXPECT_EQ(cmpcc.command(0.051, held).setpoint.position, first.setpoint.position) << time;
  }
  cmpcc.releasePlan(0.081);
  EXPECT_FALSE(cmpcc.plannerBusy());
  // Progress counts from where the first step found the vehicle on the reference.
  EXPECT_EQ(cmpcc.progressOrigin(), origin);
  FlightTick tick;
  cmpcc.annotateTick(tick);
  EXPECT_EQ(tick.solve_status, static_cast<int>(cmpcc.controller().lastStep().solver.status));
  EXPECT_EQ(tick.polyhedron, cmpcc.controller().lastStep().polyhedron);
}

TEST(FlightEnd, ProgressWithinANanosecondAndOnAnOpenReferenceTheEndPoint) {
  for (std::size_t index = 0; index < 4; ++index) {
    const test::PlannerTrack& track = test::plannerTrack(index);
    SCOPED_TRACE(track.name());
    const Trajectory& reference = track.reference;
    const double duration = reference.duration();
    const Eigen::Vector3d end = reference.position(reference.endTime());
    const Eigen::Vector3d start = reference.position(reference.startTime());
    EXPECT_TRUE(flightEndReached(reference, duration, duration, end));
    EXPECT_TRUE(flightEndReached(reference, duration - 0.9e-9, duration, end));
    EXPECT_FALSE(flightEndReached(reference, duration - 2e-9, duration, end));
    const Eigen::Vector3d side = Eigen::Vector3d::UnitZ();
    const bool near = flightEndReached(reference, duration, duration, end + 0.24 * side);
    const bool away = flightEndReached(reference, duration, duration, end + 0.26 * side);
    EXPECT_TRUE(near);
    // A closed lap ends wherever the vehicle is (its seam is its start); an open one at its end.
    EXPECT_EQ(away, reference.isClosed());
    if (!reference.isClosed()) {
      EXPECT_FALSE(flightEndReached(reference, 2.0 * duration, duration, start));
    }
  }
}

// The per-tick path allocates nothing: a flight twice as long makes exactly as many allocations
// (the set-up's and the log's, reserved up front), with no plan snapshots (those allocate).
long allocationsOfFlight(const test::PlannerTrack& track, ControllerKind kind, double duration) {
  FlightSettings settings;
  settings.controller = kind;
  settings.duration = duration;
  settings.plan_snapshot_every = 0;
  settings.faults.odometry.push_back({OdometryFaultKind::frozen, 0.31, 0.2});
  settings.faults.solve_latency = 0.02;
  const long before = test::allocationCount();
  const FlightLog log = runFlight(track.reference, track.corridor, settings);
  const long allocations = test::allocationCount() - before;
  EXPECT_EQ(log.ticks.size(), static_cast<std::size_t>(std::lround(100.0 * duration)) + 1);
  return allocations;
}

TEST(FlightLoop, NoAllocationPerTick) {
  for (std::size_t index = 0; index < 4; ++index) {
    const test::PlannerTrack& track = test::plannerTrack(index);
    SCOPED_TRACE(track.name());
    for (const ControllerKind kind : {ControllerKind::tracking, ControllerKind::cmpcc}) {
      SCOPED_TRACE(toString(kind));
      // The first flight of the process also initialises the function-local statics (the
      // settings tables): not counted.
      allocationsOfFlight(track, kind, 0.5);
      const long short_flight = allocationsOfFlight(track, kind, 1.5);
      const long long_flight = allocationsOfFlight(track, kind, 3.0);
      EXPECT_EQ(long_flight, short_flight);
    }
  }
}

}  // namespace
}  // namespace cmpcc::sim
