#include "cmpcc/local/local_corridor_cutter.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace cmpcc::local {
namespace {

// A plane is put this far (m) before robot_radius from its point, so that rounding in n . p - d
// cannot bring the point back within the radius.
constexpr double kPlaneSlack = 1e-9;
// The four halvings of max_half_size a single segment's polyhedron may take to fit max_faces.
constexpr int kMaxShrinks = 4;

}  // namespace

const char* toString(LocalCorridorStatus status) {
  switch (status) {
    case LocalCorridorStatus::ok:
      return "ok: the corridor follows the seed";
    case LocalCorridorStatus::detoured:
      return "detoured: the corridor leaves the blocked seed and rejoins it";
    case LocalCorridorStatus::blocked:
      return "blocked: the corridor ends before the seed's last stage";
    case LocalCorridorStatus::too_many_points:
      return "too many points: cloud and map exceed max_points";
    case LocalCorridorStatus::invalid_seed:
      return "invalid seed: no stage, too many stages or a non-finite coordinate";
  }
  return "unknown status";
}

const char* toString(BlockCause cause) {
  switch (cause) {
    case BlockCause::none:
      return "none";
    case BlockCause::obstacle:
      return "obstacle: no passage around the seed in the local map";
    case BlockCause::map_edge:
      return "map edge: the seed leaves the local map";
    case BlockCause::search_limit:
      return "search limit: max_search_nodes cells expanded";
    case BlockCause::capacity:
      return "capacity: the spine or a polyhedron needs more storage than set up";
  }
  return "unknown cause";
}

LocalCorridorCutter::LocalCorridorCutter(const LocalCorridorSettings& settings)
    : settings_(settings) {
  settings_.validate();
  radius_ = settings_.robot_radius;
  clearance_ = radius_ + settings_.min_overlap;
  half_diagonal_ = 0.5 * std::sqrt(3.0) * settings_.voxel_size;
  for (int axis = 0; axis < 3; ++axis) {
    dims_(axis) = std::max(
        1, static_cast<int>(
               std::ceil(2.0 * settings_.map_half_size(axis) / settings_.voxel_size - 1e-9)));
  }
  cells_ = static_cast<std::size_t>(dims_(0)) * static_cast<std::size_t>(dims_(1)) *
           static_cast<std::size_t>(dims_(2));
  const auto max_points = static_cast<std::size_t>(settings_.max_points);
  points_.resize(max_points);
  cell_start_.resize(cells_ + 1);
  cell_cursor_.resize(cells_);
  point_cell_.resize(max_points);
  candidates_.resize(max_points);

  open_stamp_.assign(cells_, 0);
  closed_stamp_.assign(cells_, 0);
  passable_stamp_.assign(cells_, 0);
  passable_.assign(cells_, 0);
  cost_.assign(cells_, 0.0f);
  parent_.assign(cells_, -1);
  const auto nodes = static_cast<std::size_t>(settings_.max_search_nodes);
  heap_.resize(26 * nodes + 1);
  path_.resize(nodes + 2);
  detour_.resize(nodes + 4);

  // The cells around a cell's centre its passability depends on: those wholly within the reach
  // (any point in them blocks it) and those the reach's ball only cuts (their points are
  // checked); nearest first, so a blocked cell is found early.
  const auto buildOffsets = [this](double clearance, ReachOffsets& out) {
    const double reach = clearance + half_diagonal_;
    const double v = settings_.voxel_size;
    const int span = static_cast<int>(std::ceil(reach / v + 0.5));
    struct Offset {
      double nearest;
      int delta;
      bool sure;
    };
    std::vector<Offset> offsets;
    for (int dz = -span; dz <= span; ++dz) {
      for (int dy = -span; dy <= span; ++dy) {
        for (int dx = -span; dx <= span; ++dx) {
          double nearest = 0.0, farthest = 0.0;
          for (const int d : {dx, dy, dz}) {
            const double gap = std::max(0.0, (std::abs(d) - 0.5) * v);
            const double far = (std::abs(d) + 0.5) * v;
            nearest += gap * gap;
            farthest += far * far;
          }
          if (nearest >= reach * reach) continue;
          offsets.push_back(
              {nearest, (dz * dims_(1) + dy) * dims_(0) + dx, farthest < reach * reach});
        }
      }
    }
    std::stable_sort(offsets.begin(), offsets.end(),
                     [](const Offset& a, const Offset& b) { return a.nearest < b.nearest; });
    for (const Offset& offset : offsets) {
      (offset.sure ? out.sure : out.maybe).push_back(offset.delta);
    }
  };
  buildOffsets(clearance_, full_offsets_);
  if (hasFallbackRadius()) {
    buildOffsets(settings_.fallback_robot_radius + settings_.min_overlap, fallback_offsets_);
  }
  sure_offsets_ = &full_offsets_.sure;
  maybe_offsets_ = &full_offsets_.maybe;

  const auto stages = static_cast<std::size_t>(settings_.max_stages) + 1;
  const std::size_t spine_capacity = 2 * stages + 4 * static_cast<std::size_t>(dims_.sum());
  seed_arc_.resize(stages);
  piece_direction_.resize(static_cast<std::size_t>(settings_.stages_per_polyhedron));
  piece_inverse_.resize(static_cast<std::size_t>(settings_.stages_per_polyhedron));
  spine_.resize(spine_capacity);
  spine_stage_.resize(spine_capacity);
  Polyhedron::Normals normals(settings_.max_faces, 3);
  Eigen::VectorXd offsets = Eigen::VectorXd::Zero(settings_.max_faces);
  for (int face = 0; face < settings_.max_faces; ++face) {
    normals.row(face) << 1.0, 0.0, 0.0;
  }
  polyhedra_.assign(spine_capacity, Polyhedron(normals, offsets));
  face_count_.assign(spine_capacity, 0);
  piece_first_.assign(spine_capacity, 0);
  piece_last_.assign(spine_capacity, 0);
  stage_polyhedron_.assign(stages, -1);
}

