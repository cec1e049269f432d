#pragma once
/// @file
/// A uniform grid over a point cloud (points sorted by cell, one offset table): the points in an
/// axis-aligned query box are found by visiting only the cells the box touches. Built once.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace cmpcc::planning {

class PointGrid {
 public:
  PointGrid() = default;
  /// `cell_size` (m, > 0) is a request: it is enlarged when the cloud's extent would need more
  /// than about 4 million cells. An empty cloud gives an empty grid.
  PointGrid(const std::vector<Eigen::Vector3d>& points, double cell_size);

  bool empty() const { return points_.empty(); }
  std::size_t size() const { return points_.size(); }
  double cellSize() const { return cell_size_; }

  /// Calls visit(point) for every point of the cells overlapping [lower, upper] (a superset of
  /// the points in the box) until visit returns true; returns whether some visit returned true.
  template <class Visit>
  bool anyInBox(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper, Visit&& visit) const {
    if (points_.empty()) return false;
    Eigen::Array3i first, last;
    for (int axis = 0; axis < 3; ++axis) {
      if (upper(axis) < origin_(axis) || lower(axis) > origin_(axis) + cell_size_ * counts_(axis)) {
        return false;
      }
      first(axis) = clampCell(lower(axis), axis);
      last(axis) = clampCell(upper(axis), axis);
    }
    for (int z = first(2); z <= last(2); ++z) {
      for (int y = first(1); y <= last(1); ++y) {
        const std::size_t row = cellIndex(first(0), y, z);
        const std::size_t begin = cell_start_[row];
        const std::size_t end = cell_start_[row + static_cast<std::size_t>(last(0) - first(0)) + 1];
        for (std::size_t i = begin; i < end; ++i) {
          if (visit(points_[i])) return true;
        }
      }
    }
    return false;
  }

 private:
  int clampCell(double coordinate, int axis) const;
  std::size_t cellIndex(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * static_cast<std::size_t>(counts_(1)) +
            static_cast<std::size_t>(y)) *
               static_cast<std::size_t>(counts_(0)) +
           static_cast<std::size_t>(x);
  }

  double cell_size_ = 1.0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Array3i counts_ = Eigen::Array3i::Ones();
  /// Points sorted by cell (x fastest), and where each cell's run begins (size cells + 1).
  std::vector<Eigen::Vector3d> points_;
  std::vector<std::size_t> cell_start_;
};

}  // namespace cmpcc::planning
