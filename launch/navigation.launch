<!-- move_base-like navigation (costmaps + NavFn + DWA + recoveries): /move_base action,
     /move_base_simple/goal, /move_base/make_plan, /move_base/clear_costmaps.
     roslaunch coverage_nav navigation.launch [scan_topic:=/scan_bounded] -->
<launch>
  <arg name="scan_topic" default="/scan_bounded"/>  <!-- LaserScan feeding both obstacle layers -->
  <arg name="config_dir" default="$(find coverage_nav)/config/navigation"/>
  <arg name="cmd_vel_topic" default="/cmd_vel"/>    <!-- /cmd_vel/navigation behind the safety limiter -->

  <include file="$(find coverage_nav)/launch/robot.launch"/>

  <node pkg="coverage_nav" type="move_base" name="move_base" output="screen" required="true">
    <remap from="cmd_vel" to="$(arg cmd_vel_topic)"/>
    <rosparam file="$(arg config_dir)/costmap_common.yaml" command="load" ns="global_costmap"/>
    <rosparam file="$(arg config_dir)/costmap_common.yaml" command="load" ns="local_costmap"/>
    <rosparam file="$(arg config_dir)/global_costmap.yaml" command="load"/>
    <rosparam file="$(arg config_dir)/local_costmap.yaml" command="load"/>
    <rosparam file="$(arg config_dir)/navfn.yaml" command="load"/>
    <rosparam file="$(arg config_dir)/dwa.yaml" command="load"/>
    <rosparam file="$(arg config_dir)/move_base.yaml" command="load"/>
    <param name="global_costmap/obstacle_layer/scan/topic" value="$(arg scan_topic)"/>
    <param name="local_costmap/obstacle_layer/scan/topic" value="$(arg scan_topic)"/>
  </node>
</launch>