void LocalCorridorCutter::clearResult() {
  status_ = LocalCorridorStatus::invalid_seed;
  cause_ = BlockCause::none;
  blocked_stage_ = -1;
  blocked_arc_ = 0.0;
  polyhedron_count_ = 0;
  spine_size_ = 0;
  stage_count_ = 0;
  detour_count_ = 0;
  point_count_ = 0;
  std::fill(stage_polyhedron_.begin(), stage_polyhedron_.end(), -1);
}

int LocalCorridorCutter::cellOf(const Eigen::Vector3d& point) const {
  return cellOfScaled(point, 1.0 / settings_.voxel_size);
}

Eigen::Vector3d LocalCorridorCutter::cellCenter(int cell) const {
  const int x = cell % dims_(0);
  const int y = (cell / dims_(0)) % dims_(1);
  const int z = cell / (dims_(0) * dims_(1));
  return map_lower_ + settings_.voxel_size * Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5);
}

void LocalCorridorCutter::indexPoints(PointSpan cloud, PointSpan map_points) {
  std::fill(cell_start_.begin(), cell_start_.end(), 0u);
  const PointSpan spans[2] = {cloud, map_points};
  std::size_t input = 0;
  const double inverse = 1.0 / settings_.voxel_size;
  for (const PointSpan& span : spans) {
    for (std::size_t i = 0; i < span.count; ++i, ++input) {
      const int cell = cellOfScaled(span[i], inverse);
      point_cell_[input] =
          cell < 0 ? static_cast<std::uint32_t>(cells_) : static_cast<std::uint32_t>(cell);
      if (cell >= 0) ++cell_start_[static_cast<std::size_t>(cell)];
    }
  }
  // Exclusive prefix sums: cell_start_[c] is where cell c's run begins; the scatter fills the
  // runs front to back through a copy of them, in input order (read forward, which the
  // hardware prefetches).
  std::uint32_t total = 0;
  for (std::size_t c = 0; c < cells_; ++c) {
    const std::uint32_t count = cell_start_[c];
    cell_start_[c] = total;
    cell_cursor_[c] = total;
    total += count;
  }
  cell_start_[cells_] = total;
  point_count_ = total;
  input = 0;
  for (const PointSpan& span : spans) {
    for (std::size_t i = 0; i < span.count; ++i, ++input) {
      const std::uint32_t cell = point_cell_[input];
      if (cell == cells_) continue;
      points_[cell_cursor_[cell]++] = span[i];
    }
  }
}

