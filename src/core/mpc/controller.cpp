#include "cmpcc/mpc/controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace cmpcc {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Appends the row normal . p <= offset to the tube (one not from a polyhedron face: faces() -1),
// within its fixed-size storage (no allocation).
void appendRow(PolygonTube& tube, const Eigen::Vector3d& normal, double offset) {
  const int row = tube.rowCount();
  tube.C.conservativeResize(row + 1, 3);
  tube.b.conservativeResize(row + 1);
  tube.faces.conservativeResize(row + 1);
  tube.C.row(row) = normal.transpose();
  tube.b(row) = offset;
  tube.faces(row) = -1;
}
// Below this speed (m/s) a reference tangent gives no direction for the tube.
constexpr double kTangentFloor = 1e-9;
// A vehicle whose velocity moved it farther than this (m) since the last estimate cannot still be
// at the same position bit for bit: far above the double spacing of positions below 1e6 m
// (2.3e-10 m), far below any motion that matters.
constexpr double kFrozenMotion = 1e-9;
// Step (s) of the sub-steps that integrate the vehicle-lag model (advanceVehicleLag) between
// two steps: half the command period of the simulator (100 Hz), ten per planner step.
constexpr double kDeficitStep = 0.005;
constexpr int kMaxDeficitSamples = 200;
// A reference seed spans at most this many horizons of reference time: where the reference
// rests (its start), no stretch reaches further.
constexpr double kMaxSeedStretch = 4.0;
// A local polyhedron's face bounds a stage along the track when its normal is within 60 deg of
// the reference's tangent.
constexpr double kLeadFaceCosine = 0.5;
// The escape direction's resultant must be at least this fraction of the points' summed weight:
// below it they surround the vehicle (a way out one side is no better than the other).
constexpr double kEscapeBalance = 0.2;

const Corridor& nonEmpty(const Corridor& corridor) {
  if (corridor.empty()) {
    throw std::invalid_argument("CmpccController: the corridor has no polyhedra");
  }
  return corridor;
}

// With tube.face_handovers off the corridor is used as one without hand-overs: no bridges, and
// the QP sized by the polyhedra alone (the controller as before face-only hand-overs).
FaceHandovers handoversOf(const Corridor& corridor, const ControllerSettings& settings) {
  return settings.tube.face_handovers ? findFaceHandovers(corridor) : FaceHandovers{};
}

// Tube rows a stage may need: the largest polyhedron's faces, or a bridge's where one has more;
// in the local modes the cutter's polyhedron's (intersected: both slices' rows) plus the stop
// row of a blocked reference.
int tubeCapacity(const Corridor& corridor, const FaceHandovers& handovers,
                 const ControllerSettings& settings) {
  const Eigen::Index faces = std::max(corridor.maxFaceCount(), handovers.maxFaceCount());
  const int global = static_cast<int>(std::min<Eigen::Index>(faces, PolygonTube::kMaxFaces));
  const int local = settings.local_corridor.max_faces;
  switch (settings.corridorSource()) {
    case CorridorSource::global:
      return global;
    case CorridorSource::local:
      return std::min(PolygonTube::kMaxFaces, local + 1);
    case CorridorSource::intersected:
      return std::min(PolygonTube::kMaxFaces, global + local + 1);
  }
  return global;
}

std::optional<local::LocalCorridorCutter> makeCutter(const ControllerSettings& settings) {
  if (settings.corridorSource() == CorridorSource::global) return std::nullopt;
  local::LocalCorridorSettings cutter = settings.local_corridor;
  cutter.max_stages = settings.mpc.horizon;
  return local::LocalCorridorCutter(cutter);
}

// A vertex of a slice being clipped and the row of the edge that starts at it.
struct LabelledVertex {
  Eigen::Vector3d point;
  int row;
};
constexpr int kClipCapacity = 2 * PolygonTube::kMaxFaces + 2;

// Clips the convex polygon `in` (edge i from vertex i to i + 1 along row in[i].row) by the
// half-plane row . x <= offset, whose edge gets the label `label`. Returns the vertex count of
// `out`; `cut` tells whether the half-plane removed anything (false: it is redundant).
int clipPolygon(const LabelledVertex* in, int count, const Eigen::Vector3d& row, double offset,
                int label, LabelledVertex* out, bool* cut) {
  // Within this (m) of the line a vertex counts as on it: far below any clearance, far above
  // the rounding of the slice's vertices.
  constexpr double kOnLine = 1e-10;
  int written = 0;
  *cut = false;
  for (int i = 0; i < count && written + 2 <= kClipCapacity; ++i) {
    const LabelledVertex& a = in[i];
    const LabelledVertex& b = in[(i + 1) % count];
    const double sa = row.dot(a.point) - offset;
    const double sb = row.dot(b.point) - offset;
    const bool a_in = sa <= kOnLine;
    const bool b_in = sb <= kOnLine;
    if (!a_in) *cut = true;
    if (a_in) out[written++] = a;
    if (a_in != b_in) {
      const double t = sa / (sa - sb);
      const Eigen::Vector3d crossing = a.point + t * (b.point - a.point);
      // Leaving: the new edge runs along the half-plane; entering: along a's edge again.
      out[written++] = {crossing, a_in ? label : a.row};
    }
  }
  return written;
}

const ControllerSettings& validated(const ControllerSettings& settings) {
  settings.validate();
  return settings;
}

}  // namespace

const char* toString(PlanSource source) {
  switch (source) {
    case PlanSource::solved:
      return "solved";
    case PlanSource::previous_plan:
      return "previous plan (solve failed)";
    case PlanSource::reinitialized:
      return "re-initialised after repeated failures";
    case PlanSource::escape:
      return "escape from points within the clearance";
    case PlanSource::stop:
      return "stop: holding position";
  }
  return "unknown";
}

const char* toString(ControllerPhase phase) {
  switch (phase) {
    case ControllerPhase::waiting_for_estimate:
      return "waiting for an estimate";
    case ControllerPhase::solved:
      return "solved";
    case ControllerPhase::following_previous_plan:
      return "following the previous plan";
    case ControllerPhase::stopped:
      return "stopped";
  }
  return "unknown";
}

const char* toString(FailureReason reason) {
  switch (reason) {
    case FailureReason::none:
      return "none";
    case FailureReason::solver_status:
      return "the QP solver failed";
    case FailureReason::non_finite:
      return "the QP solution is not finite";
    case FailureReason::invalid_estimate:
      return "the state estimate is not finite";
    case FailureReason::stale_estimate:
      return "the state estimate is not new (no measurement since the last step, or too old)";
    case FailureReason::frozen_estimate:
      return "the state estimate repeats the last position although the vehicle moves";
    case FailureReason::no_local_corridor:
      return "no local corridor (no point cloud, too many points, an invalid seed, or a point "
             "within the clearance of the vehicle): stopping";
  }
  return "unknown";
}

