<!-- The whole coverage stack in the headless simulator: sim (+ map_server), then
     launch/coverage.launch (perception, localizer, navigation, planner, monitor, coordinator).
     roslaunch coverage_nav coverage_sim.launch world:=obstacle rtf:=4 localization:=fake
     scripts/run_sim_mission does this on its own roscore and runs one mission. -->
<launch>
  <arg name="world" default="simple"/>              <!-- maps/<world>.world.yaml, or a path -->
  <arg name="algorithm" default="boustrophedon"/>
  <arg name="navigation" default="move_base"/>      <!-- move_base | rl -->
  <arg name="start_navigation" default="true"/>     <!-- false: no MoveBase server is started -->
  <arg name="rl_model" default=""/>                 <!-- rl only: policy file; "" = config/rl_controller.yaml's -->
  <arg name="safety" default="false"/>              <!-- true: the safety limiter between the controllers and the base -->
  <arg name="rtf" default="4"/>                     <!-- x real time; Python loops starve far above 5 -->
  <arg name="localization" default="fake"/>         <!-- amcl: the localizer; fake: the sim's ground truth -->
  <arg name="initial_pose_x" default="0.0"/>        <!-- amcl only: the world's robot start -->
  <arg name="initial_pose_y" default="0.0"/>
  <arg name="initial_pose_a" default="0.0"/>
  <arg name="record" default="true"/>
  <arg name="report_dir" default=""/>
  <arg name="seed" default=""/>
  <arg name="give_way" default=""/>                 <!-- true | false; "" = config/coordinator.yaml -->
  <arg name="map" default=""/>                      <!-- map_server YAML the stack plans and localizes on (e.g. a SLAM map); "" = the world's map. The sim keeps the true world. -->

  <include file="$(find coverage_nav)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="rtf" value="$(arg rtf)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="fake_localization" value="$(eval localization == 'fake')"/>
    <arg name="report_dir" value="$(eval report_dir + '/sim' if report_dir else '')"/>
    <arg name="map_server" value="$(eval map == '')"/>
  </include>

  <include file="$(find coverage_nav)/launch/coverage.launch">
    <arg name="map" value="$(arg map)"/>            <!-- "": sim.launch serves the world's map -->
    <arg name="robot_description" value="false"/>   <!-- the sim publishes TF base_link->os_sensor -->
    <arg name="algorithm" value="$(arg algorithm)"/>
    <arg name="navigation" value="$(arg navigation)"/>
    <arg name="start_navigation" value="$(arg start_navigation)"/>
    <arg name="safety" value="$(arg safety)"/>
    <arg name="rl_model" value="$(arg rl_model)"/>
    <arg name="localization" value="$(eval 'amcl' if localization == 'amcl' else 'none')"/>
    <arg name="initial_pose_x" value="$(arg initial_pose_x)"/>
    <arg name="initial_pose_y" value="$(arg initial_pose_y)"/>
    <arg name="initial_pose_a" value="$(arg initial_pose_a)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="report_dir" value="$(arg report_dir)"/>
    <arg name="give_way" value="$(arg give_way)"/>
  </include>
</launch>
