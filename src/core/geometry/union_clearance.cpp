#include "cmpcc/geometry/union_clearance.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace cmpcc {

void UnionClearanceSettings::validate() const {
  if (!(std::isfinite(tolerance) && tolerance > 0.0)) {
    std::ostringstream message;
    message << "UnionClearanceSettings: tolerance must be positive and finite (got " << tolerance
            << ")";
    throw std::invalid_argument(message.str());
  }
}

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Polyhedra combined exactly around one point; more within reach make the result a lower bound.
constexpr std::size_t kMaxPolyhedra = 8;
// Branch-and-bound nodes before giving up on the exact value (a corridor chain needs tens).
constexpr long kMaxNodes = 200000;
// m. A candidate point may violate a constraint by this much (rounding of the plane solves).
constexpr double kFeasibility = 1e-10;

// { x : a . x >= b }, |a| = 1: the outer side of face `face` of polyhedron `polyhedron`.
struct HalfSpace {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  double b = 0.0;
  std::size_t polyhedron = 0;
  Eigen::Index face = 0;
};

struct Projection {
  double distance = kInfinity;  // infinite: the set is empty
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  int active[3] = {-1, -1, -1};  // indices into the constraint list, -1 unused
};

// Euclidean projection of p onto { x : a_c . x >= b_c + shift, c < count }. The projection is
// the foot of p on the affine hull of at most three of the constraints with linearly
// independent normals (the KKT multipliers can be reduced to such a set, Caratheodory), and
// every feasible candidate is at least as far from p as the projection: so the nearest
// feasible candidate over all such sets is the projection. Empty set: distance infinite.
Projection project(const HalfSpace* h, int count, const Eigen::Vector3d& p, double shift) {
  Projection best;
  auto consider = [&](const Eigen::Vector3d& x, int i, int j, int l) {
    const double distance = (x - p).norm();
    if (distance >= best.distance) return;
    for (int c = 0; c < count; ++c) {
      if (h[c].a.dot(x) < h[c].b + shift - kFeasibility) return;
    }
    best.distance = distance;
    best.x = x;
    best.active[0] = i;
    best.active[1] = j;
    best.active[2] = l;
  };
  consider(p, -1, -1, -1);
  if (best.distance == 0.0) return best;
  for (int i = 0; i < count; ++i) {
    const double r = h[i].b + shift - h[i].a.dot(p);
    consider(p + r * h[i].a, i, -1, -1);
  }
  for (int i = 0; i < count; ++i) {
    for (int j = i + 1; j < count; ++j) {
      const double c = h[i].a.dot(h[j].a);
      const double det = 1.0 - c * c;
      if (det < 1e-12) continue;  // parallel planes: a single one or none is active
      const double ri = h[i].b + shift - h[i].a.dot(p);
      const double rj = h[j].b + shift - h[j].a.dot(p);
      const double li = (ri - c * rj) / det;
      const double lj = (rj - c * ri) / det;
      consider(p + li * h[i].a + lj * h[j].a, i, j, -1);
    }
  }
  for (int i = 0; i < count; ++i) {
    for (int j = i + 1; j < count; ++j) {
      for (int l = j + 1; l < count; ++l) {
        const Eigen::Vector3d jl = h[j].a.cross(h[l].a);
        const double det = h[i].a.dot(jl);
        if (std::abs(det) < 1e-9) continue;  // no single point: a smaller set is active
        // The point on all three planes (Cramer's rule).
        const Eigen::Vector3d x = ((h[i].b + shift) * jl + (h[j].b + shift) * h[l].a.cross(h[i].a) +
                                   (h[l].b + shift) * h[i].a.cross(h[j].a)) /
                                  det;
        consider(x, i, j, l);
      }
    }
  }
  return best;
}

// s >= 0 at which the ray p + s u leaves the union of the polyhedra grown by `tolerance` (every
// offset d + tolerance): the ray's stretches inside them are merged from s = 0 on. An upper
// bound on the clearance: just beyond it the ray is more than `tolerance` outside some face of
// every polyhedron, so it is in a cell that holds a ball of radius `tolerance`.
double rayExit(const Corridor& corridor, const Eigen::Vector3d& p, const Eigen::Vector3d& u,
               double tolerance, std::vector<std::pair<double, double>>& intervals) {
  intervals.clear();
  for (const Polyhedron& polyhedron : corridor.polyhedra()) {
    double lo = -kInfinity;
    double hi = kInfinity;
    for (Eigen::Index f = 0; f < polyhedron.faceCount(); ++f) {
      const double rate = polyhedron.normal(f).dot(u);
      const double slack = polyhedron.offset(f) + tolerance - polyhedron.normal(f).dot(p);
      if (rate > 0.0) {
        hi = std::min(hi, slack / rate);
      } else if (rate < 0.0) {
        lo = std::max(lo, slack / rate);
      } else if (slack < 0.0) {
        hi = -kInfinity;
      }
    }
    if (lo <= hi && hi >= 0.0) intervals.emplace_back(lo, hi);
  }
  std::sort(intervals.begin(), intervals.end());
  double reach = 0.0;
  for (const auto& [lo, hi] : intervals) {
    if (lo > reach) break;
    reach = std::max(reach, hi);
  }
  return reach;
}