template <class Visit>
void LocalCorridorCutter::forEachPoint(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper,
                                       Visit&& visit) const {
  const double inverse = 1.0 / settings_.voxel_size;
  int first[3], last[3];
  for (int axis = 0; axis < 3; ++axis) {
    const double low = (lower(axis) - map_lower_(axis)) * inverse;
    const double high = (upper(axis) - map_lower_(axis)) * inverse;
    if (!(high >= 0.0 && low < dims_(axis))) return;
    first[axis] = low <= 0.0 ? 0 : static_cast<int>(low);
    last[axis] = high >= dims_(axis) ? dims_(axis) - 1 : static_cast<int>(high);
  }
  for (int z = first[2]; z <= last[2]; ++z) {
    for (int y = first[1]; y <= last[1]; ++y) {
      const std::size_t row = static_cast<std::size_t>((z * dims_(1) + y) * dims_(0));
      const std::uint32_t begin = cell_start_[row + static_cast<std::size_t>(first[0])];
      const std::uint32_t end = cell_start_[row + static_cast<std::size_t>(last[0]) + 1];
      for (std::uint32_t i = begin; i < end; ++i) {
        if (visit(points_[i])) return;
      }
    }
  }
}

bool LocalCorridorCutter::insideMap(const Eigen::Vector3d& point, double margin) const {
  return (point.array() >= free_lower_.array() + margin).all() &&
         (point.array() <= free_upper_.array() - margin).all();
}

double LocalCorridorCutter::firstBlocked(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                         double clearance, bool* map_first) const {
  const Eigen::Vector3d ab = b - a;
  double map_exit = 2.0;
  if (!insideMap(a, clearance)) {
    map_exit = 0.0;
  } else {
    for (int axis = 0; axis < 3; ++axis) {
      const double high = free_upper_(axis) - clearance;
      const double low = free_lower_(axis) + clearance;
      if (b(axis) > high) map_exit = std::min(map_exit, (high - a(axis)) / ab(axis));
      if (b(axis) < low) map_exit = std::min(map_exit, (low - a(axis)) / ab(axis));
    }
  }
  const double length_squared = ab.squaredNorm();
  const double clearance_squared = clearance * clearance;
  double point_hit = 2.0;
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(clearance);
  forEachPoint(a.cwiseMin(b) - margin, a.cwiseMax(b) + margin, [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d w = p - a;
    const double w_squared = w.squaredNorm();
    if (w_squared < clearance_squared) {
      point_hit = 0.0;
      return true;
    }
    if (length_squared <= 1e-24) return false;
    // Entry of the line a + t ab into the open ball: the smaller root of
    // |w - t ab|^2 = clearance^2 (non-negative, since a is outside the ball).
    const double along = w.dot(ab);
    const double discriminant = along * along - length_squared * (w_squared - clearance_squared);
    if (discriminant <= 0.0) return false;
    const double t = (along - std::sqrt(discriminant)) / length_squared;
    if (t >= 0.0 && t <= 1.0 && t < point_hit) point_hit = t;
    return false;
  });
  if (map_first != nullptr) *map_first = map_exit <= point_hit;
  return std::min(map_exit, point_hit);
}

bool LocalCorridorCutter::segmentClear(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  return firstBlocked(a, b, clearance_, nullptr) > 1.0;
}

bool LocalCorridorCutter::cellPassable(int cell) {
  const auto index = static_cast<std::size_t>(cell);
  if (passable_stamp_[index] == update_id_) return passable_[index] != 0;
  // The centre keeps clearance + half a diagonal: every point of a segment between two
  // neighbouring centres (at most a diagonal long) is within half a diagonal of one of them.
  // Inside the map shrunk by that reach, every cell the ball touches is a map cell.
  const Eigen::Vector3d center = cellCenter(cell);
  const double reach = clearance_ + half_diagonal_;
  bool passable = insideMap(center, reach);
  for (std::size_t i = 0; passable && i < sure_offsets_->size(); ++i) {
    const auto other = static_cast<std::size_t>(cell + (*sure_offsets_)[i]);
    passable = cell_start_[other] == cell_start_[other + 1];
  }
  const double reach_squared = reach * reach;
  for (std::size_t i = 0; passable && i < maybe_offsets_->size(); ++i) {
    const auto other = static_cast<std::size_t>(cell + (*maybe_offsets_)[i]);
    for (std::uint32_t p = cell_start_[other]; p < cell_start_[other + 1]; ++p) {
      if ((points_[p] - center).squaredNorm() < reach_squared) {
        passable = false;
        break;
      }
    }
  }
  passable_stamp_[index] = update_id_;
  passable_[index] = passable ? 1 : 0;
  return passable;
}