CmpccController::CmpccController(const Trajectory& reference, const Corridor& corridor,
                                 const ControllerSettings& settings)
    : settings_(validated(settings)),
      corridor_(nonEmpty(corridor)),
      handovers_(handoversOf(corridor_, settings_)),
      projector_(reference, settings.projection),
      problem_(settings.mpc, tubeCapacity(corridor_, handovers_, settings_)),
      workspace_(problem_.qp().dims),
      solution_(problem_.qp().dims),
      observer_(settings.disturbance_observer),
      stages_(static_cast<std::size_t>(settings.mpc.horizon) + 1),
      tubes_(static_cast<std::size_t>(settings.mpc.horizon) + 1),
      plan_(settings.mpc.horizon, settings.mpc.dt),
      candidate_(settings.mpc.horizon, settings.mpc.dt),
      cutter_(makeCutter(settings)) {
  tube_settings_ = settings_.tube;
  tube_settings_.wrap_window = reference.isClosed();
  if (cutter_) {
    const std::size_t stages = static_cast<std::size_t>(settings.mpc.horizon) + 1;
    seed_.assign(stages, Eigen::Vector3d::Zero());
    seed_theta_.assign(stages, 0.0);
    seed_arc_.assign(stages, 0.0);
    capped_.assign(stages, 0);
    global_hints_.assign(stages, -1);
  }
  plan_.setAccelerationLag(settings_.acceleration_lag);
  candidate_.setAccelerationLag(settings_.acceleration_lag);
  plan_.setEnvelope(settings_.envelope);
  candidate_.setEnvelope(settings_.envelope);
}

void CmpccController::setPointCloud(local::PointSpan cloud, double stamp) {
  cloud_ = cloud;
  cloud_stamp_ = stamp;
  cloud_set_ = true;
}

void CmpccController::setMovingObstacles(const std::vector<local::MovingObstacle>& obstacles) {
  moving_obstacle_count_ =
      static_cast<int>(std::min<std::size_t>(obstacles.size(), moving_obstacles_.size()));
  std::copy_n(obstacles.begin(), moving_obstacle_count_, moving_obstacles_.begin());
}

void CmpccController::reset() {
  phase_ = ControllerPhase::waiting_for_estimate;
  plan_solved_ = false;
  last_blocked_ = false;
  clock_suspended_ = false;
  last_estimate_ = StateEstimate{};
  clock_offset_ = std::numeric_limits<double>::quiet_NaN();
  warm_start_available_ = false;
  observer_.reset();
  vehicle_lag_error_.setZero();
  vehicle_lag_time_ = std::numeric_limits<double>::quiet_NaN();
  observed_ = ObservedSample{};
  observed_deficit_.setZero();
  observed_clock_offset_ = 0.0;
  observed_since_step_ = false;
}

double CmpccController::timeLower() const {
  const Trajectory& reference = projector_.trajectory();
  return reference.isClosed() ? -kInfinity
                              : reference.startTime() + settings_.mpc.time_lower_margin;
}

double CmpccController::timeUpper() const {
  const Trajectory& reference = projector_.trajectory();
  return reference.isClosed() ? kInfinity : reference.endTime();
}

void CmpccController::initialize(double time, const StateEstimate& estimate) {
  const Projection projection = projector_.projectGlobal(estimate.position);
  const TrajectorySample sample = projector_.trajectory().evaluate(projection.t);
  const double speed_squared = sample.velocity.squaredNorm();
  double progress_rate = 0.0;
  if (speed_squared > kTangentFloor) {
    progress_rate = estimate.velocity.dot(sample.velocity) / speed_squared;
  }
  progress_rate =
      std::clamp(progress_rate, settings_.mpc.progress_rate_min, settings_.mpc.progress_rate_max);

  plan_.setStartTime(time);
  MpcState& initial = plan_.state(0);
  initial.setZero();
  for (int axis = 0; axis < 3; ++axis) {
    initial(3 * axis) = estimate.position(axis);
    initial(3 * axis + 1) = estimate.velocity(axis);
  }
  initial(kAxisT) = projection.t;
  initial(kAxisT + 1) = progress_rate;
  if (!std::isfinite(clock_offset_)) clock_offset_ = projection.t - time;
  // Until a first solve the plan holds the estimate and assumes nominal progress, which is where
  // the first linearisation looks ahead.
  const double nominal_rate = std::max(progress_rate, 0.5 * settings_.mpc.progress_rate_max);
  for (int k = 1; k <= plan_.horizon(); ++k) {
    plan_.state(k) = initial;
    plan_.state(k)(kAxisT) = projection.t + nominal_rate * settings_.mpc.dt * k;
    plan_.state(k)(kAxisT + 1) = nominal_rate;
  }
  for (int k = 0; k < plan_.horizon(); ++k) plan_.input(k).setZero();
  warm_start_available_ = false;
  plan_solved_ = false;
}

MpcState CmpccController::currentState(const MpcState& predicted, const StateEstimate& estimate,
                                       double& contouring_distance) const {
  const double predicted_t = predicted(kAxisT);
  const Projection projection = projector_.project(estimate.position, predicted_t);
  MpcState initial = predicted;
  for (int axis = 0; axis < 3; ++axis) {
    initial(3 * axis) = estimate.position(axis);
    initial(3 * axis + 1) = estimate.velocity(axis);
  }
  // t stays unwrapped (continuous over laps).
  initial(kAxisT) = predicted_t + projector_.trajectory().lapOffset(projection.t, predicted_t);
  contouring_distance = projection.distance;
  return initial;
}

void CmpccController::linearize(double time, double predicted_t, double reference_time) {
  const Trajectory& reference = projector_.trajectory();
  // theta_k is the previous plan's t at this step's stage k (its stage k + 1 when steps come
  // every dt), moved with the projection so the linearisation follows the measured t.
  for (int k = 0; k <= settings_.mpc.horizon; ++k) {
    StageLinearization& stage = stages_[static_cast<std::size_t>(k)];
    stage.theta =
        k == 0 ? reference_time
               : plan_.stateAt(time + settings_.mpc.dt * k)(kAxisT) - predicted_t + reference_time;
    const TrajectorySample sample = reference.evaluate(reference.normalizeTime(stage.theta));
    stage.position = sample.position;
    stage.tangent = sample.velocity;
  }
  profiler_.lap(&StepProfile::projection_us);
}

CmpccController::TubeSummary CmpccController::buildTubes() {
  const int horizon = settings_.mpc.horizon;
  TubeSummary summary;
  // A stage whose tangent vanishes (the reference at rest) borrows the nearest usable direction.
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  for (int k = horizon; k >= 1; --k) {
    const Eigen::Vector3d& tangent = stages_[static_cast<std::size_t>(k)].tangent;
    if (tangent.norm() > kTangentFloor) direction = tangent;
  }
  // The previous step's stage 2 is this step's stage 1: start the corridor search there.
  int hint = tubes_[static_cast<std::size_t>(std::min(2, horizon))].polyhedron;
  for (int k = 1; k <= horizon; ++k) {
    const StageLinearization& stage = stages_[static_cast<std::size_t>(k)];
    if (stage.tangent.norm() > kTangentFloor) direction = stage.tangent;
    PolygonTube& tube = tubes_[static_cast<std::size_t>(k)];
    buildTube(corridor_, handovers_, stage.position, direction, tube, tube_settings_, hint,
              settings_.mpc.tube_margin);
    if (!tube.hasRows()) ++summary.stages_without_tube;
    if (tube.polyhedron >= 0) hint = tube.polyhedron;
  }
  summary.polyhedron = tubes_[1].polyhedron;
  profiler_.lap(&StepProfile::tubes_us);
  return summary;
}

