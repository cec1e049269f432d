<?xml version="1.0"?>
<package format="2">
  <name>quadrotor_msgs</name>
  <version>0.1.0</version>
  <description>quadrotor_msgs/PositionCommand exactly as the so3 controller of the authors'
    uav_simulator, ego-planner and Fast-Planner define it (MD5 4712f0609ca29a79af79a35ca3e3967a),
    or with CMPCC_PX4CTRL_COMMAND=ON px4ctrl's flavour with a jerk field
    (2809eb0c779bbce5b8d66b95a05bd27b).</description>
  <maintainer email="cmpcc@example.org">cmpcc developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