bool LocalCorridorCutter::search(int start, int goal, bool* limit_hit) {
  *limit_hit = false;
  if (++search_id_ == 0) {
    std::fill(open_stamp_.begin(), open_stamp_.end(), 0u);
    std::fill(closed_stamp_.begin(), closed_stamp_.end(), 0u);
    search_id_ = 1;
  }
  const auto later = [](const HeapEntry& a, const HeapEntry& b) {
    return a.priority > b.priority || (a.priority == b.priority && a.cell > b.cell);
  };
  const double voxel = settings_.voxel_size;
  const int goal_x = goal % dims_(0);
  const int goal_y = (goal / dims_(0)) % dims_(1);
  const int goal_z = goal / (dims_(0) * dims_(1));
  const auto heuristic = [&](int x, int y, int z) {
    const int dx = x - goal_x, dy = y - goal_y, dz = z - goal_z;
    return static_cast<float>(voxel * std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz)));
  };
  // The cost of a step by the number of axes it moves along.
  const float step_cost[4] = {0.0f, static_cast<float>(voxel),
                              static_cast<float>(voxel * std::sqrt(2.0)),
                              static_cast<float>(voxel * std::sqrt(3.0))};
  std::size_t heap_size = 0;
  const auto push = [&](int cell, float priority) {
    if (heap_size == heap_.size()) return false;
    heap_[heap_size++] = {priority, cell};
    std::push_heap(heap_.begin(), heap_.begin() + static_cast<std::ptrdiff_t>(heap_size), later);
    return true;
  };
  const auto s = static_cast<std::size_t>(start);
  open_stamp_[s] = search_id_;
  cost_[s] = 0.0f;
  parent_[s] = -1;
  push(start,
       heuristic(start % dims_(0), (start / dims_(0)) % dims_(1), start / (dims_(0) * dims_(1))));
  int expanded = 0;
  while (heap_size > 0) {
    std::pop_heap(heap_.begin(), heap_.begin() + static_cast<std::ptrdiff_t>(heap_size), later);
    const int cell = heap_[--heap_size].cell;
    const auto c = static_cast<std::size_t>(cell);
    if (closed_stamp_[c] == search_id_) continue;
    closed_stamp_[c] = search_id_;
    if (cell == goal) {
      int length = 0;
      for (int at = goal; at >= 0; at = parent_[static_cast<std::size_t>(at)]) {
        path_[static_cast<std::size_t>(length++)] = at;
      }
      std::reverse(path_.begin(), path_.begin() + length);
      path_length_ = length;
      return true;
    }
    if (++expanded > settings_.max_search_nodes) {
      *limit_hit = true;
      return false;
    }
    const int x = cell % dims_(0);
    const int y = (cell / dims_(0)) % dims_(1);
    const int z = cell / (dims_(0) * dims_(1));
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const int nx = x + dx, ny = y + dy, nz = z + dz;
          if (nx < 0 || ny < 0 || nz < 0 || nx >= dims_(0) || ny >= dims_(1) || nz >= dims_(2)) {
            continue;
          }
          const int next = (nz * dims_(1) + ny) * dims_(0) + nx;
          const auto n = static_cast<std::size_t>(next);
          if (closed_stamp_[n] == search_id_ || !cellPassable(next)) continue;
          const float cost = cost_[c] + step_cost[dx * dx + dy * dy + dz * dz];
          if (open_stamp_[n] == search_id_ && cost >= cost_[n]) continue;
          open_stamp_[n] = search_id_;
          cost_[n] = cost;
          parent_[n] = cell;
          if (!push(next, cost + heuristic(nx, ny, nz))) {
            *limit_hit = true;
            return false;
          }
        }
      }
    }
  }
  return false;
}

