#pragma once
/// @file
/// The authors' box inflation: an axis-aligned box grown face by face from a free seed box
/// until every face touches an inflated obstacle, the free bounds or the size limit.

#include <Eigen/Core>

#include "cmpcc/planning/obstacle_inflation.hpp"

namespace cmpcc::planning {

struct BoxGrowthSettings {
  /// m. The grown box stays inside the cube of this half size around the seed's centre.
  double max_half_size = 3.0;
  /// m. Each round moves every face that is still free by this much.
  double step = 0.1;
  /// m. A blocked step is bisected down to this, so faces end at most this short of contact.
  double resolution = 0.005;

  /// Throws std::invalid_argument naming the field and value unless all are positive and
  /// finite and resolution <= step.
  void validate() const;
};

/// Grows `seed` (which must be free: throws std::invalid_argument otherwise) by moving its six
/// faces outwards in rounds (+x, -x, +y, -y, +z, -z, one step each), so that it grows about
/// evenly in every free direction; a face stops at the first blocked step (bisected to
/// `resolution`), at the free bounds or at the size limit. Only the slab a face sweeps is
/// checked (the box before the step is free), which keeps a 100k-point cloud fast.
AxisBox growBox(const InflatedObstacles& obstacles, const AxisBox& seed,
                const BoxGrowthSettings& settings);

}  // namespace cmpcc::planning
