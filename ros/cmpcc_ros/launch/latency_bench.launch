<launch>
  <!-- Odometry-in to command-out latency through cmpcc_node on the default scenario
       (docs/ros.md, "Latency"): prints median and p99 of the round trip and of the bare step. -->
  <arg name="scenario" default="room"/>
  <arg name="ticks" default="1400"/>
  <node pkg="cmpcc_ros" type="cmpcc_node" name="cmpcc_node" output="log">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="tick_source" value="odometry"/>
    <param name="publish_markers" value="false"/>
  </node>
  <node pkg="cmpcc_ros" type="cmpcc_latency_bench" name="cmpcc_latency_bench" output="screen"
        required="true">
    <param name="ticks" value="$(arg ticks)"/>
  </node>
</launch>
