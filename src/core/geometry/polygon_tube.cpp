#include "cmpcc/geometry/polygon_tube.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cmpcc {

namespace {

constexpr int kMaxFaces = PolygonTube::kMaxFaces;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// The normal plane at p: unit tangent and the in-plane basis.
struct Frame {
  Eigen::Vector3d p;
  Eigen::Vector3d tau;
  Eigen::Vector3d e1;
  Eigen::Vector3d e2;
};

void clearRows(PolygonTube& out) {
  out.C.resize(0, 3);
  out.b.resize(0);
  out.faces.resize(0);
  out.vertices.resize(0, 3);
  out.vertices2.resize(0, 2);
  out.area = 0.0;
}

void reset(PolygonTube& out, TubeStatus status) {
  clearRows(out);
  out.status = status;
  out.signed_distance = 0.0;
  out.polyhedron = -1;
  out.handover = -1;
}

/// Checks the inputs and builds the frame; on failure returns the status to report.
bool makeFrame(const Eigen::Vector3d& point, const Eigen::Vector3d& tangent,
               const TubeSettings& settings, Frame& frame, TubeStatus& status) {
  if (settings.invalidField() != nullptr) {
    status = TubeStatus::invalid_settings;
    return false;
  }
  if (!point.allFinite() || !tangent.allFinite()) {
    status = TubeStatus::non_finite_input;
    return false;
  }
  // Scaling by the largest component first keeps tiny (1e-200) and huge tangents from
  // underflowing or overflowing in the squared norm.
  const double scale = tangent.cwiseAbs().maxCoeff();
  if (scale == 0.0) {
    status = TubeStatus::zero_tangent;
    return false;
  }
  frame.p = point;
  frame.tau = (tangent / scale).normalized();
  int axis = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(frame.tau(k)) < std::abs(frame.tau(axis))) {
      axis = k;
    }
  }
  // The least aligned axis makes |tau x axis| >= sqrt(2/3): the basis is always well
  // conditioned.
  frame.e1 = frame.tau.cross(Eigen::Vector3d::Unit(axis)).normalized();
  frame.e2 = frame.tau.cross(frame.e1);
  status = TubeStatus::ok;
  return true;
}

double signedDistanceOf(const Polyhedron& polyhedron, const Eigen::Vector3d& point) {
  const Polyhedron::Normals& normals = polyhedron.normals();
  const Eigen::VectorXd& offsets = polyhedron.offsets();
  double distance = -kInf;
  for (Eigen::Index face = 0; face < normals.rows(); ++face) {
    const double value = normals(face, 0) * point(0) + normals(face, 1) * point(1) +
                         normals(face, 2) * point(2) - offsets(face);
    distance = value > distance ? value : distance;
  }
  return distance;
}

/// Cheap monotone stand-in for atan2 of a unit vector, in [0, 4): orders the edges by the
/// angle of their outward normal counter-clockwise from e1.
double pseudoAngle(double x, double y) { return y >= 0.0 ? 1.0 - x : 3.0 + x; }

