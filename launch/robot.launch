<!-- The robot description: config/robot.yaml onto /robot, where every node reads the
     footprint, the lidar and the limits (docs/architecture.md §4). Every launch file that
     starts a node includes this one; loading it again (coverage_sim.launch includes several)
     sets the same values. -->
<launch>
  <rosparam command="load" file="$(find coverage_nav)/config/robot.yaml" ns="/robot"/>
</launch>
