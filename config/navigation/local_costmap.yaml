# Local costmap: a rolling window around the robot in odom; DWA drives on it.
local_costmap:               # costmap_2d's namespace in move_base
  global_frame: odom         # smooth in odom: localization jumps do not shift the obstacles
  update_frequency: 10.0     # Hz, once per scan
  publish_frequency: 1.0     # Hz, for viewers only
  rolling_window: true       # follows the robot
  track_unknown_space: false # never-seen cells are free: the window starts empty
  width: 8.0                 # m, +-4 m: beyond DWA's 1.7 m look-ahead at full speed
  height: 8.0                # m, square: any heading
  resolution: 0.05           # m, the map's
  plugins:                   # layers, bottom first
    - {name: static_layer, type: "costmap_2d::StaticLayer"}
    - {name: obstacle_layer, type: "costmap_2d::ObstacleLayer"}
    - {name: keepout_layer, type: "coverage_nav::KeepOutLayer"}  # off until /coverage_area is set
    - {name: people_layer, type: "coverage_nav::PeopleLayer"}  # before inflation: paths inflated
    - {name: inflation_layer, type: "costmap_2d::InflationLayer"}
  static_layer:              # the map's walls in the window too
    map_topic: /map          # latched OccupancyGrid
    track_unknown_space: false   # unknown map cells read free here: the lidar sees them
  keepout_layer:             # cells outside the coverage polygon are lethal (inflated like walls)
    topic: /coverage_area    # geometry_msgs/PolygonStamped, latched; empty polygon: layer off
  people_layer:              # predicted paths of moving people and machines are lethal
    topic: people/tracks     # coverage_nav/TrackArray (the coordinator's tracker), relative name
    horizon: 2.0             # s, constant-velocity path ahead: beyond DWA's 1.7 s rollouts
    stale_after: 0.5         # s, tracks older than this are cleared (the cloud comes at 10 Hz)
    margin: 0.1              # m, added to a track's radius: the lidar sees the near half of a body
    max_speed: 3.0           # m/s, faster velocities are cut: a bogus one paints no wall
