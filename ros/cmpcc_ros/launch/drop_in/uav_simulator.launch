<launch>
  <!-- In place of the authors' CMPCC node in their uav_simulator: the so3 controller of drone0
       takes position_cmd and publishes odom in the drone0 namespace. Start their simulator
       launch without their mpc node, then this. -->
  <arg name="ns" default="drone0"/>
  <arg name="params_file" default=""/>
  <arg name="reference_file" default=""/>
  <arg name="corridor_file" default=""/>
  <include file="$(find cmpcc_ros)/launch/cmpcc.launch">
    <arg name="ns" value="$(arg ns)"/>
    <arg name="odom_topic" value="odom"/>
    <arg name="cmd_topic" value="position_cmd"/>
    <arg name="params_file" value="$(arg params_file)"/>
    <arg name="reference_file" value="$(arg reference_file)"/>
    <arg name="corridor_file" value="$(arg corridor_file)"/>
  </include>
</launch>
