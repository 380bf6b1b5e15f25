# safety_limiter (docs/architecture.md §5): the only publisher of the base's /cmd_vel. A
# twist_mux-like priority mux of the controllers' /cmd_vel/<source>, then protective fields
# (ISO 3691-4 style) on the raw /scan: a stop and a slow-down field, the footprint swept along
# each command's arc by the braking distance v^2 / 2a + latency v + margin. Loaded into the
# node's namespace; footprint, acc_lim_x, acc_lim_theta, max_vel_x and max_vel_theta come from
# /robot (config/robot.yaml). A test checks these equal the compiled-in defaults (--print-defaults).

frequency: 20.0            # Hz, besides one per command and scan: feeds the base's 0.5 s watchdog
robot_base_frame: base_link  # frame of footprint and fields; other scans go through TF

# mux (twist_mux names): the highest-priority input younger than its timeout wins (equal
# priorities: the latest); no live input -> zero. Controllers run at 10 Hz: 0.5 s is 5 cycles.
topics:                    # the inputs, lowest priority first
  - {name: navigation, topic: /cmd_vel/navigation, timeout: 0.5, priority: 10}  # move_base
  - {name: rl, topic: /cmd_vel/rl, timeout: 0.5, priority: 15}  # streams only while driving a goal
  - {name: mission, topic: /cmd_vel/mission, timeout: 0.5, priority: 20}  # Unstick, GiveWay

# staleness: no fresh data -> zero, never "free"
scan_timeout: 0.3          # s, an older /scan stops the robot: three 10 Hz scans missed
odom_timeout: 0.5          # s, older /odom stops the robot: the current speed sizes the fields
min_valid_returns: 1       # fewer finite returns: blind (all NaN or inf is not free): stop

# fields
footprint_padding: 0.0     # m, on the footprint (costmap_2d name): the body box is exact
brake_decel: 0.0           # m/s^2, deceleration of the braking distance; 0: acc_lim_x (the base's)
brake_decel_theta: 0.0     # rad/s^2, the same for turns; 0: acc_lim_theta
latency: 0.2               # s, return to braking: lidar 0.1 + filter + limiter cycle 0.05 + base
stop_margin: 0.1           # m, beyond the braking distance: range noise, speed error, arc error
slow_margin: 1.0           # m, slow field beyond the stop field: 1 m/s slows over the last 1 m
slow_min_scale: 0.3        # speed scale at the stop field's edge: its stop field is a quarter
trans_stopped_vel: 0.01    # m/s, slower sweeps no field (dwa name): noise at rest opens none
rot_stopped_vel: 0.01      # rad/s, slower turns sweep no field
