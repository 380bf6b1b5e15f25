# Local planner (dwa_local_planner names; reverse_penalty, reverse_only_when_blocked and
# rotate_to_heading_min_angle are ours). max_vel_x, max_vel_theta, acc_lim_x and
# acc_lim_theta are the robot description's (/robot, config/robot.yaml).
DWAPlannerROS:
  min_vel_x: -0.3            # m/s, reverse allowed down to this speed (backs out of tight spots)
  min_in_place_vel_theta: 0.2  # rad/s
  sim_time: 1.7              # s
  sim_granularity: 0.025     # m
  angular_sim_granularity: 0.1  # rad
  vx_samples: 6
  vth_samples: 20
  path_distance_bias: 32.0
  goal_distance_bias: 24.0
  occdist_scale: 0.01
  forward_point_distance: 0.325  # m
  reverse_penalty: 20.0      # cost per m/s of reverse speed
  reverse_only_when_blocked: true  # reverse samples only where no turn in place is free (backing
                             # up at |min_vel_x| to a goal behind the robot is slow: turn instead)
  rotate_to_heading_min_angle: 1.0  # rad (regulated_pure_pursuit name): path off the heading by more ->
                             # stop and turn in place at full rate first (0: off)
  oscillation_reset_dist: 0.05   # m
  oscillation_reset_angle: 0.2   # rad
  xy_goal_tolerance: 0.15    # m
  yaw_goal_tolerance: 0.1    # rad
  latch_xy_goal_tolerance: true  # once in position, only turn (no swinging near the goal)
  trans_stopped_vel: 0.1     # m/s
  rot_stopped_vel: 0.1       # rad/s