/// Slice of one polyhedron (face count already checked) into `out`.
///
/// In plane coordinates q = (x, y), pos = p + x e1 + y e2, face (n, d) reads
/// a . q <= c with a = (n.e1, n.e2), |a| = |m|, c = d - n.p. Each line is normalised to
/// unit normal u and offset h = c/|a|. Instead of clipping a polygon incrementally (which
/// accumulates error), every line is intersected with all others: the points of line i that
/// satisfy every other half-plane form an interval [lo, hi] along the direction
/// t = (-u_y, u_x); it is an edge of the slice when its length exceeds edge_tolerance. Each
/// vertex is then the intersection of two input lines, computed from the input directly.
TubeStatus sliceInto(const Polyhedron& polyhedron, const Frame& frame, const TubeSettings& settings,
                     PolygonTube& out) {
  const Polyhedron::Normals& normals = polyhedron.normals();
  const Eigen::VectorXd& offsets = polyhedron.offsets();
  const int faceCount = static_cast<int>(normals.rows());

  double ux[kMaxFaces];
  double uy[kMaxFaces];
  double h[kMaxFaces];
  int lineFace[kMaxFaces];
  int lines = 0;
  bool infeasible = false;
  double distance = -kInf;
  // The three products of every face first, a column of the normals at a time (contiguous,
  // vectorised), summed in the order of Vector3d::dot: (n0 m0 + n1 m1) + n2 m2.
  double offset[kMaxFaces];
  double along1[kMaxFaces];
  double along2[kMaxFaces];
  {
    const double* n0 = normals.data();
    const double* n1 = n0 + faceCount;
    const double* n2 = n1 + faceCount;
    const double* d = offsets.data();
    const Eigen::Vector3d &p = frame.p, &e1 = frame.e1, &e2 = frame.e2;
    for (int face = 0; face < faceCount; ++face) {
      offset[face] = d[face] - ((n0[face] * p(0) + n1[face] * p(1)) + n2[face] * p(2));
      along1[face] = (n0[face] * e1(0) + n1[face] * e1(1)) + n2[face] * e1(2);
      along2[face] = (n0[face] * e2(0) + n1[face] * e2(1)) + n2[face] * e2(2);
    }
  }
  for (int face = 0; face < faceCount; ++face) {
    const double c = offset[face];
    distance = -c > distance ? -c : distance;
    const double ax = along1[face];
    const double ay = along2[face];
    const double length = std::sqrt(ax * ax + ay * ay);
    if (length <= settings.parallel_tolerance) {
      // The face is (nearly) the normal plane itself: on the plane its constraint is
      // 0 <= c, vacuous or infeasible; never divide by the tiny |m|.
      if (c < -settings.containment_tolerance) {
        infeasible = true;
      }
      continue;
    }
    ux[lines] = ax / length;
    uy[lines] = ay / length;
    h[lines] = c / length;
    lineFace[lines] = face;
    ++lines;
  }

  clearRows(out);
  out.handover = -1;
  out.signed_distance = distance;
  out.point = frame.p;
  out.tangent = frame.tau;
  out.e1 = frame.e1;
  out.e2 = frame.e2;
  const bool outside = distance > settings.containment_tolerance;
  out.status = outside ? TubeStatus::outside : TubeStatus::ok;

  double lo[kMaxFaces];
  double key[kMaxFaces];
  int edge[kMaxFaces];
  int edges = 0;
  bool unbounded = false;
  const double parallel = settings.parallel_tolerance;
  const double minLength = settings.edge_tolerance;
  for (int i = 0; i < lines && !infeasible; ++i) {
    double low = -kInf;
    double high = kInf;
    bool keep = true;
    // Line i's numbers in registers: through the arrays the compiler reloaded them for every j.
    const double uxi = ux[i], uyi = uy[i], hi = h[i];
    for (int j = 0; j < lines; ++j) {
      if (j == i) {
        continue;
      }
      const double den = uxi * uy[j] - uyi * ux[j];
      const double cosine = uxi * ux[j] + uyi * uy[j];
      if (std::abs(den) <= parallel) {
        if (cosine > 0.0) {
          // Same direction: only the tightest line survives; exact comparison with the
          // index as tie-break is a strict total order, so exactly one of a group of
          // duplicates is kept.
          if (h[j] < hi || (h[j] == hi && j < i)) {
            keep = false;
            break;
          }
        } else if (hi + h[j] < -minLength) {
          // Opposite directions with the slab between them empty.
          infeasible = true;
          keep = false;
          break;
        }
        continue;
      }
      const double s = (h[j] - hi * cosine) / den;
      if (den > 0.0) {
        high = s < high ? s : high;
      } else {
        low = s > low ? s : low;
      }
      if (high - low <= minLength) {
        keep = false;
        break;
      }
    }
    if (!keep) {
      continue;
    }
    if (std::isinf(low) || std::isinf(high)) {
      unbounded = true;
    }
    lo[edges] = low;
    key[edges] = pseudoAngle(ux[i], uy[i]);
    edge[edges] = i;
    ++edges;
  }

  if (infeasible) {
    return out.status = outside ? TubeStatus::outside : TubeStatus::empty_slice;
  }
  if (unbounded || lines == 0) {
    return out.status = outside ? TubeStatus::outside : TubeStatus::unbounded_slice;
  }
  if (edges < 3) {
    return out.status = outside ? TubeStatus::outside : TubeStatus::empty_slice;
  }

  // Insertion sort: at most kMaxFaces entries, usually fewer than a dozen, and no allocation.
  int order[kMaxFaces];
  for (int k = 0; k < edges; ++k) {
    int pos = k;
    while (pos > 0 && key[order[pos - 1]] > key[k]) {
      order[pos] = order[pos - 1];
      --pos;
    }
    order[pos] = k;
  }

  out.C.resize(edges, 3);
  out.b.resize(edges);
  out.faces.resize(edges);
  out.vertices.resize(edges, 3);
  out.vertices2.resize(edges, 2);
  for (int k = 0; k < edges; ++k) {
    const int e = order[k];
    const int i = edge[e];
    const Eigen::Vector3d row = ux[i] * frame.e1 + uy[i] * frame.e2;
    out.C.row(k) = row.transpose();
    // Same as (d - (n.tau)(tau.p))/|m|, written so the 3-D row and the 2-D line agree exactly.
    out.b(k) = row.dot(frame.p) + h[i];
    out.faces(k) = lineFace[i];
    const double x = h[i] * ux[i] - lo[e] * uy[i];
    const double y = h[i] * uy[i] + lo[e] * ux[i];
    out.vertices2(k, 0) = x;
    out.vertices2(k, 1) = y;
    out.vertices.row(k) = (frame.p + x * frame.e1 + y * frame.e2).transpose();
  }
  double twiceArea = 0.0;
  for (int k = 0; k < edges; ++k) {
    const int next = k + 1 == edges ? 0 : k + 1;
    twiceArea +=
        out.vertices2(k, 0) * out.vertices2(next, 1) - out.vertices2(k, 1) * out.vertices2(next, 0);
  }
  out.area = 0.5 * twiceArea;
  return out.status;
}

}  // namespace

