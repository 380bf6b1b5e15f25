# Loaded into move_base.
global_costmap:
  global_frame: map
  robot_base_frame: base_footprint

  update_frequency: 5.0
  publish_frequency: 2.0
  transform_tolerance: 0.5

  static_map: true
