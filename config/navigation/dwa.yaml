# Local planner (dwa_local_planner names; reverse_penalty, reverse_only_when_blocked and
# rotate_to_heading_min_angle are ours). max_vel_x, max_vel_trans, max_vel_theta, acc_lim_x and
# acc_lim_theta are the robot description's (/robot, config/robot.yaml); dwa_local_planner's
# defaults stand for every line left out.
DWAPlannerROS:               # the node's namespace for the local planner, as in ROS
  min_vel_x: -0.3            # m/s, reverse allowed down to this speed (backs out of tight spots)
  odom_topic: /odom          # the base's velocity (nav_msgs/Odometry)
  min_vel_theta: 0.2         # rad/s, turns in place never slower: they always finish
  sim_time: 1.7              # s, trajectories scored this far ahead: the braking distance and more
  sim_granularity: 0.025     # m, collision check step along a trajectory: half a costmap cell
  angular_sim_granularity: 0.1  # rad, the same for rotation
  vx_samples: 6              # linear velocity samples per cycle
  vth_samples: 20            # yaw rate samples per cycle: turns matter more than speeds
  path_distance_bias: 32.0   # weight of staying on the global path (lanes are the coverage)
  goal_distance_bias: 24.0   # weight of progress towards the local goal
  occdist_scale: 0.01        # weight of obstacle cost: low, lethal cells veto anyway
  forward_point_distance: 0.325  # m, heading scored at this point ahead of base_link
  reverse_penalty: 20.0      # cost per m/s of reverse speed: forward whenever it is free
  reverse_only_when_blocked: true  # reverse samples only where no turn in place is free (backing
                             # up at |min_vel_x| to a goal behind the robot is slow: turn instead)
  rotate_to_heading_min_angle: 1.0  # rad (regulated_pure_pursuit name): path off the heading by
                             # more -> turn in place at full rate first (0: off)
  oscillation_reset_dist: 0.05   # m, moving this far clears the oscillation flags
  oscillation_reset_angle: 0.2   # rad, ... or turning this much
  xy_goal_tolerance: 0.15    # m, goal reached this near: less than the lanes' 0.17 m overlap
  yaw_goal_tolerance: 0.1    # rad, goal heading reached this near
  latch_xy_goal_tolerance: true  # once in position, only turn (no swinging near the goal)
  trans_stopped_vel: 0.1     # m/s, slower counts as stopped at the goal
  theta_stopped_vel: 0.1     # rad/s, ... and this for turning
