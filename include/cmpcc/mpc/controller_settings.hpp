#pragma once
/// @file
/// Settings of the receding-horizon CMPCC controller.

#include "cmpcc/geometry/polygon_tube.hpp"
#include "cmpcc/local/local_corridor_settings.hpp"
#include "cmpcc/mpc/disturbance_observer.hpp"
#include "cmpcc/mpc/mpc_settings.hpp"
#include "cmpcc/mpc/vehicle_envelope.hpp"
#include "cmpcc/qp/ipm_settings.hpp"
#include "cmpcc/trajectory/closest_point.hpp"

namespace cmpcc {

/// The controller's solver: the speed preset (1e-6 tolerances, warm start on, see
/// docs/solver.md), a cold retry when the warm-started solve is not acceptable (a disturbance can
/// move the optimum far from the shifted guess), and solved_inaccurate at the iteration cap with
/// every scaled residual within 100 times its tolerance: a slightly inexact plan is safer than an
/// old one.
IpmSettings controllerSolverSettings();

/// Where the stage tubes come from (ControllerSettings::corridor_source).
enum class CorridorSource : int {
  /// The corridor handed to the controller (the global planner's): the paper's controller.
  global = 0,
  /// The polyhedra the local corridor cutter cuts every step from the latest point cloud
  /// (CmpccController::setPointCloud) around the previous plan; the global corridor is unused.
  local = 1,
  /// Both: each stage's tube is the local polyhedron's slice with the rows of the global
  /// corridor's slice that cut it (the intersection of the two prisms).
  intersected = 2,
};
const char* toString(CorridorSource source);

struct ControllerSettings {
  MpcSettings mpc;
  /// controllerSolverSettings(). The solver's status is the one gate: a solve is used when it is
  /// solved or solved_inaccurate (isAcceptable).
  IpmSettings solver = controllerSolverSettings();
  ProjectionSettings projection;
  TubeSettings tube;
  /// External-acceleration estimate compensated in the feed-forward (on by default; off is the
  /// paper's controller, see docs/decisions.md).
  DisturbanceObserverSettings disturbance_observer;
  /// Lag (s, per axis x, y, z) from the commanded acceleration to the vehicle's, as a first-order
  /// delay of the flight controller's inner loops (attitude for x and y, thrust for z). The
  /// command's feed-forward leads the plan by it, a_ff = a + lag * j - d, so the vehicle's
  /// acceleration follows the planned one (docs/decisions.md, "Inner-loop lag"). 0 (default) is
  /// the paper's command; `sim::accelerationLag` derives it for the simulated vehicle. [0, 0.5].
  Eigen::Vector3d acceleration_lag = Eigen::Vector3d::Zero();
  /// The vehicle's tilt and thrust range. When enabled, the command's feed-forward
  /// (PlanSample::feedforward_acceleration) is bounded to it, the MPC's acceleration bounds
  /// follow from it and the disturbance estimate, and the observer is fed what the bounded
  /// command achieves (docs/decisions.md, "Vehicle envelope"). Off by default (the paper's
  /// command); `sim::vehicleEnvelope` derives it for the simulated vehicle.
  VehicleEnvelope envelope;
  /// After this many failed solves in a row the controller resets and re-initialises
  /// (the authors' release: more than 3). [1, 1000].
  int max_consecutive_failures = 3;
  /// An estimate whose stamp is older than this (s) at its step is not used (the plan would start
  /// where the vehicle was, not where it is: at 2 m/s, 0.1 s is 0.2 m). Two planner periods by
  /// default, far above the odometry's sampling and delay (400 Hz, 0 ms in the simulator).
  /// [0.001, 100].
  double max_estimate_age = 0.1;
  /// Where the stage tubes come from: 0 global (default: the corridor given to the controller,
  /// today's controller bit for bit), 1 local (the local corridor cutter's polyhedra from the
  /// point cloud), 2 intersected (both). An integer so that the settings table, `--set`, Python
  /// and ROS carry it; corridorSource() names it. docs/decisions.md, "Local corridor mode".
  int corridor_source = 0;
  /// Local corridor modes, blocked reference: the plan stops this far (m, along the seed) short
  /// of where the seed first comes within local_corridor.robot_radius + min_overlap of a point
  /// (and no later than the last stage the corridor reaches). [0, 10].
  double local_stop_distance = 0.3;
  /// Local corridor modes: when the seed is the reference (no solved plan yet, or the previous
  /// step was blocked), its stages are stretched along it to span at least this far (m): a
  /// horizon on a slow stretch of reference can end inside an obstacle, which leaves the cut no
  /// stage past it to detour to (it would stay blocked). [0, 20].
  double local_seed_length = 3.0;
  /// Local corridor modes: each stage's tube also holds the faces of its polyhedron that face
  /// forward (normal within 60 deg of the reference's tangent), so a stage running ahead of its
  /// reference point cannot leave the polyhedron into the points ahead (the slice bounds it
  /// across the reference only). Default false (the paper's prism alone): with it a stop in
  /// front of a wall across the passage is not held (docs/decisions.md, "Obstacle studies").
  bool local_lead_faces = false;
  /// Local corridor modes, a plan seeded from the previous one: each stage's tube is the slice
  /// in the plane through the previous plan's position at that stage (normal to the reference's
  /// tangent there), not through the stage's reference point. A plan lagging its reference
  /// (slowing for a detour) then gets the polyhedra it reaches at that time; sliced at the
  /// reference it is bound to polyhedra further along a turning detour, out of its reach, and
  /// buys tube slack towards the obstacle instead. Default off (the paper's slice at the
  /// reference): with it forest-unmapped's pillar is hit (docs/decisions.md, "Obstacle studies").
  bool local_slice_at_plan = false;
  /// Local corridor modes: when the vehicle is within the clearance of points (no corridor can
  /// hold it), it moves away from them at this speed (m/s, horizontally) and brakes, re-planned
  /// every step, instead of holding still where a moving obstacle runs into it; 0 (default)
  /// holds (the stop): on the crossing study it moved no rate and a wall's stop was not held
  /// (docs/decisions.md, "Obstacle studies"). [0, 5].
  double local_escape_speed = 0.0;
  /// The local corridor cutter's settings (local modes only; the cutter is not built in global
  /// mode). max_stages is ignored: the controller sets it to mpc.horizon.
  local::LocalCorridorSettings local_corridor;

  CorridorSource corridorSource() const { return static_cast<CorridorSource>(corridor_source); }

  /// Checks every field against its range in controllerSettingsDescription()
  /// (settings_description.hpp), then the rules between fields; throws std::invalid_argument
  /// naming the field by its key and the value ("setting mpc.horizon: 2 is not in [5, 400]").
  void validate() const;
};

}  // namespace cmpcc
