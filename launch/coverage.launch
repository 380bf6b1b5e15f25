<!-- The coverage stack without the simulator (a real robot with its own drivers publishing
     /ouster/points, /odom and TF odom->base_link): the robot's URDF (scripts/robot_urdf, from
     config/robot.yaml) on /robot_description and robot_state_publisher (TF base_link->os_sensor),
     map_server (map:= is required), perception,
     localizer, navigation (move_base, or rl_controller with navigation:=rl), coverage planner,
     coverage monitor, coordinator (/coverage_mission).
     roslaunch coverage_nav coverage.launch map:=/path/site.yaml initial_pose_x:=1 initial_pose_y:=1
     Then start a mission with scripts/run_mission (an area polygon or a world file). -->
<launch>
  <arg name="map" doc="required: the site's map_server YAML; '' = /map is served elsewhere (the simulator, a map_server of your own)"/>
  <arg name="robot_description" default="true"/>    <!-- true: robot_state_publisher publishes TF base_link->os_sensor from /robot_description; false: that TF comes from elsewhere (the simulator) -->
  <arg name="algorithm" default="boustrophedon"/>   <!-- default planner of missions that leave it empty -->
  <arg name="navigation" default="move_base"/>      <!-- move_base | rl: default MoveBase server of missions, and the one started -->
  <arg name="start_navigation" default="true"/>     <!-- false: start no MoveBase server (one runs elsewhere; tests of a missing server) -->
  <arg name="rl_model" default=""/>                 <!-- rl only: policy file; "" = config/rl_controller.yaml's model_path -->
  <arg name="safety" default="false"/>              <!-- true: every controller feeds the safety limiter, the base's only /cmd_vel publisher -->
  <arg name="localization" default="amcl"/>         <!-- amcl: our localizer; none: TF map->odom comes from elsewhere -->
  <arg name="initial_pose_x" default="0.0"/>        <!-- m, localizer's initial pose in map -->
  <arg name="initial_pose_y" default="0.0"/>
  <arg name="initial_pose_a" default="0.0"/>
  <arg name="record" default="true"/>               <!-- mission.bag beside each report -->
  <arg name="report_dir" default=""/>               <!-- "" = $ROS_HOME/results/coverage_mission-<stamp>; a relative folder is under $ROS_HOME (~/.ros) -->
  <arg name="lane_spacing" default="1.7"/>          <!-- x r_c between boustrophedon lanes (< 2) -->
  <arg name="give_way" default=""/>                 <!-- true | false: GiveWay for moving people; "" = config/coordinator.yaml -->

  <include file="$(find coverage_nav)/launch/robot.launch"/>

  <!-- The URDF of config/robot.yaml (scripts/robot_urdf): rviz's robot model, also in the sim.
       robot_state_publisher turns it into TF base_link->os_sensor (/tf_static) on a real robot
       only: the sim publishes that transform itself, and one transform has one publisher. -->
  <param name="robot_description"
         command="rosrun coverage_nav robot_urdf --robot $(find coverage_nav)/config/robot.yaml"/>
  <node if="$(arg robot_description)" pkg="robot_state_publisher" type="robot_state_publisher"
        name="robot_state_publisher"/>

  <node if="$(eval map != '')" pkg="coverage_nav" type="map_server" name="map_server" args="$(arg map)"/>

  <include file="$(find coverage_nav)/launch/perception.launch"/>

  <include if="$(eval localization == 'amcl')" file="$(find coverage_nav)/launch/localization.launch">
    <arg name="initial_pose_x" value="$(arg initial_pose_x)"/>
    <arg name="initial_pose_y" value="$(arg initial_pose_y)"/>
    <arg name="initial_pose_a" value="$(arg initial_pose_a)"/>
  </include>

  <include if="$(arg safety)" file="$(find coverage_nav)/launch/safety_limiter.launch"/>
  <include if="$(eval start_navigation and navigation == 'move_base')" file="$(find coverage_nav)/launch/navigation.launch">
    <arg name="cmd_vel_topic" value="$(eval '/cmd_vel/navigation' if safety else '/cmd_vel')"/>
  </include>
  <!-- Mission overrides of the navigation parameters (recovery order, goal tolerance);
       later settings of a parameter win in roslaunch. -->
  <rosparam if="$(eval start_navigation and navigation == 'move_base')" ns="move_base" command="load"
            file="$(find coverage_nav)/config/navigation_mission.yaml"/>
  <!-- The RL local planner: /rl_controller (no costmap, so the coordinator gets no unmapped
       obstacles from /move_base/global_costmap/costmap and plans on the map alone). -->
  <include if="$(eval start_navigation and navigation == 'rl')" file="$(find coverage_nav)/launch/rl_controller.launch">
    <arg name="model" value="$(arg rl_model)"/>
    <arg name="cmd_vel_topic" value="$(eval '/cmd_vel/rl' if safety else '/cmd_vel')"/>
  </include>

  <node pkg="coverage_nav" type="coverage_planner" name="coverage_planner" output="screen">
    <rosparam file="$(find coverage_nav)/config/coverage_planner.yaml" command="load"/>
    <!-- Missions: boustrophedon lanes 1.7 r_c apart (0.99 m; discs still overlap 0.17 m,
         more than the path-tracking error), a quarter fewer lanes and turns than 1.4 r_c. -->
    <param name="params/lane_spacing" value="$(arg lane_spacing)"/>
  </node>

  <node pkg="coverage_nav" type="coverage_monitor" name="coverage_monitor" output="screen">
    <rosparam file="$(find coverage_nav)/config/coverage_monitor.yaml" command="load"/>
  </node>

  <node pkg="coverage_nav" type="coordinator" name="coordinator" output="screen">
    <remap if="$(arg safety)" from="/cmd_vel" to="/cmd_vel/mission"/>
    <rosparam file="$(find coverage_nav)/config/coordinator.yaml" command="load"/>
    <param name="mission/algorithm" value="$(arg algorithm)"/>
    <param name="mission/navigation" value="$(arg navigation)"/>
    <param name="record" value="$(arg record)"/>
    <param name="report_dir" value="$(arg report_dir)"/>
    <param if="$(eval give_way != '')" name="mission/give_way" type="bool" value="$(arg give_way)"/>
  </node>
</launch>
