<!-- Point-cloud pipeline (docs/architecture.md §1, §5): /ouster/points -> cloud_filter -> /scan, /points_2d,
     /points_obstacles; virtual_boundary adds the /coverage_area walls -> /scan_bounded,
     /points_2d_bounded. TF base_link -> os_sensor and map -> base_link come from the sim or
     the robot. The sim launch can include this file. -->
<launch>
  <arg name="config" default="$(find coverage_nav)/config/cloud_filter.yaml"/>
  <arg name="debug" default="false"/>
  <arg name="virtual_boundary" default="true"/>

  <include file="$(find coverage_nav)/launch/robot.launch"/>
  <rosparam file="$(arg config)" command="load"/>

  <node pkg="coverage_nav" type="cloud_filter" name="cloud_filter" output="screen">
    <param name="debug" value="$(arg debug)"/>
  </node>

  <node if="$(arg virtual_boundary)" pkg="coverage_nav" type="virtual_boundary" name="virtual_boundary"
        output="screen"/>
</launch>
