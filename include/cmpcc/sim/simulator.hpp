#pragma once
/// @file
/// The closed loop below a trajectory controller: position command -> SO(3) controller -> motors
/// -> rigid body under disturbances -> odometry.

#include <Eigen/Core>
#include <cstdint>

#include "cmpcc/sim/disturbance.hpp"
#include "cmpcc/sim/odometry.hpp"
#include "cmpcc/sim/position_command.hpp"
#include "cmpcc/sim/quadrotor.hpp"
#include "cmpcc/sim/quadrotor_params.hpp"
#include "cmpcc/sim/so3_controller.hpp"

namespace cmpcc::sim {

struct SimulatorSettings {
  double dt = 1e-3;  ///< s, default integration step (1 kHz as the authors' simulator)
  /// The nominal vehicle (what the controller assumes); the true one is
  /// applyMismatch(vehicle, disturbances.mismatch).
  QuadrotorParams vehicle;
  So3ControllerSettings controller;
  OdometrySettings odometry;
  DisturbanceSpec disturbances;
  /// Position loop feedback: the latest odometry sample (true, default: noise and delay act as on
  /// a real vehicle) or the true state. The attitude loop always uses the true attitude and body
  /// rates (an onboard IMU loop), as in the authors' simulator.
  bool position_loop_uses_odometry = true;

  /// Validates every part (std::invalid_argument naming the field).
  void validate() const;
};

/// What happened during the last step, for logs. Forces in N, world frame.
struct StepRecord {
  Eigen::Vector3d external_force = Eigen::Vector3d::Zero();  ///< impulses, held over the step
  Eigen::Vector3d wind = Eigen::Vector3d::Zero();        ///< m/s, air velocity at the vehicle (end)
  Eigen::Vector3d drag_force = Eigen::Vector3d::Zero();  ///< drag on the air-relative velocity
  /// external_force + drag_force - (drag in still air): the force the disturbances add.
  Eigen::Vector3d disturbance_force = Eigen::Vector3d::Zero();
  Eigen::Vector4d motor_command = Eigen::Vector4d::Zero();  ///< rpm, before the plant's clamp
  AttitudeTarget target;                                    ///< the position loop's output
};

/// Deterministic (bit for bit for the same settings, seeds and call sequence) and
/// allocation-free after construction.
class Simulator {
 public:
  /// Starts at rest, level, at `position` with heading `yaw` (rad), motors at the true hover
  /// speed, commanded to hold that pose. Throws std::invalid_argument on invalid settings.
  explicit Simulator(const SimulatorSettings& settings,
                     const Eigen::Vector3d& position = Eigen::Vector3d::Zero(), double yaw = 0.0);
  /// Starts from `initial` (motor speeds included), commanded to hold its position and heading.
  Simulator(const SimulatorSettings& settings, const QuadrotorState& initial);

  /// Held until replaced. Throws std::invalid_argument on non-finite values.
  void setCommand(const PositionCommand& command);
  const PositionCommand& command() const { return command_; }

  /// Advances by settings().dt.
  void step() { step(settings_.dt); }
  /// Advances by dt (s, > 0).
  void step(double dt);

  double time() const { return time_; }
  const QuadrotorState& state() const { return vehicle_.state(); }
  /// The newest odometry sample available to the flight stack.
  const OdometrySample& odometry() const { return odometry_.latest(); }
  std::uint64_t odometryCount() const { return odometry_.sampleCount(); }
  /// True when the last step made a new odometry sample available.
  bool newOdometry() const { return new_odometry_; }
  const StepRecord& lastStep() const { return record_; }
  /// Adds a uniform wind from now on (m/s, world; DisturbanceSet::setOperatorWind).
  void setOperatorWind(const Eigen::Vector3d& wind) { disturbances_.setOperatorWind(wind); }

  const SimulatorSettings& settings() const { return settings_; }
  const QuadrotorParams& trueVehicle() const { return vehicle_.params(); }

 private:
  SimulatorSettings settings_;
  Quadrotor vehicle_;
  So3Controller controller_;
  DisturbanceSet disturbances_;
  Odometry odometry_;
  PositionCommand command_;
  StepRecord record_;
  double time_ = 0.0;
  bool new_odometry_ = false;
};

}  // namespace cmpcc::sim
