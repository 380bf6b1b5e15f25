# Loaded into move_base: move_base's own settings and every planner's section side by side.
controller_frequency: 10.0
recovery_behaviour_enabled: true

NavfnROS:
  allow_unknown: true
  default_tolerance: 0.1

TrajectoryPlannerROS:
  acc_lim_x: 1.0
  acc_lim_theta: 2.0
  max_vel_x: 0.8
  min_vel_x: 0.1
  max_vel_theta: 1.0
  min_vel_theta: -1.0
  min_in_place_vel_theta: 0.3
  holonomic_robot: false
  escape_vel: -0.2
  yaw_goal_tolerance: 0.15
  xy_goal_tolerance: 0.2
  latch_xy_goal_tolerance: false
  sim_time: 1.5
  sim_granularity: 0.025
  vx_samples: 8
  vtheta_samples: 20
  meter_scoring: true
  pdist_scale: 0.8
  gdist_scale: 1.0
  occdist_scale: 0.05
  heading_lookahead: 0.3
  dwa: true
  oscillation_reset_dist: 0.1

DWAPlannerROS:
  acc_lim_x: 1.0
  acc_lim_y: 0.0
  acc_lim_th: 2.0

  max_vel_x: 0.8
  min_vel_x: 0.0
  max_vel_y: 0.0
  min_vel_y: 0.0

  max_trans_vel: 0.8
  min_trans_vel: 0.1
  max_rot_vel: 1.0
  min_rot_vel: 0.3

  yaw_goal_tolerance: 0.15
  xy_goal_tolerance: 0.2
  latch_xy_goal_tolerance: false

  sim_time: 1.7
  vx_samples: 8
  vth_samples: 20