int LocalCorridorCutter::connectingCell(const Eigen::Vector3d& point) {
  const int cell = cellOf(point);
  if (cell < 0) return -1;
  const int x = cell % dims_(0);
  const int y = (cell / dims_(0)) % dims_(1);
  const int z = cell / (dims_(0) * dims_(1));
  struct Option {
    double distance_squared;
    int cell;
  };
  constexpr int kReach = 2;
  constexpr int kSide = 2 * kReach + 1;
  std::array<Option, kSide * kSide * kSide> options;
  std::size_t count = 0;
  for (int dz = -kReach; dz <= kReach; ++dz) {
    for (int dy = -kReach; dy <= kReach; ++dy) {
      for (int dx = -kReach; dx <= kReach; ++dx) {
        const int nx = x + dx, ny = y + dy, nz = z + dz;
        if (nx < 0 || ny < 0 || nz < 0 || nx >= dims_(0) || ny >= dims_(1) || nz >= dims_(2)) {
          continue;
        }
        const int next = (nz * dims_(1) + ny) * dims_(0) + nx;
        if (!cellPassable(next)) continue;
        options[count++] = {(cellCenter(next) - point).squaredNorm(), next};
      }
    }
  }
  std::sort(options.begin(), options.begin() + static_cast<std::ptrdiff_t>(count),
            [](const Option& a, const Option& b) {
              return a.distance_squared < b.distance_squared ||
                     (a.distance_squared == b.distance_squared && a.cell < b.cell);
            });
  for (std::size_t i = 0; i < count; ++i) {
    if (segmentClear(point, cellCenter(options[i].cell))) return options[i].cell;
  }
  return -1;
}

bool LocalCorridorCutter::appendSpine(const Eigen::Vector3d& point, int stage) {
  if (static_cast<std::size_t>(spine_size_) == spine_.size()) return false;
  spine_[static_cast<std::size_t>(spine_size_)] = point;
  spine_stage_[static_cast<std::size_t>(spine_size_)] = stage;
  ++spine_size_;
  return true;
}

void LocalCorridorCutter::useFallbackRadius(bool fallback) {
  const bool use = fallback && hasFallbackRadius();
  radius_ = use ? settings_.fallback_robot_radius : settings_.robot_radius;
  clearance_ = radius_ + settings_.min_overlap;
  const ReachOffsets& offsets = use ? fallback_offsets_ : full_offsets_;
  sure_offsets_ = &offsets.sure;
  maybe_offsets_ = &offsets.maybe;
}

