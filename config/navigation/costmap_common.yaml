# Shared by the global and the local costmap (loaded into both namespaces), costmap_2d names.
# The footprint is the robot description's (/robot/footprint, config/robot.yaml), padded here.
footprint_padding: 0.02      # m, added around the footprint
robot_base_frame: base_link
transform_tolerance: 0.5     # s, older robot poses count as stale

obstacle_layer:
  observation_sources: scan
  track_unknown_space: false
  scan:
    topic: /scan_bounded     # cloud_filter + virtual_boundary (LaserScan in base_link)
    data_type: LaserScan
    marking: true
    clearing: true
    obstacle_range: 5.0      # m, returns farther away are not marked
    raytrace_range: 6.0      # m, free space cleared up to this distance
    inf_is_valid: true       # no return: the ray is free up to raytrace_range
    expected_update_rate: 0.25 # s, an older scan makes the costmap stale: the robot stops (2.5 scan
                             # periods at 10 Hz; + one control period + lag must stay within 0.5 s)

inflation_layer:
  inflation_radius: 1.0      # m
  cost_scaling_factor: 3.0   # 1/m, cost = 252 exp(-k (d - r_inscribed))
  inflate_unknown: false
