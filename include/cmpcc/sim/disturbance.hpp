#pragma once
/// @file
/// Physical disturbances acting on the simulated vehicle: external forces (impulses) and the
/// wind field (constant wind, fans, gusts) that the air-relative drag turns into forces, plus the
/// model mismatch applied to the true vehicle. Plain structs describe them, so a scenario file
/// can fill them; DisturbanceSet evaluates them during a flight.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "cmpcc/sim/quadrotor_params.hpp"
#include "cmpcc/sim/random.hpp"

namespace cmpcc::sim {

enum class RegionShape {
  box,      ///< axis-aligned box [box_min, box_max]
  cylinder  ///< disc of `radius` at axis_point swept `length` metres along axis_direction
};

/// A closed region of world space (m).
struct Region {
  RegionShape shape = RegionShape::box;
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero();     ///< box: lower corner, m
  Eigen::Vector3d box_max = Eigen::Vector3d::Zero();     ///< box: upper corner, m
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();  ///< cylinder: centre of the start disc
  Eigen::Vector3d axis_direction = Eigen::Vector3d::UnitX();  ///< cylinder: any non-zero length
  double radius = 0.0;                                        ///< cylinder, m
  double length = 0.0;                                        ///< cylinder, m

  /// Throws std::invalid_argument on non-finite values, box_min > box_max on an axis, or a
  /// cylinder with zero direction or non-positive radius or length.
  void validate() const;
  /// True when p lies in the closed region.
  bool contains(const Eigen::Vector3d& p) const;
};

/// A world-frame force `force` (N) applied during [start_time, start_time + duration) (s).
/// Over each integration step the simulator applies its exact step average, so the delivered
/// impulse is force * duration whatever the step grid.
struct ImpulseDisturbance {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  double start_time = 0.0;
  double duration = 0.0;
};

/// A fan: wind velocity `wind` (m/s, world) added inside `region`, zero outside (sharp edge).
struct FanDisturbance {
  Region region;
  Eigen::Vector3d wind = Eigen::Vector3d::Zero();
};

/// Gusts: each world axis of the wind gets an independent stationary Ornstein-Uhlenbeck process
/// with standard deviation `intensity` (m/s) and autocorrelation exp(-|lag| / correlation_time).
struct GustDisturbance {
  double intensity = 0.0;         ///< m/s, stationary standard deviation per axis
  double correlation_time = 0.5;  ///< s
};

/// Differences between the true vehicle and the nominal one the controller assumes.
struct ModelMismatch {
  double mass_factor = 1.0;  ///< true mass = factor * nominal mass (inertia unchanged)
  double drag_factor = 1.0;  ///< true drag coefficient = factor * nominal (may be 0)
  /// True thrust coefficient kf = factor * nominal (a weaker or stronger motor and propeller, e.g.
  /// battery sag); the moment coefficient km is left nominal.
  double motor_factor = 1.0;
};

/// Everything that disturbs a flight; all parts add up.
struct DisturbanceSpec {
  std::vector<ImpulseDisturbance> impulses;
  Eigen::Vector3d constant_wind = Eigen::Vector3d::Zero();  ///< m/s, world
  std::vector<FanDisturbance> fans;
  std::vector<GustDisturbance> gusts;
  ModelMismatch mismatch;
  std::uint64_t seed = 1;  ///< seeds the gust processes

  /// Throws std::invalid_argument naming the entry (e.g. "fans[2].region.radius") and the value.
  /// Winds (constant, fans; per axis) and gust intensities must be within 100 m/s, impulse
  /// forces within 1000 N per axis: far beyond flyable, they keep a typo from overflowing.
  void validate() const;
};

/// The true vehicle: `nominal` with the mismatch applied. Throws std::invalid_argument when the
/// factors are not finite, mass_factor <= 0, drag_factor < 0 or motor_factor <= 0.
QuadrotorParams applyMismatch(const QuadrotorParams& nominal, const ModelMismatch& mismatch);

/// Evaluates a DisturbanceSpec over a flight. Time-varying parts (impulses, gusts) are held
/// constant over one integration step and prepared by beginStep(); the position-dependent part
/// (fans) is evaluated wherever the integrator asks. Allocation-free after construction.
class DisturbanceSet {
 public:
  /// No disturbance at all.
  DisturbanceSet();
  /// Validates `spec` (std::invalid_argument) and draws the initial gust values from their
  /// stationary distribution.
  explicit DisturbanceSet(DisturbanceSpec spec);

  /// Prepares the step [t, t + dt]: the step-averaged impulse force and the gust wind (the gust
  /// processes advance exactly by the time elapsed since the previous call, never backwards).
  void beginStep(double t, double dt);

  /// External force held over the current step, N, world.
  const Eigen::Vector3d& force() const { return force_; }
  /// Wind velocity at world position p during the current step, m/s.
  Eigen::Vector3d windAt(const Eigen::Vector3d& p) const;
  /// The gust part of the wind during the current step, m/s.
  const Eigen::Vector3d& gustWind() const { return gust_wind_; }
  /// A uniform wind added at run time on top of the spec (m/s, world): what an operator pushes
  /// in while flying (the authors drive one from a joystick; cmpcc_sim_node from a topic).
  /// Throws std::invalid_argument when not finite.
  void setOperatorWind(const Eigen::Vector3d& wind);
  const Eigen::Vector3d& operatorWind() const { return operator_wind_; }

  const DisturbanceSpec& spec() const { return spec_; }

 private:
  struct GustState {
    Eigen::Vector3d value;
    GaussianSampler sampler;
  };

  DisturbanceSpec spec_;
  std::vector<GustState> gust_states_;
  Eigen::Vector3d force_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gust_wind_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d operator_wind_ = Eigen::Vector3d::Zero();
  // Only a set wind is added, so flights without one stay bit for bit what they were.
  bool has_operator_wind_ = false;
  double last_time_ = 0.0;
  bool started_ = false;
};

}  // namespace cmpcc::sim
