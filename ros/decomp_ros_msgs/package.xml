<?xml version="1.0"?>
<package format="2">
  <name>decomp_ros_msgs</name>
  <version>0.1.0</version>
  <description>Corridor messages as the authors' planner publishes them: a polyhedron as one point
    and one outward normal per face, and an array of them.</description>
  <maintainer email="cmpcc@example.org">cmpcc developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
