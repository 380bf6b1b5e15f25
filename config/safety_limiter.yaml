# safety_limiter (issue 20): the only publisher of the base's /cmd_vel. A twist_mux-like
# priority mux of the controllers' /cmd_vel/<source>, then protective fields (ISO 3691-4
# style) on the raw /scan: a stop field and a slow-down field made of the footprint swept
# along each command's arc by the braking distance v^2 / 2a + latency v + margin.
# Load it into the node's namespace, after config/robot.yaml (footprint, acc_lim_x,
# acc_lim_theta, max_vel_x, max_vel_theta come from there, not from here). A test checks
# these values equal the node's compiled-in defaults (safety_limiter --print-defaults).

frequency: 20.0            # Hz, /cmd_vel and /safety/state rate on top of one per input command and per scan: keeps the base's 0.5 s watchdog fed
robot_base_frame: base_link  # frame of the footprint and the fields (costmap_2d name); a scan in another frame is moved here by TF (latest: a rigid mount)

# mux (twist_mux names): the highest-priority input whose last message is younger than its
# timeout wins (equal priorities: the latest message); no live input -> zero. Every
# controller runs at 10 Hz: 0.5 s is five missed cycles.
topics:
  - {name: navigation, topic: /cmd_vel/navigation, timeout: 0.5, priority: 10}  # move_base
  - {name: rl, topic: /cmd_vel/rl, timeout: 0.5, priority: 15}                  # rl_controller: it streams only while it drives a goal, so a stale move_base stream cannot take over
  - {name: mission, topic: /cmd_vel/mission, timeout: 0.5, priority: 20}        # the coordinator's own motions (Unstick, GiveWay): they run between goals and must win over both

# staleness: no fresh data -> zero, never "free"
scan_timeout: 0.3          # s, an older /scan stops the robot (issue 20): three 10 Hz scans missed
odom_timeout: 0.5          # s, older /odom stops the robot: the current speed sizes the fields
min_valid_returns: 1       # a scan with fewer finite in-range returns is blind (all NaN or all inf is not free space) -> stop

# fields
footprint_padding: 0.0     # m, added to robot.yaml's footprint away from the axes (costmap_2d name): the body box is exact, cloud_filter already removes 0.1 m around it
brake_decel: 0.0           # m/s^2, deceleration the braking distance assumes; 0: acc_lim_x (the base brakes at its acceleration limit)
brake_decel_theta: 0.0     # rad/s^2, the same for turns; 0: acc_lim_theta
latency: 0.2               # s, a return appearing -> the base braking: lidar period 0.1 + cloud_filter + one limiter cycle 0.05 + the base's reaction
stop_margin: 0.1           # m, stop field beyond the braking distance: range noise, odometry speed error, the swept arc's prediction error
slow_margin: 1.0           # m, slow field beyond the stop field: at 1 m/s the scale falls from 1 to slow_min_scale over the last 1 m before the stop field
slow_min_scale: 0.3        # 1, speed scale at the stop field's edge: 0.3 m/s from 1 m/s, whose stop field (0.2 m) is a quarter of 1 m/s's (0.8 m)
trans_stopped_vel: 0.01    # m/s, |v| below this sweeps no field (dwa names): odometry noise at rest opens no field
rot_stopped_vel: 0.01      # rad/s, |w| below this sweeps no field