bool CmpccController::cutLocalCorridor(double time, const Eigen::Vector3d& position,
                                       LocalCorridorStep& report) {
  const int horizon = settings_.mpc.horizon;
  const double dt = settings_.mpc.dt;
  const Trajectory& reference = projector_.trajectory();
  report.used = true;
  std::fill(capped_.begin(), capped_.end(), 0);
  if (!cloud_set_) {
    report.no_cloud = true;
    profiler_.lap(&StepProfile::local_corridor_us);
    return false;
  }
  // The previous plan where it is a solve: a free plan is then the spine itself, so it stays
  // inside the new polyhedra. The reference on its own clock otherwise: an initial plan holds
  // the position, and a plan stopping in front of points would look free.
  report.cloud_stamp = cloud_stamp_;
  const bool from_plan = plan_solved_ && !last_blocked_;
  report.reference_seed = !from_plan;
  seed_from_plan_ = from_plan;
  const double theta0 = stages_[0].theta;
  seed_[0] = position;
  seed_theta_[0] = theta0;
  const auto fill = [&](double rate) {
    double length = 0.0;
    for (int k = 1; k <= horizon; ++k) {
      const std::size_t i = static_cast<std::size_t>(k);
      if (from_plan) {
        const MpcState state = plan_.stateAt(time + dt * k);
        seed_[i] = Eigen::Vector3d(state(kAxisX), state(kAxisY), state(kAxisZ));
        seed_theta_[i] = stages_[i].theta;
      } else {
        seed_theta_[i] = theta0 + rate * dt * k;
        seed_[i] = reference.position(reference.normalizeTime(seed_theta_[i]));
      }
      length += (seed_[i] - seed_[i - 1]).norm();
    }
    return length;
  };
  const double length = fill(1.0);
  // The reference's clock, stretched where the horizon spans less than local_seed_length: on a
  // slow stretch the horizon can end inside an obstacle, and the cut then has no stage past it
  // to detour to.
  if (!from_plan && length < settings_.local_seed_length) {
    fill(std::min(kMaxSeedStretch, settings_.local_seed_length / std::max(length, 1e-3)));
  }
  cutter_->useFallbackRadius(false);
  local::LocalCorridorStatus status = cutter_->update(cloud_, seed_);
  if (status == local::LocalCorridorStatus::blocked && cutter_->blockedStage() == 0 &&
      cutter_->hasFallbackRadius()) {
    // The vehicle is inside the clearance itself: holding position from speed would brake
    // blind (and overshoot into the points); a corridor that keeps the vehicle's own radius
    // still lets the plan steer away.
    cutter_->useFallbackRadius(true);
    status = cutter_->update(cloud_, seed_);
    report.fallback_radius = true;
    ++statistics_.local_fallback_radius_steps;
  }
  report.status = status;
  report.cause = cutter_->blockCause();
  report.polyhedra = cutter_->polyhedronCount();
  profiler_.lap(&StepProfile::local_corridor_us);
  if (status == local::LocalCorridorStatus::too_many_points ||
      status == local::LocalCorridorStatus::invalid_seed || cutter_->polyhedronCount() == 0) {
    return false;
  }
  if (status != local::LocalCorridorStatus::blocked) return true;

  // Stop short of the blocking point, and no later than the last stage the corridor reaches
  // (inside the last polyhedron with min_overlap to spare).
  report.blocked_arc = cutter_->blockedArc();
  seed_arc_[0] = 0.0;
  for (int k = 1; k <= horizon; ++k) {
    const std::size_t i = static_cast<std::size_t>(k);
    seed_arc_[i] = seed_arc_[i - 1] + (seed_[i] - seed_[i - 1]).norm();
  }
  const int last = std::max(cutter_->blockedStage(), 0);
  const double stop_arc =
      std::max(0.0, std::min(cutter_->blockedArc() - settings_.local_stop_distance,
                             seed_arc_[static_cast<std::size_t>(last)]));
  // The stop on the seed (inside the corridor) and the reference time it stands for.
  double stop_theta = theta0;
  stop_point_ = seed_[0];
  for (int k = 0; k < horizon; ++k) {
    const std::size_t i = static_cast<std::size_t>(k);
    if (seed_arc_[i + 1] < stop_arc) continue;
    const double length = seed_arc_[i + 1] - seed_arc_[i];
    const double fraction = length > 0.0 ? (stop_arc - seed_arc_[i]) / length : 0.0;
    stop_theta = seed_theta_[i] + fraction * (seed_theta_[i + 1] - seed_theta_[i]);
    stop_point_ = seed_[i] + fraction * (seed_[i + 1] - seed_[i]);
    break;
  }
  report.stop_time = stop_theta;
  const TrajectorySample stop = reference.evaluate(reference.normalizeTime(stop_theta));
  stop_normal_ =
      stop.velocity.norm() > kTangentFloor ? stop.velocity.normalized() : Eigen::Vector3d::Zero();
  // The stages at or past the stop: their tubes are sliced at the stop point and get the stop
  // row. Their contouring cost keeps the reference: held at the stop row, a re-timing past it
  // costs |p'|^2 per s^2, which keeps t at the stop.
  for (int k = 1; k <= horizon; ++k) {
    const std::size_t i = static_cast<std::size_t>(k);
    capped_[i] = stages_[i].theta >= stop_theta ? 1 : 0;
  }
  return true;
}

void CmpccController::localTube(int preferred, const Eigen::Vector3d& point,
                                const Eigen::Vector3d& direction, PolygonTube& tube) {
  const local::LocalCorridorCutter& cutter = *cutter_;
  buildTube(cutter.polyhedron(preferred), point, direction, tube, tube_settings_);
  tube.polyhedron = preferred;
  if (tube.status == TubeStatus::ok) return;
  // The point is outside its stage's polyhedron (the reference beside a detour, or past the
  // corridor's end): the polyhedron whose slice holds it with the largest area, else the one
  // nearest to it whose slice is a polygon (buildTube's corridor rule on the local polyhedra).
  bool best_inside = false;
  bool best_rows = tube.hasRows();
  for (int i = 0; i < cutter.polyhedronCount(); ++i) {
    if (i == preferred) continue;
    buildTube(cutter.polyhedron(i), point, direction, scratch_tube_, tube_settings_);
    if (!scratch_tube_.hasRows()) continue;
    const bool inside = scratch_tube_.status == TubeStatus::ok;
    const bool better =
        inside
            ? !best_inside || scratch_tube_.area > tube.area
            : !best_inside && (!best_rows || scratch_tube_.signed_distance < tube.signed_distance);
    if (!better) continue;
    std::swap(tube, scratch_tube_);
    tube.polyhedron = i;
    best_inside = inside;
    best_rows = true;
  }
}

