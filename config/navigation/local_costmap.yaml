# Local costmap: a rolling window around the robot in odom; DWA drives on it.
local_costmap:
  global_frame: odom
  update_frequency: 10.0     # Hz, once per scan
  publish_frequency: 1.0     # Hz
  rolling_window: true
  track_unknown_space: false
  width: 8.0                 # m
  height: 8.0                # m
  resolution: 0.05           # m
  plugins:
    - {name: static_layer, type: "costmap_2d::StaticLayer"}
    - {name: obstacle_layer, type: "costmap_2d::ObstacleLayer"}
    - {name: keepout_layer, type: "coverage_nav::KeepOutLayer"}   # off until /coverage_area has a polygon
    - {name: inflation_layer, type: "costmap_2d::InflationLayer"}
  static_layer:
    map_topic: /map
    track_unknown_space: false
  keepout_layer:             # cells outside the coverage polygon are lethal (inflated like walls)
    topic: /coverage_area    # geometry_msgs/PolygonStamped, latched; empty polygon: layer off
