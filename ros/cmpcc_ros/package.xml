<?xml version="1.0"?>
<package format="2">
  <name>cmpcc_ros</name>
  <version>0.1.0</version>
  <description>CMPCC (corridor-based model predictive contouring control) as a ROS 1 node between
    a global planner and an so3 / px4ctrl flight controller, and the project's quadrotor
    simulator as a node (docs/ros.md).</description>
  <maintainer email="cmpcc@example.org">cmpcc developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>tf2_msgs</depend>
  <depend>quadrotor_msgs</depend>
  <depend>decomp_ros_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rospy</exec_depend>
  <test_depend>rostest</test_depend>
</package>