// Branch and bound over the cells of the union's outside. The outside of the union is the
// intersection over polyhedra of (the union of each one's outer face half-spaces): so it is
// the union of the "cells" that pick one outer half-space per polyhedron, and the clearance is
// the smallest distance from p to a cell. Only polyhedra and faces within `reach` of p can
// matter; a partial choice's distance bounds every completion from below.
class CellSearch {
 public:
  CellSearch(const Eigen::Vector3d& p, double tolerance, double reach)
      : p_(p), tolerance_(tolerance), best_(reach) {}

  // The candidate outer half-spaces of one more polyhedron (sorted nearest first).
  void addPolyhedron(std::vector<HalfSpace> faces) { candidates_.push_back(std::move(faces)); }

  // False when the node limit stopped the search.
  bool run() {
    if (!candidates_.empty()) descend(0);
    return nodes_ <= kMaxNodes;
  }
  bool found() const { return found_; }
  double distance() const { return best_; }
  const Projection& projection() const { return best_projection_; }
  const HalfSpace& chosen(int index) const { return best_chosen_[static_cast<std::size_t>(index)]; }

 private:
  void descend(std::size_t level) {
    if (level >= kMaxPolyhedra) return;
    for (const HalfSpace& face : candidates_[level]) {
      if (++nodes_ > kMaxNodes) return;
      chosen_[level] = face;
      const int count = static_cast<int>(level) + 1;
      // A cell without a ball of radius `tolerance` is a slit between coinciding faces.
      if (!std::isfinite(project(chosen_.data(), count, p_, tolerance_).distance)) continue;
      const Projection projection = project(chosen_.data(), count, p_, 0.0);
      if (!(projection.distance < best_)) continue;
      if (level + 1 < candidates_.size()) {
        descend(level + 1);
        continue;
      }
      found_ = true;
      best_ = projection.distance;
      best_projection_ = projection;
      best_chosen_ = chosen_;
    }
  }

  Eigen::Vector3d p_;
  double tolerance_;
  double best_;
  bool found_ = false;
  long nodes_ = 0;
  std::vector<std::vector<HalfSpace>> candidates_;
  std::array<HalfSpace, kMaxPolyhedra> chosen_;
  std::array<HalfSpace, kMaxPolyhedra> best_chosen_;
  Projection best_projection_;
};

// Exact distance from p to a polyhedron (0 inside), by the same projection.
Projection projectOnto(const Polyhedron& polyhedron, std::size_t index, const Eigen::Vector3d& p,
                       std::vector<HalfSpace>& scratch) {
  scratch.clear();
  for (Eigen::Index f = 0; f < polyhedron.faceCount(); ++f) {
    scratch.push_back({-polyhedron.normal(f), -polyhedron.offset(f), index, f});
  }
  return project(scratch.data(), static_cast<int>(scratch.size()), p, 0.0);
}

UnionClearance outsideClearance(const Corridor& corridor, const Eigen::Vector3d& p) {
  // Nearest polyhedron: its largest face violation bounds the distance from below, so visit
  // them by that bound and stop once it exceeds the best distance found.
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t i = 0; i < corridor.size(); ++i) {
    order.emplace_back(corridor.polyhedron(i).signedDistance(p), i);
  }
  std::sort(order.begin(), order.end());
  UnionClearance result;
  result.inside = false;
  double best = kInfinity;
  std::vector<HalfSpace> scratch;
  for (const auto& [bound, i] : order) {
    if (bound >= best) break;
    const Projection projection = projectOnto(corridor.polyhedron(i), i, p, scratch);
    if (projection.distance < best) {
      best = projection.distance;
      result.polyhedron = i;
      result.nearest = projection.x;
      result.face = projection.active[0] >= 0
                        ? scratch[static_cast<std::size_t>(projection.active[0])].face
                        : -1;
    }
  }
  result.clearance = -best;
  return result;
}

}  // namespace