LocalCorridorCutter::CutResult LocalCorridorCutter::cutPiece(int first, int last,
                                                             double half_size) {
  const auto index = static_cast<std::size_t>(polyhedron_count_);
  Polyhedron& polyhedron = polyhedra_[index];
  const double radius = radius_;
  Eigen::Vector3d lower = spine_[static_cast<std::size_t>(first)];
  Eigen::Vector3d upper = lower;
  for (int v = first + 1; v <= last; ++v) {
    lower = lower.cwiseMin(spine_[static_cast<std::size_t>(v)]);
    upper = upper.cwiseMax(spine_[static_cast<std::size_t>(v)]);
  }
  // Inside the map shrunk by the radius: no point outside the map can come within the radius.
  lower = (lower.array() - half_size).max(free_lower_.array() + radius).matrix();
  upper = (upper.array() + half_size).min(free_upper_.array() - radius).matrix();
  int faces = 0;
  for (int axis = 0; axis < 3; ++axis) {
    polyhedron.setFace(faces++, Eigen::Vector3d::Unit(axis), upper(axis));
    polyhedron.setFace(faces++, -Eigen::Vector3d::Unit(axis), -lower(axis));
  }

  // Each segment's direction and inverse squared length once per piece: the distance below
  // runs for every point near the piece.
  const int segments = last - first;
  for (int i = 0; i < segments; ++i) {
    const auto v = static_cast<std::size_t>(first + i);
    const Eigen::Vector3d ab = spine_[v + 1] - spine_[v];
    const double length_squared = ab.squaredNorm();
    piece_direction_[static_cast<std::size_t>(i)] = ab;
    piece_inverse_[static_cast<std::size_t>(i)] =
        length_squared > 1e-24 ? 1.0 / length_squared : 0.0;
  }
  const auto distanceSquared = [&](const Eigen::Vector3d& point, Eigen::Vector3d* closest) {
    const Eigen::Vector3d w0 = point - spine_[static_cast<std::size_t>(first)];
    if (segments == 0) {
      if (closest != nullptr) *closest = spine_[static_cast<std::size_t>(first)];
      return w0.squaredNorm();
    }
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < segments; ++i) {
      const auto v = static_cast<std::size_t>(first + i);
      const Eigen::Vector3d w = point - spine_[v];
      const Eigen::Vector3d& ab = piece_direction_[static_cast<std::size_t>(i)];
      const double t =
          std::clamp(w.dot(ab) * piece_inverse_[static_cast<std::size_t>(i)], 0.0, 1.0);
      const double d = (w - t * ab).squaredNorm();
      if (d < best) {
        best = d;
        if (closest != nullptr) *closest = spine_[v] + t * ab;
      }
    }
    return best;
  };

  // Only points within the radius of the box (per axis) can come within the radius of it.
  std::size_t count = 0;
  const Eigen::Vector3d reach_lower = lower.array() - radius;
  const Eigen::Vector3d reach_upper = upper.array() + radius;
  forEachPoint(reach_lower, reach_upper, [&](const Eigen::Vector3d& p) {
    if ((p.array() >= reach_lower.array()).all() && (p.array() <= reach_upper.array()).all()) {
      candidates_[count++] = {p, distanceSquared(p, nullptr)};
    }
    return false;
  });

  const double clearance_squared = clearance_ * clearance_;
  std::size_t nearest_index = 0;
  for (std::size_t i = 1; i < count; ++i) {
    if (candidates_[i].distance_squared < candidates_[nearest_index].distance_squared) {
      nearest_index = i;
    }
  }
  while (count > 0) {
    const Candidate nearest = candidates_[nearest_index];
    if (nearest.distance_squared < clearance_squared) return CutResult::blocked;
    if (faces == settings_.max_faces) return CutResult::split;
    Eigen::Vector3d closest = Eigen::Vector3d::Zero();
    distanceSquared(nearest.point, &closest);
    const Eigen::Vector3d normal = (nearest.point - closest).normalized();
    const double offset = normal.dot(nearest.point) - radius - kPlaneSlack;
    // A straight piece is min_overlap inside by the projection property (n . (x - closest) <= 0
    // on the segment); a bent one need not be, and is halved.
    for (int v = first; v <= last; ++v) {
      if (normal.dot(spine_[static_cast<std::size_t>(v)]) >
          offset - settings_.min_overlap + 2.0 * kPlaneSlack) {
        return CutResult::split;
      }
    }
    polyhedron.setFace(faces++, normal, offset);
    // Drop the points the plane keeps out, and find the next nearest in the same pass.
    std::size_t kept = 0;
    nearest_index = 0;
    for (std::size_t i = 0; i < count; ++i) {
      if (normal.dot(candidates_[i].point) - offset < radius) {
        if (candidates_[i].distance_squared < candidates_[nearest_index].distance_squared ||
            kept == 0) {
          nearest_index = kept;
        }
        candidates_[kept++] = candidates_[i];
      }
    }
    count = kept;
  }
  face_count_[index] = faces;
  const Eigen::Vector3d normal0 = polyhedron.normal(0);
  const double offset0 = polyhedron.offset(0);
  for (int face = faces; face < settings_.max_faces; ++face) {
    polyhedron.setFace(face, normal0, offset0);
  }
  piece_first_[index] = first;
  piece_last_[index] = last;
  ++polyhedron_count_;
  return CutResult::ok;
}

