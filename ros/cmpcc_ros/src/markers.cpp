#include "markers.hpp"

#include "cmpcc/geometry/polyhedron_vertices.hpp"
#include "conversions.hpp"

namespace cmpcc_ros {

namespace {

visualization_msgs::Marker lineMarker(const std::string& frame_id, const std::string& ns, int id,
                                      int type, float r, float g, float b) {
  visualization_msgs::Marker marker;
  marker.header.frame_id = frame_id;
  marker.ns = ns;
  marker.id = id;
  marker.type = type;
  marker.action = visualization_msgs::Marker::ADD;
  marker.pose.orientation.w = 1.0;
  marker.scale.x = 0.02;
  marker.color.r = r;
  marker.color.g = g;
  marker.color.b = b;
  marker.color.a = 0.8f;
  return marker;
}

}  // namespace

visualization_msgs::MarkerArray corridorMarkers(const cmpcc::Corridor& corridor,
                                                const std::string& frame_id) {
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker clear;
  clear.action = visualization_msgs::Marker::DELETEALL;
  clear.ns = "corridor";
  out.markers.push_back(clear);
  for (std::size_t i = 0; i < corridor.size(); ++i) {
    visualization_msgs::Marker marker =
        lineMarker(frame_id, "corridor", static_cast<int>(i), visualization_msgs::Marker::LINE_LIST,
                   0.2f, 0.6f, 1.0f);
    for (const cmpcc::FacePolygon& face : cmpcc::polyhedronFacePolygons(corridor.polyhedron(i))) {
      const std::size_t count = face.vertices.size();
      for (std::size_t v = 0; v < count; ++v) {
        marker.points.push_back(toPoint(face.vertices[v]));
        marker.points.push_back(toPoint(face.vertices[(v + 1) % count]));
      }
    }
    out.markers.push_back(std::move(marker));
  }
  return out;
}

void fillTubeMarkers(const cmpcc::CmpccController& controller, const ros::Time& stamp,
                     const std::string& frame_id, visualization_msgs::MarkerArray& out) {
  const int horizon = controller.settings().mpc.horizon;
  out.markers.resize(static_cast<std::size_t>(horizon));
  for (int k = 1; k <= horizon; ++k) {
    visualization_msgs::Marker& marker = out.markers[static_cast<std::size_t>(k - 1)];
    if (marker.ns.empty()) {
      marker =
          lineMarker(frame_id, "tube", k, visualization_msgs::Marker::LINE_STRIP, 1.0f, 0.5f, 0.1f);
    }
    marker.header.stamp = stamp;
    const cmpcc::PolygonTube& tube = controller.tube(k);
    const int count = tube.vertexCount();
    marker.points.resize(count > 0 ? static_cast<std::size_t>(count) + 1 : 0);
    for (int v = 0; v < count; ++v) {
      marker.points[static_cast<std::size_t>(v)] = toPoint(tube.vertices.row(v).transpose());
    }
    if (count > 0) marker.points[static_cast<std::size_t>(count)] = marker.points[0];
  }
}

}  // namespace cmpcc_ros
