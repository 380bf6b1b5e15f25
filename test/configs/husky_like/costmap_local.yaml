# Loaded into move_base/local_costmap.
global_frame: odom
rolling_window: true
width: 8.0
height: 8.0

plugins:
  - {name: obstacles_laser, type: "costmap_2d::ObstacleLayer"}
  - {name: inflation, type: "costmap_2d::InflationLayer"}