void LocalCorridorCutter::cutPieces() {
  const int segments = spine_size_ - 1;
  int first = 0;
  while (first < segments || (segments == 0 && polyhedron_count_ == 0)) {
    int last = std::min(first + settings_.stages_per_polyhedron, std::max(segments, 0));
    double half_size = settings_.max_half_size;
    int shrinks = 0;
    CutResult result = CutResult::blocked;
    while (static_cast<std::size_t>(polyhedron_count_) < polyhedra_.size()) {
      result = cutPiece(first, last, half_size);
      if (result != CutResult::split) break;
      if (last - first > 1) {
        last = first + (last - first) / 2;
      } else if (shrinks++ < kMaxShrinks && half_size > settings_.min_overlap) {
        half_size = std::max(0.5 * half_size, settings_.min_overlap);
      } else {
        break;
      }
    }
    if (result != CutResult::ok) {
      // The spine ends at the last seed stage at or before `first` that the kept pieces end on
      // (pieces on a detour past that stage go with the spine beyond it).
      int end = first;
      for (;;) {
        while (end > 0 && spine_stage_[static_cast<std::size_t>(end)] < 0) --end;
        while (polyhedron_count_ > 0 &&
               piece_last_[static_cast<std::size_t>(polyhedron_count_ - 1)] > end) {
          --polyhedron_count_;
        }
        const int covered = polyhedron_count_ > 0
                                ? piece_last_[static_cast<std::size_t>(polyhedron_count_ - 1)]
                                : 0;
        if (covered == end) break;
        end = covered;
      }
      status_ = LocalCorridorStatus::blocked;
      cause_ = result == CutResult::blocked ? BlockCause::obstacle : BlockCause::capacity;
      blocked_stage_ = spine_stage_[static_cast<std::size_t>(end)];
      blocked_arc_ = seed_arc_[static_cast<std::size_t>(blocked_stage_)];
      spine_size_ = end + 1;
      break;
    }
    if (segments == 0) break;
    first = last;
  }
  for (int i = 0; i < polyhedron_count_; ++i) {
    const auto p = static_cast<std::size_t>(i);
    const int last_vertex = i + 1 == polyhedron_count_ ? piece_last_[p] : piece_last_[p] - 1;
    for (int v = piece_first_[p]; v <= last_vertex; ++v) {
      const int stage = spine_stage_[static_cast<std::size_t>(v)];
      if (stage >= 0) stage_polyhedron_[static_cast<std::size_t>(stage)] = i;
    }
  }
}

