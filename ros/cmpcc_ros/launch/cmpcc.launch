<launch>
  <!-- cmpcc_node alone, for any flight stack (docs/ros.md). Every topic and the parameter file
       are arguments; the defaults are the so3 controller's names. -->
  <arg name="ns" default="/"/>
  <arg name="odom_topic" default="odom"/>
  <arg name="cmd_topic" default="position_cmd"/>
  <arg name="reference_topic" default="reference"/>
  <arg name="corridor_topic" default="corridor"/>
  <arg name="frame_id" default="world"/>
  <!-- a YAML file of parameters (ours, docs/settings.md, or the authors' mpcParameters.yaml) -->
  <arg name="params_file" default=""/>
  <arg name="scenario" default=""/>
  <arg name="reference_file" default=""/>
  <arg name="corridor_file" default=""/>
  <arg name="tick_source" default="timer"/>
  <arg name="yaw_mode" default="hold"/>
  <arg name="output" default="screen"/>
  <group ns="$(arg ns)">
    <node pkg="cmpcc_ros" type="cmpcc_node" name="cmpcc_node" output="$(arg output)" required="true">
      <rosparam if="$(eval params_file != '')" command="load" file="$(arg params_file)"/>
      <param name="frame_id" value="$(arg frame_id)"/>
      <param name="scenario" value="$(arg scenario)"/>
      <param name="reference_file" value="$(arg reference_file)"/>
      <param name="corridor_file" value="$(arg corridor_file)"/>
      <param name="tick_source" value="$(arg tick_source)"/>
      <param name="yaw_mode" value="$(arg yaw_mode)"/>
      <remap from="odom" to="$(arg odom_topic)"/>
      <remap from="position_cmd" to="$(arg cmd_topic)"/>
      <remap from="reference" to="$(arg reference_topic)"/>
      <remap from="corridor" to="$(arg corridor_topic)"/>
    </node>
  </group>
</launch>