UnionClearance unionClearance(const Corridor& corridor, const Eigen::Vector3d& point,
                              const UnionClearanceSettings& settings) {
  settings.validate();
  if (corridor.empty()) throw std::invalid_argument("unionClearance: the corridor is empty");
  const double tolerance = settings.tolerance;

  // The best single polyhedron: B(p, lower) lies inside it, so lower bounds the clearance.
  std::size_t deepest = 0;
  double lower = -kInfinity;
  for (std::size_t i = 0; i < corridor.size(); ++i) {
    const double depth = -corridor.polyhedron(i).signedDistance(point);
    if (depth > lower) {
      lower = depth;
      deepest = i;
    }
  }
  if (lower < -tolerance) return outsideClearance(corridor, point);

  UnionClearance result;
  result.inside = true;
  const Polyhedron& home = corridor.polyhedron(deepest);
  auto fallBack = [&] {
    // The single-polyhedron bound, from its nearest face.
    result.clearance = std::max(lower, 0.0);
    result.exact = false;
    result.polyhedron = deepest;
    Eigen::Index face = 0;
    for (Eigen::Index f = 1; f < home.faceCount(); ++f) {
      if (home.offset(f) - home.normal(f).dot(point) <
          home.offset(face) - home.normal(face).dot(point))
        face = f;
    }
    result.face = face;
    result.nearest = point + (home.offset(face) - home.normal(face).dot(point)) * home.normal(face);
    return result;
  };

  // Upper bound: where rays along the axes and the home polyhedron's normals leave the union.
  std::vector<std::pair<double, double>> intervals;
  double upper = kInfinity;
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      upper = std::min(upper, rayExit(corridor, point, sign * Eigen::Vector3d::Unit(axis),
                                      tolerance, intervals));
    }
  }
  for (Eigen::Index f = 0; f < home.faceCount(); ++f) {
    upper = std::min(upper, rayExit(corridor, point, home.normal(f), tolerance, intervals));
  }
  // Anything at least this far from p cannot be nearer than the ray's exit.
  const double reach = upper + tolerance;

  // The polyhedra that come within reach (their largest violation bounds their distance from
  // below), deepest first; and of each, the faces whose outer side comes within reach.
  std::vector<std::pair<double, std::size_t>> near;
  for (std::size_t i = 0; i < corridor.size(); ++i) {
    const double bound = corridor.polyhedron(i).signedDistance(point);
    if (bound < reach) near.emplace_back(bound, i);
  }
  std::sort(near.begin(), near.end());
  const bool capped = near.size() > kMaxPolyhedra;
  // Leaving polyhedra out only enlarges the cells: the result stays a lower bound.
  if (capped) near.resize(kMaxPolyhedra);
  CellSearch search(point, tolerance, reach);
  for (const auto& [bound, i] : near) {
    const Polyhedron& polyhedron = corridor.polyhedron(i);
    std::vector<std::pair<double, Eigen::Index>> faces;
    for (Eigen::Index f = 0; f < polyhedron.faceCount(); ++f) {
      const double slack = polyhedron.offset(f) - polyhedron.normal(f).dot(point);
      if (slack < reach) faces.emplace_back(slack, f);
    }
    // No face within reach: this polyhedron holds B(p, reach), so the ray bound is the value.
    if (faces.empty()) return fallBack();
    std::sort(faces.begin(), faces.end());
    std::vector<HalfSpace> halfSpaces;
    for (const auto& [slack, f] : faces) {
      halfSpaces.push_back({polyhedron.normal(f), polyhedron.offset(f), i, f});
    }
    search.addPolyhedron(std::move(halfSpaces));
  }
  if (!search.run() || !search.found()) return fallBack();

  result.clearance = std::max(search.distance(), std::max(lower, 0.0));
  result.exact = !capped;
  result.nearest = search.projection().x;
  // Report the active face of a polyhedron that contains the point, if one is active.
  result.polyhedron = deepest;
  result.face = -1;
  bool reported = false;
  for (int k : search.projection().active) {
    if (k < 0) continue;
    const HalfSpace& face = search.chosen(k);
    const bool contains = corridor.polyhedron(face.polyhedron).contains(point, tolerance);
    if (!reported || contains) {
      result.polyhedron = face.polyhedron;
      result.face = face.face;
      reported = true;
      if (contains) break;
    }
  }
  return result;
}

}  // namespace cmpcc
