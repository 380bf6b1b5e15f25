<!-- AMCL-like localizer: /scan + /map + TF odom->base_link in, /amcl_pose, /particlecloud
     and TF map->odom out. Parameters: config/localizer.yaml (amcl's names), in the node's
     namespace: the node runs as amcl (/amcl/*), where amcl's tools and launch files look.
     roslaunch coverage_nav localization.launch initial_pose_x:=4.0 initial_pose_y:=2.5
     roslaunch coverage_nav localization.launch map:=$(find coverage_nav)/maps/circuit.yaml -->
<launch>
  <arg name="map" default=""/>                <!-- a map_server YAML to serve on /map; empty: /map is served elsewhere -->
  <arg name="scan" default="scan_cells"/>     <!-- unbounded (not /scan_bounded), binned from /points_2d: see cloud_filter_node -->
  <arg name="initial_pose_x" default="0.0"/>  <!-- m, map frame -->
  <arg name="initial_pose_y" default="0.0"/>  <!-- m -->
  <arg name="initial_pose_a" default="0.0"/>  <!-- rad -->
  <arg name="tf_broadcast" default="true"/>   <!-- false beside fake_localization -->
  <arg name="config" default="$(find coverage_nav)/config/localizer.yaml"/>

  <node if="$(eval map != '')" pkg="coverage_nav" type="map_server" name="map_server" args="$(arg map)"/>

  <node pkg="coverage_nav" type="localizer" name="amcl" output="screen">
    <rosparam command="load" file="$(arg config)"/>
    <param name="initial_pose_x" value="$(arg initial_pose_x)"/>
    <param name="initial_pose_y" value="$(arg initial_pose_y)"/>
    <param name="initial_pose_a" value="$(arg initial_pose_a)"/>
    <param name="tf_broadcast" value="$(arg tf_broadcast)"/>
    <remap from="scan" to="$(arg scan)"/>
  </node>
</launch>