// The intersection of the tube's slice with the slice of `other` at the same point and
// tangent: the rows of `other` that cut the slice are added, and the slice's vertices, rows and
// area become those of the intersection. Rows beyond `capacity` are left out. An empty
// intersection leaves the tube as it was (the local polyhedron alone keeps the points out).
void intersectTube(PolygonTube& tube, const PolygonTube& other, int capacity) {
  if (!other.hasRows()) return;
  if (!tube.hasRows()) {
    const int own = tube.polyhedron;
    tube = other;
    tube.polyhedron = own;
    for (int i = 0; i < tube.rowCount(); ++i) tube.faces(i) = -2 - other.faces(i);
    return;
  }
  LabelledVertex buffers[2][kClipCapacity];
  int count = tube.vertexCount();
  for (int i = 0; i < count; ++i) buffers[0][i] = {tube.vertices.row(i).transpose(), i};
  const int own_rows = tube.rowCount();
  int current = 0;
  for (int j = 0; j < other.rowCount(); ++j) {
    bool cut = false;
    const int clipped = clipPolygon(buffers[current], count, other.C.row(j).transpose(), other.b(j),
                                    own_rows + j, buffers[1 - current], &cut);
    if (!cut) continue;
    if (clipped < 3) return;
    current = 1 - current;
    count = clipped;
  }
  if (count == tube.vertexCount()) {
    bool unchanged = true;
    for (int i = 0; i < count && unchanged; ++i) unchanged = buffers[current][i].row == i;
    if (unchanged) return;
  }
  // Rebuild the tube from the labelled polygon, dropping edges of no length.
  const int kept_capacity = std::min(capacity, PolygonTube::kMaxFaces);
  PolygonTube::Rows c(kept_capacity, 3);
  PolygonTube::Offsets offsets(kept_capacity);
  PolygonTube::Indices faces(kept_capacity);
  PolygonTube::Rows vertices(kept_capacity, 3);
  int written = 0;
  for (int i = 0; i < count && written < kept_capacity; ++i) {
    const LabelledVertex& a = buffers[current][i];
    const LabelledVertex& b = buffers[current][(i + 1) % count];
    if ((b.point - a.point).norm() <= 1e-9) continue;
    const bool own = a.row < own_rows;
    const int row = own ? a.row : a.row - own_rows;
    if (own) {
      c.row(written) = tube.C.row(row);
    } else {
      c.row(written) = other.C.row(row);
    }
    offsets(written) = own ? tube.b(row) : other.b(row);
    // A global face is numbered -2 - face (-1 is the stop row), apart from the local ones.
    faces(written) = own ? tube.faces(row) : -2 - other.faces(row);
    vertices.row(written) = a.point.transpose();
    ++written;
  }
  c.conservativeResize(written, 3);
  offsets.conservativeResize(written);
  faces.conservativeResize(written);
  vertices.conservativeResize(written, 3);
  tube.C = c;
  tube.b = offsets;
  tube.faces = faces;
  tube.vertices = vertices;
  tube.vertices2.resize(written, 2);
  double twice_area = 0.0;
  for (int i = 0; i < written; ++i) {
    const Eigen::Vector3d offset = vertices.row(i).transpose() - tube.point;
    tube.vertices2(i, 0) = offset.dot(tube.e1);
    tube.vertices2(i, 1) = offset.dot(tube.e2);
  }
  for (int i = 0; i < written; ++i) {
    const int next = (i + 1) % written;
    twice_area += tube.vertices2(i, 0) * tube.vertices2(next, 1) -
                  tube.vertices2(next, 0) * tube.vertices2(i, 1);
  }
  tube.area = 0.5 * std::abs(twice_area);
}

int CmpccController::spineCrossing(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                                   const Eigen::Vector3d& anchor, Eigen::Vector3d* crossing) const {
  const local::LocalCorridorCutter& cutter = *cutter_;
  // Where the spine crosses the plane through `point` normal to `normal`, nearest to `anchor`;
  // without a crossing, the spine's end nearest to the plane's side it stays on.
  int best_piece = -1;
  double best_distance = kInfinity;
  for (int i = 0; i < cutter.polyhedronCount(); ++i) {
    for (int v = cutter.pieceFirst(i); v < cutter.pieceLast(i); ++v) {
      const Eigen::Vector3d& a = cutter.spineVertex(v);
      const Eigen::Vector3d& b = cutter.spineVertex(v + 1);
      const double sa = normal.dot(a - point);
      const double sb = normal.dot(b - point);
      if ((sa > 0.0 && sb > 0.0) || (sa < 0.0 && sb < 0.0) || sa == sb) continue;
      const Eigen::Vector3d x = a + (sa / (sa - sb)) * (b - a);
      const double distance = (x - anchor).squaredNorm();
      if (distance < best_distance) {
        best_distance = distance;
        best_piece = i;
        *crossing = x;
      }
    }
  }
  if (best_piece >= 0) return best_piece;
  const int last = cutter.polyhedronCount() - 1;
  const Eigen::Vector3d& start = cutter.spineVertex(cutter.pieceFirst(0));
  const Eigen::Vector3d& end = cutter.spineVertex(cutter.pieceLast(last));
  if (normal.dot(end - point) < 0.0) {
    *crossing = end;
    return last;
  }
  *crossing = start;
  return 0;
}

void CmpccController::chooseMovingObstacleSides(double time) {
  const double dt = settings_.mpc.dt;
  for (int i = 0; i < moving_obstacle_count_; ++i) {
    const local::MovingObstacle& obstacle = moving_obstacles_[static_cast<std::size_t>(i)];
    // One side per obstacle for the whole horizon: the direction from the obstacle to the
    // previous plan where the two come closest. Per stage, a half-space facing each stage turns
    // over along a plan that runs through the obstacle's path (in front of it at the first
    // stages, behind it at the last), which no plan can meet; one side is a plane the plan keeps
    // to, beside, ahead of or behind the obstacle as it was.
    double nearest = std::numeric_limits<double>::infinity();
    Eigen::Vector3d side = Eigen::Vector3d::UnitZ();
    for (int k = 1; k <= settings_.mpc.horizon; ++k) {
      const std::size_t s = static_cast<std::size_t>(k);
      const Eigen::Vector3d& stage = seed_from_plan_ ? seed_[s] : stages_[s].position;
      const Eigen::Vector3d away = stage - obstacle.centerAt(time + dt * k);
      const double distance = away.norm();
      if (distance < nearest) {
        nearest = distance;
        // At the centre itself no side is nearer: above.
        if (distance > 1e-6) side = away / distance;
      }
    }
    moving_obstacle_sides_[static_cast<std::size_t>(i)] = side;
  }
}

