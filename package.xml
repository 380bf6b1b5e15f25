<?xml version="1.0"?>
<package format="2">
  <name>coverage_nav</name>
  <version>0.1.0</version>
  <description>
    Coverage navigation for non-holonomic outdoor vehicles: six coverage-path planners,
    a move_base-like navigation stack, an AMCL-like localizer, a point-cloud filter with
    raycast virtual walls, a behaviour-tree coordinator and a headless simulator.
  </description>
  <maintainer email="dev@coverage-nav.local">coverage_nav developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <!-- ROS: the nodes (C++ and Python), their messages and TF. -->
  <depend>roscpp</depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>move_base_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>tf2_sensor_msgs</depend>
  <depend>pcl_conversions</depend>
  <depend>rosgraph_msgs</depend>
  <depend>tf2_msgs</depend>
  <exec_depend>visualization_msgs</exec_depend>  <!-- the coordinator's /coverage_mission/markers -->
  <exec_depend>robot_state_publisher</exec_depend>  <!-- coverage.launch: TF from the URDF of config/robot.yaml -->
  <exec_depend>rosbag</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>roslib</exec_depend>
  <exec_depend>rospkg</exec_depend>
  <exec_depend>rosbash</exec_depend>

  <!-- C++ libraries of the components (src/*/component.cmake). -->
  <build_depend>eigen</build_depend>
  <depend>libpcl-all-dev</depend>
  <build_depend>boost</build_depend>

  <!-- Python, from Debian (rosdep keys; config/apt-packages.txt installs them). -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-skimage</exec_depend>
  <exec_depend>python3-shapely</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-psutil</exec_depend>
  <exec_depend>python3-distributed</exec_depend>

  <!-- Python, pip only (no Debian 12 package; requirements.txt pins them and `make setup`
       installs them into .venv, made with system site-packages):
         py_trees (coordinator), rosbags (evaluation.rescore), torch and gymnasium (rl),
         elkai (LKH-3 for the planners' tours; ours when missing),
         pytest-timeout and pytest-xdist (tests). rosdep cannot install these: run `pip install -r requirements.txt`. -->

  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-pil</test_depend>

  <export>
    <!-- The pip-only dependencies above, machine-readable for tools that read the export. -->
    <pip_requirements>requirements.txt</pip_requirements>
  </export>
</package>
