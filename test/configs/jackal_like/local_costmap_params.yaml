# Loaded into move_base.
local_costmap:
  global_frame: odom
  robot_base_frame: base_link
  update_frequency: 10.0
  publish_frequency: 2.0
  width: 6.0
  height: 6.0
  resolution: 0.05
  static_map: false
  rolling_window: true