int CmpccController::appendMovingObstacleRows(double stage_time,
                                              const Eigen::Vector3d& linearization, int capacity,
                                              PolygonTube& tube) const {
  const double clearance = settings_.local_corridor.robot_radius;
  int added = 0;
  for (int i = 0; i < moving_obstacle_count_ && tube.rowCount() < capacity; ++i) {
    const local::MovingObstacle& obstacle = moving_obstacles_[static_cast<std::size_t>(i)];
    const Eigen::Vector3d center = obstacle.centerAt(stage_time);
    const double gap = (linearization - center).norm() - obstacle.radius - clearance;
    if (!(gap <= local::kMovingObstacleRange)) continue;
    const Eigen::Vector3d& side = moving_obstacle_sides_[static_cast<std::size_t>(i)];
    // side . p >= side . c + r + R; the QP's tube margin comes on top (the centroid of a
    // ball's visible side lies in front of its centre).
    appendRow(tube, -side, -(side.dot(center) + obstacle.radius + clearance));
    ++added;
  }
  return added;
}

CmpccController::TubeSummary CmpccController::buildLocalTubes(double time) {
  chooseMovingObstacleSides(time);
  const int horizon = settings_.mpc.horizon;
  const local::LocalCorridorCutter& cutter = *cutter_;
  const bool intersected = settings_.corridorSource() == CorridorSource::intersected;
  const int capacity = problem_.tubeRowCapacity();
  TubeSummary summary;
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  for (int k = horizon; k >= 1; --k) {
    const Eigen::Vector3d& tangent = stages_[static_cast<std::size_t>(k)].tangent;
    if (tangent.norm() > kTangentFloor) direction = tangent;
  }
  int hint = tubes_[static_cast<std::size_t>(std::min(2, horizon))].polyhedron;
  // The previous step's stage 2 is this step's stage 1: the global search starts there.
  int global_hint = global_hints_[static_cast<std::size_t>(std::min(2, horizon))];
  const int last_polyhedron = cutter.polyhedronCount() - 1;
  for (int k = 1; k <= horizon; ++k) {
    const std::size_t i = static_cast<std::size_t>(k);
    const StageLinearization& stage = stages_[i];
    if (stage.tangent.norm() > kTangentFloor) direction = stage.tangent;
    // The paper's slice, in the normal plane of the stage's reference point, of the
    // polyhedron whose piece of spine crosses that plane (nearest to the plan's stage): the
    // crossing is inside it, so the slice is a polygon even where the reference point is not
    // (beside a detour, inside the points it goes around). A stage past the spine's end slices
    // the last polyhedron through the end.
    const bool capped = capped_[i] != 0;
    Eigen::Vector3d point = stage.position;
    int preferred = -1;
    if (capped) {
      point = stop_point_;
      preferred = cutter.deepestPolyhedron(point);
    } else {
      // Nearest to where the previous plan is at this stage: a detour's side is kept.
      const Eigen::Vector3d& anchor = seed_from_plan_ ? seed_[i] : stage.position;
      // With local_slice_at_plan, the plane through where the previous plan is at this stage:
      // a plan lagging its reference is then bounded by the polyhedra it reaches in time, not
      // by those a detour turns through ahead of it (which it cannot reach within the stage's
      // time, so it bought slack towards the obstacle instead).
      const Eigen::Vector3d& through =
          settings_.local_slice_at_plan && seed_from_plan_ ? seed_[i] : stage.position;
      preferred = spineCrossing(through, direction.normalized(), anchor, &point);
    }
    const Eigen::Vector3d slice_direction =
        capped && stop_normal_.squaredNorm() > 0.0 ? stop_normal_ : direction;
    PolygonTube& tube = tubes_[i];
    if (preferred < 0) preferred = std::clamp(hint, 0, last_polyhedron);
    localTube(preferred, point, slice_direction, tube);
    if (intersected) {
      // The global slice as the global mode takes it: a face-only hand-over's bridge included.
      buildTube(corridor_, handovers_, point, slice_direction, global_tube_, tube_settings_,
                global_hint, settings_.mpc.tube_margin);
      global_hints_[i] = global_tube_.polyhedron;
      if (global_tube_.polyhedron >= 0) global_hint = global_tube_.polyhedron;
      intersectTube(tube, global_tube_, capacity - 1);
    }
    // The slice bounds the stage across the reference only: a stage running ahead of its
    // reference point along the tangent could leave the polyhedron into the points in front of
    // it. Its faces that face forward bound it there, min_overlap inside (the QP's margin is made
    // up): a plan held at such a face is still a free seed for the next cut, whose spine keeps
    // the radius plus min_overlap (on the face itself it was not, and the steps alternated
    // between a blocked and a detoured cut in front of forest-unmapped's pillar for ever).
    if (settings_.local_lead_faces && tube.polyhedron >= 0 && tube.vertexCount() > 0) {
      const Polyhedron& polyhedron = cutter.polyhedron(tube.polyhedron);
      const Eigen::Vector3d ahead = slice_direction.normalized();
      for (int face = 0; face < cutter.faceCount(tube.polyhedron) && tube.rowCount() < capacity;
           ++face) {
        const Eigen::Vector3d normal = polyhedron.normal(face);
        if (normal.dot(ahead) < kLeadFaceCosine) continue;
        appendRow(
            tube, normal,
            polyhedron.offset(face) - cutter.settings().min_overlap + settings_.mpc.tube_margin);
      }
    }
    // The stop row: across the reference at the stop point. It lies beyond the slice's centroid
    // by the tube margin, so the QP's margin puts the bound on the stop point itself.
    // Without a slice there is no margin to make up for: the bound is the stop point.
    if (cutter.status() == local::LocalCorridorStatus::blocked &&
        stop_normal_.squaredNorm() > 0.0 && (point - stop_point_).dot(stop_normal_) <= 0.0 &&
        tube.rowCount() < capacity) {
      const double margin = tube.vertexCount() > 0 ? settings_.mpc.tube_margin : 0.0;
      appendRow(tube, stop_normal_, stop_normal_.dot(stop_point_) + margin);
    }
    if (!tube.hasRows()) ++summary.stages_without_tube;
    if (moving_obstacle_count_ > 0) {
      summary.moving_obstacle_rows += appendMovingObstacleRows(
          time + settings_.mpc.dt * k, seed_from_plan_ ? seed_[i] : stage.position, capacity, tube);
    }
    if (tube.polyhedron >= 0) hint = tube.polyhedron;
  }
  summary.polyhedron = tubes_[1].polyhedron;
  profiler_.lap(&StepProfile::tubes_us);
  return summary;
}

CmpccController::SolveOutcome CmpccController::solve(double time, const MpcState& initial,
                                                     bool warm) {
  const double clock_time =
      clock_suspended_ ? std::numeric_limits<double>::quiet_NaN() : time + clock_offset_;
  problem_.update(initial, stages_, tubes_, timeLower(), timeUpper(), clock_time);
  profiler_.lap(&StepProfile::qp_build_us);
  IpmSettings solver_settings = settings_.solver;
  const bool warm_start = warm && warm_start_available_ && solver_settings.warm_start;
  if (warm_start) {
    problem_.shiftWarmStart(solution_);
  } else {
    solver_settings.warm_start = false;
  }
  SolveOutcome outcome;
  outcome.solver = solveOcpQp(problem_.qp(), solver_settings, workspace_, solution_);
  statistics_.iterations += outcome.solver.iterations;
  if (outcome.solver.cold_retried) ++statistics_.cold_retries;
  profiler_.lap(&StepProfile::solve_us);
  warm_start_available_ = false;
  if (!isAcceptable(outcome.solver.status)) {
    outcome.failure = FailureReason::solver_status;
    return outcome;
  }
  problem_.extractPlan(solution_.x, solution_.u, candidate_);
  if (!candidate_.isFinite()) {
    outcome.failure = FailureReason::non_finite;
    return outcome;
  }
  candidate_.setStartTime(time);
  std::swap(plan_, candidate_);
  warm_start_available_ = true;
  plan_solved_ = true;
  return outcome;
}