LocalCorridorStatus LocalCorridorCutter::update(PointSpan cloud, PointSpan seed,
                                                PointSpan map_points) {
  clearResult();
  if (seed.count == 0 || seed.count > static_cast<std::size_t>(settings_.max_stages) + 1) {
    return status_;
  }
  for (std::size_t i = 0; i < 3 * seed.count; ++i) {
    if (!std::isfinite(seed.xyz[i])) return status_;
  }
  if (cloud.count > static_cast<std::size_t>(settings_.max_points) ||
      map_points.count > static_cast<std::size_t>(settings_.max_points) - cloud.count) {
    status_ = LocalCorridorStatus::too_many_points;
    return status_;
  }
  if (++update_id_ == 0) {
    std::fill(passable_stamp_.begin(), passable_stamp_.end(), 0u);
    update_id_ = 1;
  }
  const int stages = static_cast<int>(seed.count);
  stage_count_ = stages;
  Eigen::Vector3d lower = seed[0], upper = seed[0];
  seed_arc_[0] = 0.0;
  for (int k = 1; k < stages; ++k) {
    const Eigen::Vector3d p = seed[static_cast<std::size_t>(k)];
    lower = lower.cwiseMin(p);
    upper = upper.cwiseMax(p);
    seed_arc_[static_cast<std::size_t>(k)] = seed_arc_[static_cast<std::size_t>(k - 1)] +
                                             (p - seed[static_cast<std::size_t>(k - 1)]).norm();
  }
  // The map's centre on the cell lattice, so that maps of consecutive steps share cells.
  const double voxel = settings_.voxel_size;
  const Eigen::Vector3d center = (0.5 * (lower + upper) / voxel).array().round() * voxel;
  map_lower_ = center - 0.5 * voxel * dims_.cast<double>().matrix();
  map_upper_ = map_lower_ + voxel * dims_.cast<double>().matrix();
  free_lower_ = map_lower_;
  free_upper_ = map_upper_;
  free_lower_.z() = std::max(free_lower_.z(), settings_.z_min);
  free_upper_.z() = std::min(free_upper_.z(), settings_.z_max);
  indexPoints(cloud, map_points);

  status_ = LocalCorridorStatus::ok;
  blocked_arc_ = seed_arc_[static_cast<std::size_t>(stages - 1)];
  const auto block = [&](int stage, double arc, BlockCause cause) {
    status_ = LocalCorridorStatus::blocked;
    cause_ = cause;
    blocked_stage_ = stage;
    blocked_arc_ = arc;
  };
  {
    bool map_first = false;
    if (firstBlocked(seed[0], seed[0], clearance_, &map_first) <= 1.0) {
      block(0, 0.0, map_first ? BlockCause::map_edge : BlockCause::obstacle);
      return status_;
    }
  }
  appendSpine(seed[0], 0);
  int rejoined = 0;  // the spine may back off to stages from here on
  int k = 0;
  while (k + 1 < stages) {
    const Eigen::Vector3d a = seed[static_cast<std::size_t>(k)];
    const Eigen::Vector3d b = seed[static_cast<std::size_t>(k + 1)];
    bool map_first = false;
    const double t = firstBlocked(a, b, clearance_, &map_first);
    if (t > 1.0) {
      if (!appendSpine(b, k + 1)) {
        block(k, seed_arc_[static_cast<std::size_t>(k)], BlockCause::capacity);
        break;
      }
      ++k;
      continue;
    }
    const double arc = seed_arc_[static_cast<std::size_t>(k)] + t * (b - a).norm();
    BlockCause cause = map_first ? BlockCause::map_edge : BlockCause::obstacle;
    int goal_stage = -1, goal_cell = -1;
    for (int m = k + 1; m < stages && goal_stage < 0; ++m) {
      const int cell = connectingCell(seed[static_cast<std::size_t>(m)]);
      if (cell >= 0) {
        goal_stage = m;
        goal_cell = cell;
      }
    }
    int start_stage = -1, start_cell = -1;
    for (int j = k; j >= rejoined && start_stage < 0 && goal_stage >= 0; --j) {
      const int cell = connectingCell(seed[static_cast<std::size_t>(j)]);
      if (cell >= 0) {
        start_stage = j;
        start_cell = cell;
      }
    }
    bool limit_hit = false;
    if (start_stage < 0 || !search(start_cell, goal_cell, &limit_hit)) {
      block(k, arc, limit_hit ? BlockCause::search_limit : cause);
      break;
    }
    while (spine_stage_[static_cast<std::size_t>(spine_size_ - 1)] != start_stage) --spine_size_;
    // The detour's raw vertices: the start stage, the cell centres, the goal stage (each
    // consecutive pair in sight: checked for the stages, by passability for the centres); then
    // the farthest vertex in sight, in turn.
    const int raw = path_length_ + 2;
    detour_[0] = seed[static_cast<std::size_t>(start_stage)];
    for (int i = 0; i < path_length_; ++i) {
      detour_[static_cast<std::size_t>(i + 1)] = cellCenter(path_[static_cast<std::size_t>(i)]);
    }
    detour_[static_cast<std::size_t>(raw - 1)] = seed[static_cast<std::size_t>(goal_stage)];
    bool room = true;
    for (int anchor = 0; anchor < raw - 1 && room;) {
      int next = anchor + 1;
      for (int i = anchor + 2; i < raw; ++i) {
        if (!segmentClear(detour_[static_cast<std::size_t>(anchor)],
                          detour_[static_cast<std::size_t>(i)])) {
          break;
        }
        next = i;
      }
      room =
          appendSpine(detour_[static_cast<std::size_t>(next)], next == raw - 1 ? goal_stage : -1);
      anchor = next;
    }
    if (!room) {
      while (spine_size_ > 1 && spine_stage_[static_cast<std::size_t>(spine_size_ - 1)] < 0) {
        --spine_size_;
      }
      block(start_stage, seed_arc_[static_cast<std::size_t>(start_stage)], BlockCause::capacity);
      break;
    }
    status_ = LocalCorridorStatus::detoured;
    ++detour_count_;
    k = goal_stage;
    rejoined = goal_stage;
  }
  cutPieces();
  return status_;
}

int LocalCorridorCutter::deepestPolyhedron(const Eigen::Vector3d& point) const {
  int best = -1;
  double depth = std::numeric_limits<double>::infinity();
  for (int i = 0; i < polyhedron_count_; ++i) {
    const double distance = polyhedra_[static_cast<std::size_t>(i)].signedDistance(point);
    if (distance < depth) {
      depth = distance;
      best = i;
    }
  }
  return best;
}

Corridor LocalCorridorCutter::corridor() const {
  std::vector<Polyhedron> polyhedra;
  polyhedra.reserve(static_cast<std::size_t>(polyhedron_count_));
  for (int i = 0; i < polyhedron_count_; ++i) {
    const Polyhedron& polyhedron = polyhedra_[static_cast<std::size_t>(i)];
    const int faces = face_count_[static_cast<std::size_t>(i)];
    polyhedra.emplace_back(polyhedron.normals().topRows(faces), polyhedron.offsets().head(faces));
  }
  return Corridor(std::move(polyhedra));
}

}  // namespace cmpcc::local
