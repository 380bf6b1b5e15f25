# rl_controller node (/rl_controller, move_base_msgs/MoveBaseAction): the RL local planner.
# Loaded by launch/rl_controller.launch with subst_value (so model_path may use find). The
# node's own parameters first; the rest are coverage_nav.rl.controller.RLControllerConfig,
# declared once with its unit (test_rl_controller checks the two agree). Footprint and limits
# come from /robot (config/robot.yaml).
model_path: $(find coverage_nav)/models/rl_controller/policy.pt  # the trained actor; bad: exit 1
controller_frequency: 10.0   # Hz, the lidar's rate and the policy's training step
cmd_vel_topic: /cmd_vel      # geometry_msgs/Twist out (/cmd_vel/rl behind the safety limiter)
cloud_topic: /points_2d_bounded  # flat cloud in base_link with the virtual walls: the observation
odom_topic: /odom            # nav_msgs/Odometry: the base's velocity is in the observation
map_topic: /map              # latched OccupancyGrid: the geodesic field of each goal grows on it
area_topic: /coverage_area   # latched PolygonStamped: its edges are walls to the policy
global_frame: map            # goals are transformed into this frame (TF to robot_base_frame)
robot_base_frame: base_link  # the robot's frame, the cloud's too

xy_goal_tolerance: 0.15      # m, the drive ends this near the goal: the policy was trained to it
yaw_goal_tolerance: 0.1      # rad, the final turn ends this near the goal's yaw (as dwa.yaml)
rotate_gain: 1.5             # rad/s per rad of yaw error while turning in place
min_rotate_vel: 0.3          # rad/s, the turn is never slower (it would not finish) ...
max_rotate_vel: 1.0          # rad/s, ... nor faster (at most /robot/max_vel_theta)
rotate_margin: 0.03          # m, the turn's swept footprint keeps this off every return
turn_shift_max: 0.15         # m, no room to turn: creep up to this far ahead first; else abort
turn_shift_speed: 0.1        # m/s, ... at this speed
rotate_timeout: 15.0         # s, a turn in place taking longer aborts
trans_stopped_vel: 0.1       # m/s, success waits until the base is this slow ...
rot_stopped_vel: 0.1         # rad/s, ... and this (it brakes first)
sensor_timeout: 0.5          # s, older cloud, pose or odometry: command zero, keep the goal
stale_abort_time: 5.0        # s, stale this long in a row: abort the goal with the reason
progress_distance: 0.3       # m, the geodesic cost-to-go must drop this much ...
progress_timeout: 15.0       # s, ... within this long, else abort ("no progress")
clamp_distance: 0.03         # m, safety clamp: no command brings the body nearer a return; 0: off
clamp_horizon: 0.2           # s, ... looking this far along the command's arc
clamp_braking: true          # ... and on for its braking distance (v^2 / 2 acc_lim_x)
area_wall_step: 0.05         # m, area edges become wall points this far apart: always seen
stall_time: 4.0              # s, still this long while driving: a scripted turn; 0: off
stall_distance: 0.05         # m, still = moved less than this ...
stall_angle: 0.1             # rad, ... and turned less than this
stall_turn_time: 1.5         # s, the turn lasts this long, where its sweep is clear
near_memory_time: 2.0        # s, returns near the footprint are kept this long (by odometry) ...
near_memory_distance: 0.5    # m, ... within this: the cloud filter drops the nearest; 0: no memory
path_soft_clearance: 0.6     # m, the carrot's path costs more nearer the map's walls than this
occupied_threshold: 65       # map cells >= this are occupied; -1 unknown (passable, costlier)
field_resolution: 0.1        # m, finer maps are pooled to this for the field: the training grid