StepReport CmpccController::planStep(double time, const StateEstimate& estimate,
                                     const MpcState& predicted, bool warm) {
  StepReport attempt;
  MpcState initial = currentState(predicted, estimate, attempt.contouring_distance);
  if (settings_.envelope.enabled) applyEnvelope(initial);
  attempt.reference_time = initial(kAxisT);
  linearize(time, predicted(kAxisT), initial(kAxisT));
  TubeSummary tubes;
  if (cutter_) {
    if (!cutLocalCorridor(time, estimate.position, attempt.local)) {
      attempt.failure = FailureReason::no_local_corridor;
      return attempt;
    }
    const bool blocked = attempt.local.status == local::LocalCorridorStatus::blocked;
    // The clock restarts from the plan's t once the reference is free again: the time spent
    // stopped is not made up.
    if (clock_suspended_ && !blocked) clock_offset_ = initial(kAxisT) - time;
    clock_suspended_ = blocked;
    tubes = buildLocalTubes(time);
    attempt.local.moving_obstacle_rows = tubes.moving_obstacle_rows;
  } else {
    tubes = buildTubes();
  }
  attempt.stages_without_tube = tubes.stages_without_tube;
  attempt.polyhedron = tubes.polyhedron;
  const SolveOutcome outcome = solve(time, initial, warm);
  attempt.solver = outcome.solver;
  attempt.failure = outcome.failure;
  if (attempt.failure == FailureReason::none) {
    attempt.max_tube_slack = problem_.maxTubeSlack(solution_);
    attempt.binding_tube_stages = problem_.bindingTubeStages(solution_);
  }
  return attempt;
}

void CmpccController::applyEnvelope(MpcState& initial) {
  Eigen::Vector3d lower;
  Eigen::Vector3d upper;
  settings_.envelope.accelerationBounds(observer_.estimate(), settings_.mpc.acceleration_limit,
                                        lower, upper);
  problem_.setAccelerationBounds(lower, upper);
  // The plan starts from an acceleration the vehicle can have: one outside the new bounds (a
  // command the envelope cut, or bounds moved with the estimate) is brought to them, which also
  // keeps stage 1 reachable under the jerk bound (lower < 0 < upper).
  for (int axis = 0; axis < 3; ++axis) {
    double& acceleration = initial(3 * axis + 2);
    acceleration = std::clamp(acceleration, lower(axis), upper(axis));
  }
}

Eigen::Vector3d CmpccController::thrustSideAcceleration(double time) const {
  const PlanSample sample = plan_.sample(time);
  return sample.acceleration - plan_.disturbanceAcceleration();
}

Eigen::Vector3d CmpccController::advanceVehicleLag(double time) {
  Eigen::Vector3d deficit = Eigen::Vector3d::Zero();
  const double span = time - vehicle_lag_time_;
  if (!(span > 0.0)) return deficit;
  const int samples =
      std::clamp(static_cast<int>(std::ceil(span / kDeficitStep)), 1, kMaxDeficitSamples);
  const double step = span / samples;
  const Eigen::Vector3d& lag = settings_.acceleration_lag;
  const bool models_cut = modelsPositionLoopCut();
  for (int i = 0; i < samples; ++i) {
    // What the envelope took off the command over this sub-step (held at its midpoint): the
    // controller's own bound, or else, modelled only, the vehicle's position loop's.
    const PlanSample sample = plan_.sample(vehicle_lag_time_ + (i + 0.5) * step);
    Eigen::Vector3d cut = Eigen::Vector3d::Zero();
    if (sample.feedforward_limited) {
      cut = sample.feedforward_acceleration -
            (sample.acceleration + lag.cwiseProduct(sample.jerk) - plan_.disturbanceAcceleration());
    } else if (models_cut) {
      bool limited = false;
      const Eigen::Vector3d achieved =
          settings_.envelope.limit(sample.feedforward_acceleration, &limited);
      if (limited) cut = achieved - sample.feedforward_acceleration;
    }
    // e' = (cut - e) / T, exactly over the sub-step; its integral is the velocity lost.
    for (int axis = 0; axis < 3; ++axis) {
      double& error = vehicle_lag_error_(axis);
      if (lag(axis) > 0.0) {
        const double decay = std::exp(-step / lag(axis));
        deficit(axis) += cut(axis) * step + (error - cut(axis)) * lag(axis) * (1.0 - decay);
        error = cut(axis) + (error - cut(axis)) * decay;
      } else {
        deficit(axis) += cut(axis) * step;
        error = cut(axis);
      }
    }
  }
  vehicle_lag_time_ = time;
  return deficit;
}

