<!-- Headless simulator of the robot (/robot: config/robot.yaml) and its world (config/sim.yaml).
     roslaunch coverage_nav sim.launch world:=circuit rtf:=0 lidar:=64x1024 fake_localization:=true -->
<launch>
  <arg name="world" default="simple"/>                 <!-- maps/<world>.world.yaml, or a path -->
  <arg name="rtf" default=""/>                         <!-- 1 real time, N faster, 0 as fast as possible; "" = config/sim.yaml -->
  <arg name="fake_localization" default="false"/>      <!-- TF map->odom from the ground truth -->
  <arg name="lidar" default=""/>                       <!-- 32x512, 64x1024, 128x2048; "" = config/robot.yaml -->
  <arg name="headless" default="true"/>                <!-- no viewer exists: the sim is always headless -->
  <arg name="seed" default=""/>                        <!-- "" = config/sim.yaml -->
  <arg name="report_dir" default=""/>                  <!-- coverage + trajectory PNGs on shutdown -->
  <arg name="map_server" default="true"/>              <!-- serve the world's map on /map -->

  <param name="use_sim_time" value="true"/>
  <include file="$(find coverage_nav)/launch/robot.launch"/>
  <arg name="world_file" value="$(eval world if world.endswith('.yaml') else find('coverage_nav') + '/maps/' + world + '.world.yaml')"/>

  <node pkg="coverage_nav" type="sim" name="sim" output="screen" required="true">
    <param name="world" value="$(arg world_file)"/>
    <param name="sim_config" value="$(find coverage_nav)/config/sim.yaml"/>
    <param name="rtf" value="$(arg rtf)"/>
    <param name="lidar" value="$(arg lidar)"/>
    <param name="fake_localization" value="$(arg fake_localization)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="report_dir" value="$(arg report_dir)"/>
  </node>

  <node if="$(arg map_server)" pkg="coverage_nav" type="map_server" name="map_server"
        args="$(arg world_file)"/>  <!-- serves the map the world file names -->
</launch>
