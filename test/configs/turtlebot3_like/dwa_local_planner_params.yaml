# Loaded into move_base.
DWAPlannerROS:
  max_vel_x: 0.2
  min_vel_x: -0.2
  max_vel_y: 0.0
  min_vel_y: 0.0

  max_vel_trans: 0.2
  min_vel_trans: 0.1

  max_vel_theta: 2.5
  min_vel_theta: 1.2

  acc_lim_x: 2.0
  acc_lim_y: 0.0
  acc_lim_theta: 3.0

  xy_goal_tolerance: 0.05
  yaw_goal_tolerance: 0.15
  latch_xy_goal_tolerance: false

  sim_time: 1.5
  vx_samples: 10
  vy_samples: 0
  vth_samples: 30
  controller_frequency: 10.0

  path_distance_bias: 30.0
  goal_distance_bias: 20.0
  occdist_scale: 0.02
  forward_point_distance: 0.3
  stop_time_buffer: 0.2
  scaling_speed: 0.25
  max_scaling_factor: 0.2

  oscillation_reset_dist: 0.05

  publish_traj_pc: true
  publish_cost_grid_pc: true

  rot_stopped_vel: 0.1