void CmpccController::holdPosition(double time, const Eigen::Vector3d& position) {
  velocityPlan(time, position, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
}

bool CmpccController::escapeDirection(const Eigen::Vector3d& position,
                                      Eigen::Vector3d* away) const {
  const local::LocalCorridorSettings& cutter = cutter_->settings();
  const double clearance = cutter.robot_radius + cutter.min_overlap;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double weight = 0.0;
  for (std::size_t i = 0; i < cloud_.count; ++i) {
    const Eigen::Vector3d offset = position - cloud_[i];
    const double distance = offset.norm();
    if (!(distance < clearance) || distance == 0.0) continue;
    const double depth = clearance - distance;
    const Eigen::Vector2d horizontal = offset.head<2>();
    const double length = horizontal.norm();
    if (length == 0.0) continue;
    sum += depth * horizontal / length;
    weight += depth;
  }
  // Points all around (in a gap narrower than the clearance) leave no side to move to.
  if (!(weight > 0.0) || sum.norm() < kEscapeBalance * weight) return false;
  *away = Eigen::Vector3d(sum.x(), sum.y(), 0.0).normalized();
  return true;
}

void CmpccController::velocityPlan(double time, const Eigen::Vector3d& position,
                                   const Eigen::Vector3d& velocity, const Eigen::Vector3d& target) {
  const double reference_time = plan_.stateAt(time)(kAxisT);
  const double dt = plan_.dt();
  const int horizon = plan_.horizon();
  const double limit = settings_.mpc.acceleration_limit.minCoeff();
  const auto stagesFor = [&](const Eigen::Vector3d& change) {
    return std::max(1, static_cast<int>(std::ceil(change.norm() / (limit * dt))));
  };
  // Both phases on whole stages within the horizon (harder than the limit only where the
  // horizon is too short for them).
  const int to_target = std::min(stagesFor(target - velocity), horizon - 1);
  const int to_rest = std::min(stagesFor(target), horizon - to_target);
  const Eigen::Vector3d first = (target - velocity) / (to_target * dt);
  // 0 - target, not -target: a hold's accelerations stay +0 (a -0 would print as "-0").
  const Eigen::Vector3d second = (Eigen::Vector3d::Zero() - target) / (to_rest * dt);
  plan_.setStartTime(time);
  Eigen::Vector3d p = position;
  Eigen::Vector3d v = velocity;
  for (int k = 0; k <= horizon; ++k) {
    const Eigen::Vector3d a = k < to_target             ? first
                              : k < to_target + to_rest ? second
                                                        : Eigen::Vector3d::Zero();
    MpcState& state = plan_.state(k);
    state.setZero();
    for (int axis = 0; axis < 3; ++axis) {
      state(3 * axis) = p(axis);
      state(3 * axis + 1) = k < to_target + to_rest ? v(axis) : 0.0;
      state(3 * axis + 2) = a(axis);
    }
    state(kAxisT) = reference_time;
    p += v * dt + 0.5 * dt * dt * a;
    v += dt * a;
  }
  for (int k = 0; k < horizon; ++k) plan_.input(k).setZero();
  plan_solved_ = false;
}

bool CmpccController::odometryRateObserver() const {
  return settings_.disturbance_observer.enabled && settings_.disturbance_observer.odometry_rate;
}

bool CmpccController::modelsPositionLoopCut() const {
  return !settings_.envelope.enabled && settings_.envelope.model_vehicle_cut;
}

bool CmpccController::modelsVehicleLag() const {
  return settings_.envelope.enabled || modelsPositionLoopCut() || odometryRateObserver();
}

bool CmpccController::observe(double time, const StateEstimate& sample) {
  if (!odometryRateObserver()) return false;
  const double measured = std::isnan(sample.stamp) ? time : sample.stamp;
  if (!std::isfinite(measured) || !sample.position.allFinite() || !sample.velocity.allFinite()) {
    return false;
  }
  if (observed_.valid) {
    if (!(measured > observed_.time)) return false;
    if (sample.position == observed_.position &&
        observed_.velocity.norm() * (measured - observed_.time) > kFrozenMotion) {
      return false;
    }
  }
  ObservedSample next;
  next.valid = true;
  next.time = measured;
  next.position = sample.position;
  next.velocity = sample.velocity;
  bool updated = false;
  if (phase_ == ControllerPhase::solved) {
    const double plan_time = measured + observed_clock_offset_;
    const bool lag = initialized() && std::isfinite(vehicle_lag_time_);
    if (lag) observed_deficit_ += advanceVehicleLag(plan_time);
    const MpcState predicted = plan_.stateAt(plan_time);
    const Eigen::Vector3d predicted_velocity(predicted(kAxisX + 1), predicted(kAxisY + 1),
                                             predicted(kAxisZ + 1));
    next.error = sample.velocity - predicted_velocity - observed_deficit_;
    next.error_valid = true;
    if (observed_.error_valid) {
      const Eigen::Vector3d before = observer_.estimate();
      updated = observer_.updateSample(next.error - observed_.error, measured - observed_.time,
                                       settings_.mpc.dt);
      if (updated) {
        plan_.setDisturbanceAcceleration(observer_.estimate());
        // The thrust-side acceleration is continuous: the plan's a - d steps by the estimate's
        // change, the vehicle follows it through the lag.
        if (lag) vehicle_lag_error_ += observer_.estimate() - before;
      }
    }
  }
  observed_ = next;
  observed_since_step_ = observed_since_step_ || updated;
  return updated;
}

void CmpccController::rebaseObservedSample(double time, const StateEstimate& estimate,
                                           bool plan_from_estimate) {
  observed_since_step_ = false;
  if (!plan_from_estimate) {
    observed_.error_valid = false;
    return;
  }
  // The new plan starts at this estimate: the next sample's velocity error is counted from it.
  const bool stamped = std::isfinite(estimate.stamp);
  observed_clock_offset_ = stamped ? time - estimate.stamp : 0.0;
  observed_deficit_.setZero();
  const MpcState start = plan_.stateAt(time);
  observed_.valid = true;
  observed_.error_valid = true;
  observed_.time = stamped ? estimate.stamp : time;
  observed_.position = estimate.position;
  observed_.velocity = estimate.velocity;
  observed_.error =
      estimate.velocity - Eigen::Vector3d(start(kAxisX + 1), start(kAxisY + 1), start(kAxisZ + 1));
}

FailureReason CmpccController::checkEstimate(double time, const StateEstimate& estimate) const {
  if (!estimate.position.allFinite() || !estimate.velocity.allFinite() || !std::isfinite(time) ||
      std::isinf(estimate.stamp)) {
    return FailureReason::invalid_estimate;
  }
  // Without a stamp nothing says whether the estimate is new: it is used as it is.
  if (std::isnan(estimate.stamp)) return FailureReason::none;
  if (time - estimate.stamp > settings_.max_estimate_age) return FailureReason::stale_estimate;
  if (std::isnan(last_estimate_.stamp)) return FailureReason::none;
  if (estimate.stamp <= last_estimate_.stamp) return FailureReason::stale_estimate;
  // A new stamp on the same position: the vehicle moved by its velocity meanwhile, the
  // estimator's output did not.
  if (estimate.position == last_estimate_.position &&
      last_estimate_.velocity.norm() * (estimate.stamp - last_estimate_.stamp) > kFrozenMotion) {
    return FailureReason::frozen_estimate;
  }
  return FailureReason::none;
}

const TrajectoryPlan& CmpccController::step(double time, const StateEstimate& estimate) {
  const auto started = std::chrono::steady_clock::now();
  profiler_.start();
  ++statistics_.steps;
  StepReport report;

  // With the envelope the vehicle is modelled as following the bounded command through its
  // inner loop's lag (advanceVehicleLag): the velocity it could not gain under the plan flown
  // since the last step is taken out of the observer's residual.
  Eigen::Vector3d deficit = Eigen::Vector3d::Zero();
  Eigen::Vector3d previous_thrust_side = Eigen::Vector3d::Zero();
  // At odometry rate this step's estimate is one more sample (ignored when the flight stack
  // observed it already), taken before the lag model's bookkeeping of the step.
  const bool odometry_rate = odometryRateObserver();
  if (odometry_rate) observe(time, estimate);
  const bool track_vehicle_lag =
      modelsVehicleLag() && initialized() && std::isfinite(vehicle_lag_time_);
  if (track_vehicle_lag) {
    deficit = advanceVehicleLag(time);
    previous_thrust_side = thrustSideAcceleration(time);
  }
  const FailureReason estimate_failure = checkEstimate(time, estimate);
  const bool estimate_valid = estimate_failure == FailureReason::none;
  if (!estimate_valid) {
    report.failure = estimate_failure;
    ++statistics_.rejected_estimates;
  } else {
    last_estimate_ = estimate;
    if (phase_ == ControllerPhase::waiting_for_estimate) {
      initialize(time, estimate);
      phase_ = ControllerPhase::following_previous_plan;
    }
    const MpcState predicted = plan_.stateAt(time);
    bool disturbance_updated = false;
    if (phase_ == ControllerPhase::solved && !odometry_rate) {
      // The plan was solved from the previous measured state: where the vehicle's velocity
      // departs from its prediction measures the disturbance.
      Eigen::Vector3d predicted_velocity(predicted(kAxisX + 1), predicted(kAxisY + 1),
                                         predicted(kAxisZ + 1));
      // With the envelope: against what the vehicle could gain from the bounded command (zero
      // otherwise), so neither what the envelope cut nor the lag is read as a push.
      predicted_velocity += deficit;
      disturbance_updated =
          observer_.update(estimate.velocity, predicted_velocity, time - plan_.startTime());
    }
    report = planStep(time, estimate, predicted, true);
    report.disturbance_updated = disturbance_updated;
  }

  if (report.failure == FailureReason::none) {
    report.source = PlanSource::solved;
    phase_ = ControllerPhase::solved;
    consecutive_failures_ = 0;
  } else {
    if (estimate_valid && report.failure != FailureReason::no_local_corridor) {
      ++statistics_.failed_solves;
    }
    ++statistics_.fallbacks;
    ++consecutive_failures_;
    // Once stopped, keep the stop point: holding wherever the vehicle is at each failing step
    // would let it drift on at the speed it had.
    const bool stopped = phase_ == ControllerPhase::stopped;
    const Eigen::Vector3d stop_point =
        stopped || !estimate_valid ? plan_.sample(time).position : estimate.position;
    report.source = PlanSource::previous_plan;
    Eigen::Vector3d away;
    if (report.failure == FailureReason::no_local_corridor && estimate_valid &&
        settings_.local_escape_speed > 0.0 &&
        report.local.status == local::LocalCorridorStatus::blocked &&
        cutter_->blockedStage() == 0 && escapeDirection(estimate.position, &away)) {
      // Inside the clearance no corridor holds the vehicle, and holding still there is what a
      // moving obstacle runs into: away from the points, re-planned every step until a
      // corridor holds it again.
      ++statistics_.local_escape_steps;
      velocityPlan(time, estimate.position, estimate.velocity, settings_.local_escape_speed * away);
      report.source = PlanSource::escape;
      phase_ = ControllerPhase::stopped;
    } else if (report.failure == FailureReason::no_local_corridor) {
      // Nothing says where the points are: the previous plan may run into them.
      ++statistics_.stops;
      holdPosition(time, stop_point);
      report.source = PlanSource::stop;
      phase_ = ControllerPhase::stopped;
    } else if (estimate_valid && consecutive_failures_ > settings_.max_consecutive_failures) {
      // Re-initialise from the estimate alone: zero accelerations, t re-projected, cold start.
      ++statistics_.resets;
      const FailureReason first_failure = report.failure;
      const bool disturbance_updated = report.disturbance_updated;
      initialize(time, estimate);
      report = planStep(time, estimate, plan_.stateAt(time), false);
      report.disturbance_updated = disturbance_updated;
      if (report.failure == FailureReason::none) {
        report.source = PlanSource::reinitialized;
        phase_ = ControllerPhase::solved;
        consecutive_failures_ = 0;
      } else {
        ++statistics_.stops;
        holdPosition(time, stop_point);
        report.source = PlanSource::stop;
        phase_ = ControllerPhase::stopped;
      }
      if (report.failure == FailureReason::none) report.failure = first_failure;
    } else if (stopped || phase_ == ControllerPhase::waiting_for_estimate ||
               time > plan_.endTime()) {
      // Nothing left of the previous plan to follow.
      ++statistics_.stops;
      holdPosition(time, stop_point);
      report.source = PlanSource::stop;
      if (phase_ != ControllerPhase::waiting_for_estimate) phase_ = ControllerPhase::stopped;
    } else {
      phase_ = ControllerPhase::following_previous_plan;
    }
  }
  report.consecutive_failures = consecutive_failures_;
  if (report.local.used) {
    last_blocked_ = report.local.status == local::LocalCorridorStatus::blocked;
    if (report.failure == FailureReason::no_local_corridor) {
      ++statistics_.local_corridor_failures;
    } else if (report.local.status == local::LocalCorridorStatus::detoured) {
      ++statistics_.local_detoured_steps;
    } else if (last_blocked_) {
      ++statistics_.local_blocked_steps;
    }
  }
  plan_.setDisturbanceAcceleration(observer_.estimate());
  if (modelsVehicleLag() && initialized()) {
    // The vehicle's acceleration is continuous across plans: what the new plan starts from
    // differs from what it had by the change of plan and of estimate.
    if (track_vehicle_lag) {
      vehicle_lag_error_ += previous_thrust_side - thrustSideAcceleration(time);
    } else {
      vehicle_lag_error_.setZero();
    }
    vehicle_lag_time_ = time;
  }
  if (odometry_rate) {
    report.disturbance_updated = observed_since_step_;
    rebaseObservedSample(time, estimate, estimate_valid && phase_ == ControllerPhase::solved);
  }
  report.disturbance_estimate = observer_.estimate();
  report.step_time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - started).count();
  report_ = report;
  return plan_;
}

