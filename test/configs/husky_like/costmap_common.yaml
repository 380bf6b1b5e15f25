# Loaded into move_base/global_costmap and move_base/local_costmap.
# No footprint: the robot description's stands (the base carries our robot's body).
footprint_padding: 0.02

robot_base_frame: base_link
update_frequency: 5.0
publish_frequency: 2.0
transform_tolerance: 0.5

resolution: 0.05

obstacle_range: 5.0
raytrace_range: 6.0

static:
  map_topic: /map
  subscribe_to_updates: true

obstacles_laser:
  observation_sources: laser
  laser: {data_type: LaserScan, clearing: true, marking: true, topic: front/scan, inf_is_valid: true}

inflation:
  inflation_radius: 0.9
  cost_scaling_factor: 4.0
