<launch>
  <!-- The default scenario flown over ROS: cmpcc_sim_node (the project's simulator, publishing
       /clock) and cmpcc_node in lock-step under sim time, and RViz with the shipped view. -->
  <arg name="scenario" default="room"/>
  <arg name="rviz" default="true"/>
  <arg name="realtime_factor" default="1.0"/>
  <arg name="lockstep" default="true"/>
  <arg name="stop_at_end" default="false"/>
  <arg name="summary_file" default=""/>
  <arg name="params_file" default=""/>
  <arg name="output" default="screen"/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="cmpcc_ros" type="cmpcc_sim_node" name="cmpcc_sim_node" output="$(arg output)"
        required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="realtime_factor" value="$(arg realtime_factor)"/>
    <param name="stop_at_end" value="$(arg stop_at_end)"/>
    <param name="summary_file" value="$(arg summary_file)"/>
  </node>
  <include file="$(find cmpcc_ros)/launch/cmpcc.launch">
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="tick_source" value="$(eval 'odometry' if lockstep else 'timer')"/>
    <arg name="params_file" value="$(arg params_file)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find cmpcc_ros)/rviz/cmpcc.rviz"/>
</launch>
