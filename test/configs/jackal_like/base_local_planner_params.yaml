# Loaded into move_base: TrajectoryPlannerROS's section only.
TrajectoryPlannerROS:
  acc_lim_x: 5.0
  acc_lim_theta: 10.0

  max_vel_x: 0.6
  min_vel_x: 0.1

  max_vel_theta: 1.5
  min_vel_theta: -1.5
  min_in_place_vel_theta: 0.3

  holonomic_robot: false
  escape_vel: -0.4

  yaw_goal_tolerance: 0.15
  xy_goal_tolerance: 0.2
  latch_xy_goal_tolerance: false

  sim_time: 1.8
  sim_granularity: 0.025
  angular_sim_granularity: 0.025
  vx_samples: 8
  vtheta_samples: 24
  controller_frequency: 10.0

  meter_scoring: true
  occdist_scale: 0.05
  pdist_scale: 0.7
  gdist_scale: 0.9

  heading_lookahead: 0.3
  heading_scoring: false
  heading_scoring_timestep: 0.8
  dwa: true
  simple_attractor: false
  publish_cost_grid_pc: true

  oscillation_reset_dist: 0.05
  escape_reset_dist: 0.1
  escape_reset_theta: 0.1
