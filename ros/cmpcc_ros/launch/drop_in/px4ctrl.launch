<launch>
  <!-- With Fast-Drone-250's px4ctrl, which turns position_cmd into MAVROS attitude setpoints for
       PX4 (docs/ros.md, "PX4"). px4ctrl reads /position_cmd and its odometry (VINS by default);
       build quadrotor_msgs with -DCMPCC_PX4CTRL_COMMAND=ON so the message carries jerk as
       px4ctrl's own definition does. -->
  <arg name="odom_topic" default="/vins_fusion/imu_propagate"/>
  <arg name="cmd_topic" default="/position_cmd"/>
  <arg name="params_file" default=""/>
  <arg name="reference_file" default=""/>
  <arg name="corridor_file" default=""/>
  <include file="$(find cmpcc_ros)/launch/cmpcc.launch">
    <arg name="odom_topic" value="$(arg odom_topic)"/>
    <arg name="cmd_topic" value="$(arg cmd_topic)"/>
    <arg name="params_file" value="$(arg params_file)"/>
    <arg name="reference_file" value="$(arg reference_file)"/>
    <arg name="corridor_file" value="$(arg corridor_file)"/>
  </include>
</launch>
