# rl_controller node (/rl_controller, move_base_msgs/MoveBaseAction): the RL local planner.
# Loaded by launch/rl_controller.launch with subst_value (so model_path may use find). The
# node's own parameters first; the rest are coverage_nav.rl.controller.RLControllerConfig,
# which declares each once with its unit (test_rl_controller checks that the two agree).
model_path: $(find coverage_nav)/models/rl_controller/policy.pt  # trained actor (coverage_nav.rl.policy); missing or invalid: the node exits non-zero
controller_frequency: 10.0   # Hz (sim time), control cycle (the lidar's rate, the policy's training step); cancels act within one
cmd_vel_topic: /cmd_vel      # geometry_msgs/Twist out
cloud_topic: /points_2d_bounded  # flat cloud in base_link with the virtual walls (virtual_boundary)
odom_topic: /odom            # nav_msgs/Odometry, the base's velocity
map_topic: /map              # latched OccupancyGrid; the geodesic field of each goal is grown on it
area_topic: /coverage_area   # latched PolygonStamped (coordinator); its edges are walls to the policy; none: the cloud's virtual walls only
global_frame: map            # goals are transformed into this frame; the pose is TF global_frame -> robot_base_frame
robot_base_frame: base_link  # the cloud's frame too

xy_goal_tolerance: 0.15      # m, the drive ends this near the goal (the policy was trained to 0.15)
yaw_goal_tolerance: 0.1      # rad, the turn in place ends this near the goal's yaw (dwa.yaml's)
rotate_gain: 1.5             # rad/s per rad of yaw error while turning in place
min_rotate_vel: 0.3          # rad/s, the turn is never slower (min_in_place_vel_theta) ...
max_rotate_vel: 1.0          # rad/s, ... nor faster (max_vel_theta)
rotate_margin: 0.03          # m, the footprint swept by the turn (short way, else long way) keeps this off every return
turn_shift_max: 0.15         # m, no room to turn: creep this far along the heading first to where there is; none: abort ("cannot turn in place")
turn_shift_speed: 0.1        # m/s, ... at this speed
rotate_timeout: 15.0         # s, a turn in place taking longer aborts
trans_stopped_vel: 0.1       # m/s, success waits until the base is this slow ...
rot_stopped_vel: 0.1         # rad/s, ... and this (it brakes first; a stop past the yaw tolerance turns on)
sensor_timeout: 0.5          # s, an older cloud, pose or odometry (or a blind cloud): command zero, keep the goal
stale_abort_time: 5.0        # s, stale this long in a row: abort the goal with the reason
progress_distance: 0.3       # m, the geodesic cost-to-go must drop this much ...
progress_timeout: 15.0       # s, ... within this long, else abort ("no progress")
clamp_distance: 0.03         # m, safety clamp: a command whose arc would bring the footprint nearer a return than this (and nearer than now) is slowed along its arc, else turns only, else drives straight, else stops; 0: off
clamp_horizon: 0.2           # s, ... looking this far along the arc (lane ends leave the body 0.11-0.13 m off the virtual wall)
clamp_braking: true          # ... then on for its braking distance at acc_lim_x (v^2 / 2a): slows a drive at a wall it could not stop short of
area_wall_step: 0.05         # m, the /coverage_area polygon's edges become wall points this far apart (always seen, even within the cloud filter's 0.1 m self-filter)
stall_time: 4.0              # s, standing still this long while driving (a symmetric state, near-zero action): a scripted turn towards the carrot, counted (stall_turns); 0: off
stall_distance: 0.05         # m, still = moved less than this ...
stall_angle: 0.1             # rad, ... and turned less than this
stall_turn_time: 1.5         # s, the turn lasts this long, where its sweep is clear
near_memory_time: 2.0        # s, returns within near_memory_distance of the footprint are remembered this long, carried by odometry (the cloud filter drops those within 0.1 m of the body) ...
near_memory_distance: 0.5    # m, ... 0: no memory
path_soft_clearance: 0.6     # m, the carrot's path costs more nearer the map's walls than this (training: 1.0); at 1.0 a lane 0.53 m off a wall was driven ~0.5 m farther off it
occupied_threshold: 65       # map cells >= this are occupied; -1 unknown (passable at a higher cost)
field_resolution: 0.1        # m, finer maps are pooled to this for the geodesic field (the training grid; 9 ms for circuit)