const char* toString(TubeStatus status) {
  switch (status) {
    case TubeStatus::ok:
      return "ok";
    case TubeStatus::outside:
      return "the point is outside the polyhedron (or every polyhedron of the corridor)";
    case TubeStatus::empty_slice:
      return "the normal plane only touches the polyhedron: the slice has no interior";
    case TubeStatus::unbounded_slice:
      return "the slice is unbounded (unbounded polyhedron)";
    case TubeStatus::zero_tangent:
      return "the tangent is the zero vector";
    case TubeStatus::non_finite_input:
      return "the point or the tangent is not finite";
    case TubeStatus::too_many_faces:
      return "a polyhedron has more faces than PolygonTube::kMaxFaces";
    case TubeStatus::empty_corridor:
      return "the corridor has no polyhedra";
    case TubeStatus::invalid_settings:
      return "invalid tube settings (see TubeSettings::validate)";
  }
  return "unknown tube status";
}

namespace {

using S = TubeSettings;

constexpr SettingField<S> kTubeFields[] = {
    realSetting<S>("containment_tolerance", &S::containment_tolerance, "m", closedRange(0.0, 1.0),
                   "A point counts as inside a polyhedron when no face is violated by more "
                   "than this."),
    realSetting<S>("parallel_tolerance", &S::parallel_tolerance, "", openAboveRange(0.0, 1.0),
                   "A face whose normal is within this sine of the tangent is parallel to the "
                   "normal plane (and two slice lines this close in angle are parallel)."),
    realSetting<S>("edge_tolerance", &S::edge_tolerance, "m", closedRange(0.0, 1.0),
                   "Slice edges not longer than this are dropped (a face touching the slice at "
                   "a vertex, or a duplicate line)."),
    integerSetting<S>("window", &S::window, closedRange(0, 1000),
                      "Corridor search with a hint: the polyhedra within this many of the hint "
                      "are tried first."),
    flagSetting<S>("wrap_window", &S::wrap_window,
                   "Corridor search with a hint: the window wraps around the ends (closed-loop "
                   "corridors); the controller sets it from whether the reference is closed."),
    flagSetting<S>("fallback_to_nearest", &S::fallback_to_nearest,
                   "When the point is outside every polyhedron, use the tube of the nearest "
                   "one (status outside) instead of no rows."),
    flagSetting<S>("face_handovers", &S::face_handovers,
                   "Where consecutive polyhedra only touch (a shared face, no overlap), also "
                   "try the bridge through the shared face and keep the slice that leaves the "
                   "reference the most of the margin; off: the polyhedra's slices alone."),
};

}  // namespace

