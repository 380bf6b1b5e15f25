<!-- The safety limiter (C++): the base's /cmd_vel from a priority mux of /cmd_vel/<source>
     (navigation, rl, mission), limited by protective stop/slow fields on the raw /scan and
     /odom; /safety/state (coverage_nav/SafetyState). Parameters: config/safety_limiter.yaml;
     footprint and limits from /robot (config/robot.yaml).
     roslaunch coverage_nav safety_limiter.launch -->
<launch>
  <arg name="config" default="$(find coverage_nav)/config/safety_limiter.yaml"/>
  <include file="$(find coverage_nav)/launch/robot.launch"/>
  <node pkg="coverage_nav" type="safety_limiter" name="safety_limiter" output="screen" required="true">
    <rosparam file="$(arg config)" command="load"/>
  </node>
</launch>
