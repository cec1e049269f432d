#include "cmpcc/planning/point_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cmpcc/core/number_text.hpp"

namespace cmpcc::planning {

namespace {
constexpr double kMaxCells = 4.0e6;
}

PointGrid::PointGrid(const std::vector<Eigen::Vector3d>& points, double cell_size) {
  if (!(cell_size > 0.0) || !std::isfinite(cell_size)) {
    throw std::invalid_argument("PointGrid: cell_size = " + shortestNumberText(cell_size) +
                                ": must be positive and finite");
  }
  if (points.empty()) return;
  Eigen::Vector3d lower = points.front();
  Eigen::Vector3d upper = points.front();
  for (const Eigen::Vector3d& point : points) {
    if (!point.allFinite()) throw std::invalid_argument("PointGrid: a point is not finite");
    lower = lower.cwiseMin(point);
    upper = upper.cwiseMax(point);
  }
  const Eigen::Vector3d extent = upper - lower;
  // Enlarge the cells until the table stays small (a sparse cloud in a huge box).
  while (true) {
    double cells = 1.0;
    for (int axis = 0; axis < 3; ++axis) cells *= std::floor(extent(axis) / cell_size) + 1.0;
    if (cells <= kMaxCells) break;
    cell_size *= 1.5;
  }
  cell_size_ = cell_size;
  origin_ = lower;
  for (int axis = 0; axis < 3; ++axis) {
    counts_(axis) = static_cast<int>(std::floor(extent(axis) / cell_size_)) + 1;
  }
  const std::size_t cell_count = static_cast<std::size_t>(counts_(0)) *
                                 static_cast<std::size_t>(counts_(1)) *
                                 static_cast<std::size_t>(counts_(2));
  // Counting sort by cell: deterministic, points of a cell keep their input order.
  std::vector<std::size_t> cell_of(points.size());
  cell_start_.assign(cell_count + 1, 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& point = points[i];
    cell_of[i] =
        cellIndex(clampCell(point.x(), 0), clampCell(point.y(), 1), clampCell(point.z(), 2));
    ++cell_start_[cell_of[i] + 1];
  }
  for (std::size_t cell = 0; cell < cell_count; ++cell) cell_start_[cell + 1] += cell_start_[cell];
  std::vector<std::size_t> next(cell_start_.begin(), cell_start_.end() - 1);
  points_.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) points_[next[cell_of[i]]++] = points[i];
}

int PointGrid::clampCell(double coordinate, int axis) const {
  const double cell = std::floor((coordinate - origin_(axis)) / cell_size_);
  return static_cast<int>(std::clamp(cell, 0.0, static_cast<double>(counts_(axis) - 1)));
}

}  // namespace cmpcc::planning
