# Global costmap: the map plus what the sensors see, inflated; NavFn plans on it.
global_costmap:
  global_frame: map
  update_frequency: 5.0      # Hz
  publish_frequency: 1.0     # Hz, ~global_costmap/costmap (OccupancyGrid)
  rolling_window: false      # sized by the map
  track_unknown_space: true
  resolution: 0.05           # m (taken from the map)
  plugins:
    - {name: static_layer, type: "costmap_2d::StaticLayer"}
    - {name: obstacle_layer, type: "costmap_2d::ObstacleLayer"}
    - {name: keepout_layer, type: "coverage_nav::KeepOutLayer"}   # off until /coverage_area has a polygon
    - {name: inflation_layer, type: "costmap_2d::InflationLayer"}
  static_layer:
    map_topic: /map
    lethal_cost_threshold: 100
    unknown_cost_value: -1
    trinary_costmap: true
    track_unknown_space: true
  keepout_layer:             # cells outside the coverage polygon are lethal (inflated like walls)
    topic: /coverage_area    # geometry_msgs/PolygonStamped, latched; empty polygon: layer off