SettingFields<TubeSettings> tubeSettingFields() {
  return {kTubeFields, sizeof(kTubeFields) / sizeof(kTubeFields[0])};
}

const char* TubeSettings::invalidField() const {
  const SettingField<TubeSettings>* field = firstInvalidSettingField(tubeSettingFields(), *this);
  return field == nullptr ? nullptr : field->description.key;
}

void TubeSettings::validate() const {
  checkSettingFields(tubeSettingFields(), *this, "TubeSettings.");
}

TubeStatus buildTube(const Polyhedron& polyhedron, const Eigen::Vector3d& point,
                     const Eigen::Vector3d& tangent, PolygonTube& out,
                     const TubeSettings& settings) {
  Frame frame;
  TubeStatus status;
  if (!makeFrame(point, tangent, settings, frame, status)) {
    reset(out, status);
    return status;
  }
  if (polyhedron.faceCount() > kMaxFaces) {
    reset(out, TubeStatus::too_many_faces);
    return out.status;
  }
  out.polyhedron = -1;
  return sliceInto(polyhedron, frame, settings, out);
}

namespace {

/// Running choice among candidate polyhedra; two buffers (the caller's output and a stack
/// scratch) alternate so that a better candidate never needs a copy until the very end.
class Selection {
 public:
  Selection(const Corridor& corridor, const Frame& frame, const TubeSettings& settings,
            PolygonTube& out, PolygonTube& scratch)
      : corridor_(corridor),
        frame_(frame),
        settings_(settings),
        candidate_(&out),
        spare_(&scratch) {}

  void visit(int index) {
    const Polyhedron& polyhedron = corridor_.polyhedron(static_cast<std::size_t>(index));
    const double distance = signedDistanceOf(polyhedron, frame_.p);
    if (distance < nearest_distance_ || (distance == nearest_distance_ && index < nearest_)) {
      nearest_distance_ = distance;
      nearest_ = index;
    }
    if (!(distance <= settings_.containment_tolerance)) {
      return;
    }
    sliceInto(polyhedron, frame_, settings_, *candidate_);
    candidate_->polyhedron = index;
    if (better(*candidate_)) {
      best_ = candidate_;
      candidate_ = spare_;
      spare_ = best_;
    }
  }

  bool foundUsable() const { return best_ != nullptr && best_->status == TubeStatus::ok; }
  void forget() { best_ = nullptr; }
  const PolygonTube* best() const { return best_; }
  int nearest() const { return nearest_; }
  double nearestDistance() const { return nearest_distance_; }

 private:
  bool better(const PolygonTube& candidate) const {
    if (best_ == nullptr) {
      return true;
    }
    const bool candidateOk = candidate.status == TubeStatus::ok;
    const bool bestOk = best_->status == TubeStatus::ok;
    if (candidateOk != bestOk) {
      return candidateOk;
    }
    if (!candidateOk) {
      return candidate.polyhedron < best_->polyhedron;
    }
    return candidate.area > best_->area ||
           (candidate.area == best_->area && candidate.polyhedron < best_->polyhedron);
  }

  const Corridor& corridor_;
  const Frame& frame_;
  const TubeSettings& settings_;
  PolygonTube* candidate_;
  PolygonTube* spare_;
  PolygonTube* best_ = nullptr;
  int nearest_ = -1;
  double nearest_distance_ = kInf;
};

}  // namespace