void CmpccController::replaceReference(const Trajectory& reference) {
  projector_ = ClosestPointProjector(reference, settings_.projection);
  tube_settings_.wrap_window = reference.isClosed();
  for (PolygonTube& tube : tubes_) tube.polyhedron = -1;
  warm_start_available_ = false;
  if (phase_ == ControllerPhase::waiting_for_estimate) return;
  // Re-project the plan's start onto the new reference (near its old t, which a replan of the
  // same track keeps close) and move the plan's re-timing by the difference: progress and its
  // rate carry over, so t does not jump.
  const MpcState& start = plan_.state(0);
  const double old_t = start(kAxisT);
  const Projection projection =
      projector_.project(Eigen::Vector3d(start(kAxisX), start(kAxisY), start(kAxisZ)), old_t);
  const double offset = reference.lapOffset(projection.t, old_t);
  for (int k = 0; k <= plan_.horizon(); ++k) plan_.state(k)(kAxisT) += offset;
  clock_offset_ += offset;
}

void CmpccController::replaceCorridor(const Corridor& corridor) {
  FaceHandovers handovers = handoversOf(nonEmpty(corridor), settings_);
  const int capacity = tubeCapacity(corridor, handovers, settings_);
  corridor_ = corridor;
  handovers_ = std::move(handovers);
  if (capacity > problem_.tubeRowCapacity()) {
    problem_ = ContouringProblem(settings_.mpc, capacity);
    workspace_ = IpmWorkspace(problem_.qp().dims);
    solution_ = OcpQpSolution(problem_.qp().dims);
    warm_start_available_ = false;
  }
  for (PolygonTube& tube : tubes_) tube.polyhedron = -1;
  std::fill(global_hints_.begin(), global_hints_.end(), -1);
}

}  // namespace cmpcc
