<!-- Graph SLAM: /scan + TF odom->base_link in; /map, /map_metadata, /slam_pose, TF map->odom,
     ~trajectory, ~update_ms, ~loop_closures and the dynamic_map service out.
     Parameters: config/slam.yaml. use_sim_time is the caller's to set.
     roslaunch coverage_nav slam.launch initial_pose_x:=4.0 initial_pose_y:=2.5 -->
<launch>
  <arg name="scan" default="scan"/>            <!-- cloud_filter's /scan -->
  <arg name="initial_pose_x" default="0.0"/>   <!-- m, the robot's start in the map frame -->
  <arg name="initial_pose_y" default="0.0"/>   <!-- m -->
  <arg name="initial_pose_a" default="0.0"/>   <!-- rad -->
  <arg name="config" default="$(find coverage_nav)/config/slam.yaml"/>
  <arg name="config_override" default=""/>    <!-- a YAML loaded after config: overrides some values -->

  <node pkg="coverage_nav" type="slam" name="slam" output="screen">
    <rosparam command="load" file="$(arg config)"/>
    <rosparam if="$(eval config_override != '')" command="load" file="$(arg config_override)"/>
    <param name="initial_pose_x" value="$(arg initial_pose_x)"/>
    <param name="initial_pose_y" value="$(arg initial_pose_y)"/>
    <param name="initial_pose_a" value="$(arg initial_pose_a)"/>
    <remap from="scan" to="$(arg scan)"/>
  </node>
</launch>