TubeStatus buildTube(const Corridor& corridor, const Eigen::Vector3d& point,
                     const Eigen::Vector3d& tangent, PolygonTube& out, const TubeSettings& settings,
                     int hint) {
  Frame frame;
  TubeStatus status;
  if (!makeFrame(point, tangent, settings, frame, status)) {
    reset(out, status);
    return status;
  }
  if (corridor.empty()) {
    reset(out, TubeStatus::empty_corridor);
    return out.status;
  }
  if (corridor.maxFaceCount() > kMaxFaces) {
    reset(out, TubeStatus::too_many_faces);
    return out.status;
  }

  const int size = static_cast<int>(corridor.size());
  PolygonTube scratch;
  Selection selection(corridor, frame, settings, out, scratch);
  const bool hinted = hint >= 0 && hint < size;
  if (hinted) {
    const int window = settings.window;
    if (settings.wrap_window && 2 * window + 1 >= size) {
      for (int index = 0; index < size; ++index) {
        selection.visit(index);
      }
    } else if (settings.wrap_window) {
      for (int offset = -window; offset <= window; ++offset) {
        selection.visit(((hint + offset) % size + size) % size);
      }
    } else {
      const int first = hint - window < 0 ? 0 : hint - window;
      const int last = hint + window >= size ? size - 1 : hint + window;
      for (int index = first; index <= last; ++index) {
        selection.visit(index);
      }
    }
  }
  if (!selection.foundUsable()) {
    selection.forget();
    for (int index = 0; index < size; ++index) {
      selection.visit(index);
    }
  }

  if (selection.best() != nullptr) {
    if (selection.best() != &out) {
      out = *selection.best();
    }
    return out.status;
  }
  const int nearest = selection.nearest();
  if (settings.fallback_to_nearest) {
    sliceInto(corridor.polyhedron(static_cast<std::size_t>(nearest)), frame, settings, out);
  } else {
    clearRows(out);
    out.point = frame.p;
    out.tangent = frame.tau;
    out.e1 = frame.e1;
    out.e2 = frame.e2;
    out.signed_distance = selection.nearestDistance();
  }
  out.status = TubeStatus::outside;
  out.polyhedron = nearest;
  return out.status;
}

namespace {

/// Room the slice leaves p: the distance to its nearest edge (negative outside), at most
/// `margin`. -inf without a usable slice.
double roomAt(const PolygonTube& tube, double margin) {
  if (tube.status != TubeStatus::ok || !tube.hasRows()) return -kInf;
  double room = margin;
  for (int row = 0; row < tube.rowCount(); ++row) {
    const double distance = tube.b(row) - tube.C.row(row).dot(tube.point);
    room = distance < room ? distance : room;
  }
  return room;
}

}  // namespace

TubeStatus buildTube(const Corridor& corridor, const FaceHandovers& handovers,
                     const Eigen::Vector3d& point, const Eigen::Vector3d& tangent, PolygonTube& out,
                     const TubeSettings& settings, int hint, double margin) {
  buildTube(corridor, point, tangent, out, settings, hint);
  out.handover = -1;
  const int chosen = out.polyhedron;
  if (!settings.face_handovers || handovers.empty() || chosen < 0 ||
      out.status == TubeStatus::outside) {
    return out.status;
  }
  const double cap = margin > 0.0 ? margin : 0.0;
  double best_room = roomAt(out, cap);
  // A slice that leaves p the whole margin is as good as any: no bridge is needed (nor sliced).
  if (best_room >= cap) return out.status;
  double best_area = out.area;
  // The bridges are cut by the same normal plane: the chosen slice's frame.
  PolygonTube bridge_tube;
  PolygonTube best_bridge;
  int best = -1;
  Frame frame{out.point, out.tangent, out.e1, out.e2};
  for (int index = 0; index < static_cast<int>(handovers.handovers.size()); ++index) {
    const FaceHandover& handover = handovers.handovers[static_cast<std::size_t>(index)];
    if (handover.first != chosen && handover.second != chosen) continue;
    if (!(signedDistanceOf(handover.bridge, frame.p) <= settings.containment_tolerance)) continue;
    if (handover.bridge.faceCount() > kMaxFaces) continue;
    sliceInto(handover.bridge, frame, settings, bridge_tube);
    const double room = roomAt(bridge_tube, cap);
    if (room > best_room || (room == best_room && bridge_tube.area > best_area)) {
      best_room = room;
      best_area = bridge_tube.area;
      best = index;
      best_bridge = bridge_tube;
    }
  }
  if (best < 0) return out.status;
  const FaceHandover& handover = handovers.handovers[static_cast<std::size_t>(best)];
  out = best_bridge;
  out.handover = best;
  const Polyhedron& first = corridor.polyhedron(static_cast<std::size_t>(handover.first));
  out.polyhedron = signedDistanceOf(first, frame.p) <= settings.containment_tolerance
                       ? handover.first
                       : handover.second;
  return out.status;
}

}  // namespace cmpcc
