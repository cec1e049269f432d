<launch>
  <!-- In place of ego-planner's traj_server (run_in_sim.launch): its so3 controller reads
       drone_ID_planning/pos_cmd and the odometry is drone_ID_visual_slam/odom. The reference and
       corridor come from your planner as nav_msgs/Path and decomp_ros_msgs/PolyhedronArray
       (docs/ros.md); remove the traj_server node from ego-planner's launch file. -->
  <arg name="drone_id" default="0"/>
  <arg name="reference_topic" default="drone_$(arg drone_id)_planning/reference"/>
  <arg name="corridor_topic" default="drone_$(arg drone_id)_planning/corridor"/>
  <arg name="params_file" default=""/>
  <include file="$(find cmpcc_ros)/launch/cmpcc.launch">
    <arg name="odom_topic" value="drone_$(arg drone_id)_visual_slam/odom"/>
    <arg name="cmd_topic" value="drone_$(arg drone_id)_planning/pos_cmd"/>
    <arg name="reference_topic" value="$(arg reference_topic)"/>
    <arg name="corridor_topic" value="$(arg corridor_topic)"/>
    <arg name="params_file" value="$(arg params_file)"/>
  </include>
</launch>
