#pragma once
// RViz markers of the corridor and of the latest step's tube, drawn by stock RViz (LINE_LIST and
// LINE_STRIP markers, no plugins).

#include <visualization_msgs/MarkerArray.h>

#include <string>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/mpc/controller.hpp"

namespace cmpcc_ros {

/// One LINE_LIST marker per polyhedron: the edges of its faces (namespace "corridor").
visualization_msgs::MarkerArray corridorMarkers(const cmpcc::Corridor& corridor,
                                                const std::string& frame_id);
/// One closed LINE_STRIP per stage k = 1..N: the tube's slice polygon (namespace "tube"); a stage
/// without a tube gets an empty strip so that RViz drops the old one. Reuses `out`'s buffers.
void fillTubeMarkers(const cmpcc::CmpccController& controller, const ros::Time& stamp,
                     const std::string& frame_id, visualization_msgs::MarkerArray& out);

}  // namespace cmpcc_ros
