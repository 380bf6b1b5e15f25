# Global costmap: the map plus what the sensors see, inflated; NavFn plans on it.
global_costmap:              # costmap_2d's namespace in move_base
  global_frame: map          # plans are in the map: the goals are
  update_frequency: 5.0      # Hz, half the scan rate: planning at 1 Hz needs no more
  publish_frequency: 1.0     # Hz, ~global_costmap/costmap: the coordinator's obstacles
  rolling_window: false      # sized by the map
                             # track_unknown_space unset (false): costmap_2d would copy it down
                             # into obstacle_layer, which must keep false (costmap_common.yaml)
  resolution: 0.05           # m (taken from the map)
  plugins:                   # layers, bottom first
    - {name: static_layer, type: "costmap_2d::StaticLayer"}
    - {name: obstacle_layer, type: "costmap_2d::ObstacleLayer"}
    - {name: keepout_layer, type: "coverage_nav::KeepOutLayer"}  # off until /coverage_area is set
    - {name: inflation_layer, type: "costmap_2d::InflationLayer"}
  static_layer:              # the map
    map_topic: /map          # latched OccupancyGrid (map_server or the sim)
    lethal_cost_threshold: 100   # only cells marked fully occupied are walls
    unknown_cost_value: -1   # the map's value for unknown cells
    trinary_costmap: true    # free, occupied or unknown: the map's grey levels carry no cost
    track_unknown_space: true    # the map's unknown cells stay unknown (not free)
  keepout_layer:             # cells outside the coverage polygon are lethal (inflated like walls)
    topic: /coverage_area    # geometry_msgs/PolygonStamped, latched; empty polygon: layer off
