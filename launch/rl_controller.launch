<!-- RL local planner: the /rl_controller MoveBase action (coverage_nav.ros.rl_controller_node).
     Inputs /points_2d_bounded (perception.launch), TF map->base_link, /odom and the latched
     /map; output /cmd_vel. Parameters: config/rl_controller.yaml. The node is required: a
     missing or invalid model file ends the launch, with the path in the error.
     roslaunch coverage_nav rl_controller.launch [model:=/path/policy.pt] -->
<launch>
  <arg name="model" default=""/>                  <!-- policy file; "" = config/rl_controller.yaml's model_path (models/rl_controller/policy.pt) -->
  <arg name="config" default="$(find coverage_nav)/config/rl_controller.yaml"/>
  <arg name="cmd_vel_topic" default="/cmd_vel"/>

  <include file="$(find coverage_nav)/launch/robot.launch"/>

  <node pkg="coverage_nav" type="rl_controller" name="rl_controller" output="screen" required="true">
    <rosparam file="$(arg config)" command="load" subst_value="true"/>
    <param if="$(eval model != '')" name="model_path" value="$(arg model)"/>
    <param name="cmd_vel_topic" value="$(arg cmd_vel_topic)"/>
  </node>
</launch>
