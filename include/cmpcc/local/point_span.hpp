#pragma once
/// @file
/// A read-only view of 3-D points stored as consecutive (x, y, z) doubles: a
/// std::vector<Eigen::Vector3d> or an Eigen::Matrix3Xd without a copy.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace cmpcc::local {

static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double),
              "a std::vector<Eigen::Vector3d> must be packed (x, y, z) triples");

struct PointSpan {
  const double* xyz = nullptr;  ///< 3 * count doubles (m), point i at xyz[3 i .. 3 i + 2].
  std::size_t count = 0;

  PointSpan() = default;
  PointSpan(const double* data, std::size_t points) : xyz(data), count(points) {}
  /// The view lives as long as the vector is neither destroyed nor resized.
  PointSpan(const std::vector<Eigen::Vector3d>& points)  // NOLINT: implicit by design
      : xyz(points.empty() ? nullptr : points.data()->data()), count(points.size()) {}
  PointSpan(const Eigen::Matrix3Xd& points)  // NOLINT: implicit by design
      : xyz(points.data()), count(static_cast<std::size_t>(points.cols())) {}

  bool empty() const { return count == 0; }
  Eigen::Vector3d operator[](std::size_t i) const {
    return Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  }
};

}  // namespace cmpcc::local
