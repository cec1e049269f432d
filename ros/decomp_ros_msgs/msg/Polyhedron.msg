geometry_msgs/Point[] points
geometry_msgs/Point[] normals #norm is an outer vector
