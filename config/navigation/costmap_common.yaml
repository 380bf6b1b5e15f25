# Shared by the global and the local costmap (loaded into both namespaces), costmap_2d names.
# The footprint is the robot description's (/robot/footprint, config/robot.yaml), padded here.
footprint_padding: 0.02      # m, around the footprint: a margin for localization and raster error
robot_base_frame: base_link  # the robot's frame: the footprint is placed at its pose
transform_tolerance: 0.5     # s, older robot poses count as stale

obstacle_layer:              # what the lidar sees, marked and cleared every scan
  observation_sources: scan  # one source: the bounded scan below
  track_unknown_space: false # never-seen cells are free: the static layer knows the map
  scan:                      # the source
    topic: /scan_bounded     # cloud_filter + virtual_boundary (LaserScan in base_link)
    data_type: LaserScan     # flat in base_link: the cloud filter did the 3-D work
    marking: true            # returns mark obstacles ...
    clearing: true           # ... and the rays up to them clear (people walk away)
    obstacle_range: 5.0      # m, returns farther away are not marked
    raytrace_range: 6.0      # m, free space cleared up to this distance
    inf_is_valid: true       # no return: the ray is free up to raytrace_range
    min_obstacle_height: -0.5  # m, in the costmap's frame: the flat scan lies at z 0, all kept
    max_obstacle_height: 2.0   # m, ... up to here (costmap_2d's default, said here)
    expected_update_rate: 0.25  # s, an older scan makes the costmap stale and the robot stop:
                             # 2.5 periods at 10 Hz, with a control period + lag within 0.5 s

inflation_layer:             # cost falling off around obstacles: paths keep their distance
  inflation_radius: 1.0      # m, cost reaches this far: paths keep off walls where there is room
  cost_scaling_factor: 3.0   # 1/m, cost = 252 exp(-k (d - r_inscribed))
  inflate_unknown: false     # unknown cells are not inflated: the map's edge is no wall
